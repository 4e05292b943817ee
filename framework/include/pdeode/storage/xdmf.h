#pragma once
/// @file
/// The XDMF 3 description written beside a plate's run file (run.h5 → run.xdmf), so ParaView,
/// VisIt and meshio open its profiles as a time series. The plate's grid is described as the
/// unstructured quadrilateral mesh every XDMF reader takes (ParaView's XDMF and Xdmf3 readers
/// and meshio's TimeSeriesReader; a 2DRectMesh is misread by ParaView 5.11's default reader and
/// refused by meshio), stored in the run file under /xdmf: `points` (P × 3: x, y, 0), `quads`
/// (M × 4 node numbers, counter-clockwise) and, per profile and stored time k, `<name>/<k>`: a
/// virtual dataset viewing row k of /trajectory/z/<name> (shape (t, n_y, n_x)) as P values, so
/// every reader gets one plain HDF5 dataset per time and nothing is stored twice. The XML names
/// the run file by its file name only, so the two files can be moved together.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pdeode {

class H5File;

/// The sizes of the mesh WriteXdmfMesh stored.
struct XdmfMesh {
  long nodes{0};   ///< P = n_x · n_y
  long quads{0};   ///< M = (n_x − 1)(n_y − 1)
  std::vector<double> times;  ///< the stored profile rows' times (/trajectory/z/t)
};

/// The most stored profile rows a description is written for: each is a grid in the XML (about
/// 700 bytes) and a view per profile in the run file.
inline constexpr long kMaxXdmfFrames = 100000;

/// Writes /xdmf (points, quads, and a row view per profile and stored time) into the open run
/// file, from its /trajectory/z axes x, y and t; nothing and nullopt beyond kMaxXdmfFrames rows.
/// @throws IoError when it cannot be written.
std::optional<XdmfMesh> WriteXdmfMesh(H5File& file, const std::vector<std::string>& profiles);

/// The description's path beside `run_file`: its extension replaced by ".xdmf".
std::filesystem::path XdmfPathFor(const std::filesystem::path& run_file);

/// Before a run: the description can be written at `xdmf` (not a folder, its folder writable).
/// @throws InputError or IoError naming the path.
void CheckXdmfWritable(const std::filesystem::path& xdmf);

/// Writes the description of the plate profiles `profiles` of `run_file` on the mesh, at the
/// times, that WriteXdmfMesh stored (written to a temporary name and renamed, so a reader never
/// sees half a file). @throws IoError when it cannot be written.
void WriteXdmf(const std::filesystem::path& xdmf, const std::filesystem::path& run_file, const XdmfMesh& mesh,
               const std::vector<std::string>& profiles);

}  // namespace pdeode
