#pragma once
/// @file
/// The XDMF 3 description written beside a plate's run file (run.h5 → run.xdmf), so ParaView and
/// VisIt open its profiles as a time series: one 2DRectMesh on /trajectory/z/x and
/// /trajectory/z/y, a temporal collection of the stored profile rows /trajectory/z/t, and each
/// profile (/trajectory/z/<name>, shape (t, n_y, n_x)) a node-centred scalar read as a hyperslab
/// of the HDF5 dataset. The XML names the run file by its file name only, so the two files can
/// be moved together.

#include <filesystem>
#include <string>
#include <vector>

namespace pdeode {

/// The description's path beside `run_file`: its extension replaced by ".xdmf".
std::filesystem::path XdmfPathFor(const std::filesystem::path& run_file);

/// Before a run: the description can be written at `xdmf` (not a folder, its folder writable).
/// @throws InputError or IoError naming the path.
void CheckXdmfWritable(const std::filesystem::path& xdmf);

/// Writes the description of the plate profiles `profiles` of `run_file` at the stored times
/// `times` on an n_x × n_y grid (written to a temporary name and renamed, so a reader never sees
/// half a file). @throws IoError when it cannot be written.
void WriteXdmf(const std::filesystem::path& xdmf, const std::filesystem::path& run_file,
               const std::vector<double>& times, long nx, long ny, const std::vector<std::string>& profiles);

}  // namespace pdeode
