#include "pdeode/storage/xdmf.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>

#include "pdeode/core/error.h"
#include "pdeode/storage/h5_file.h"
#include "pdeode/storage/run_file.h"

namespace pdeode {

std::filesystem::path XdmfPathFor(const std::filesystem::path& run_file) {
  std::filesystem::path xdmf = run_file;
  xdmf.replace_extension(".xdmf");
  return xdmf;
}

namespace {

/// XML-escapes a file or dataset name (&, <, >, quotes).
std::string Escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

constexpr const char* kXdmfGroup = "/xdmf";
constexpr const char* kXdmfPoints = "/xdmf/points";
constexpr const char* kXdmfQuads = "/xdmf/quads";

}  // namespace

std::optional<XdmfMesh> WriteXdmfMesh(H5File& file, const std::vector<std::string>& profiles) {
  if (file.ElementCount(run_layout::Trajectory("z/t")) > kMaxXdmfFrames) return std::nullopt;
  const Eigen::MatrixXd x = file.ReadMatrix(run_layout::Trajectory("z/x"));
  const Eigen::MatrixXd y = file.ReadMatrix(run_layout::Trajectory("z/y"));
  const long nx = static_cast<long>(x.size()), ny = static_cast<long>(y.size());
  XdmfMesh mesh;
  mesh.nodes = nx * ny;
  mesh.quads = std::max(nx - 1, 0L) * std::max(ny - 1, 0L);
  const Eigen::MatrixXd times = file.ReadMatrix(run_layout::Trajectory("z/t"));
  mesh.times.assign(times.data(), times.data() + times.size());
  const long frames = static_cast<long>(mesh.times.size());
  // Node j·n_x + i is (x_i, y_j): the C order of a profile row (n_y, n_x).
  Eigen::MatrixXd points(mesh.nodes, 3);
  for (long j = 0; j < ny; ++j) {
    for (long i = 0; i < nx; ++i) points.row(j * nx + i) << x(i), y(j), 0.0;
  }
  file.WriteMatrix(kXdmfPoints, points);
  std::vector<std::int64_t> quads;
  quads.reserve(static_cast<std::size_t>(4 * mesh.quads));
  for (long j = 0; j + 1 < ny; ++j) {
    for (long i = 0; i + 1 < nx; ++i) {
      const std::int64_t corner = j * nx + i;
      quads.insert(quads.end(), {corner, corner + 1, corner + 1 + nx, corner + nx});
    }
  }
  file.WriteIndexTable(kXdmfQuads, quads, 4);
  for (const auto& name : profiles) {
    for (long row = 0; row < frames; ++row) {
      file.CreateRowView(fmt::format("{}/{}/{}", kXdmfGroup, name, row), run_layout::Trajectory("z/" + name), row);
    }
  }
  return mesh;
}

void WriteXdmf(const std::filesystem::path& xdmf, const std::filesystem::path& run_file, const XdmfMesh& mesh,
               const std::vector<std::string>& profiles) {
  const std::string h5 = Escaped(run_file.filename().string());
  const std::vector<double>& times = mesh.times;
  const long rows = static_cast<long>(times.size());
  std::string text;
  text += "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n <Domain>\n";
  text += "  <Grid Name=\"plate\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (long row = 0; row < rows; ++row) {
    // The shortest text that reads back as the stored time.
    text += fmt::format("   <Grid Name=\"row {}\" GridType=\"Uniform\">\n    <Time Value=\"{}\"/>\n", row,
                        times[static_cast<std::size_t>(row)]);
    text += fmt::format("    <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"{}\">\n", mesh.quads);
    text += fmt::format("     <DataItem Dimensions=\"{} 4\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">{}:{}</DataItem>\n",
                        mesh.quads, h5, kXdmfQuads);
    text += "    </Topology>\n    <Geometry GeometryType=\"XYZ\">\n";
    text += fmt::format("     <DataItem Dimensions=\"{} 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{}:{}</DataItem>\n",
                        mesh.nodes, h5, kXdmfPoints);
    text += "    </Geometry>\n";
    for (const auto& name : profiles) {
      text += fmt::format("    <Attribute Name=\"{}\" AttributeType=\"Scalar\" Center=\"Node\">\n", Escaped(name));
      text += fmt::format("     <DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{}:{}/{}/{}</DataItem>\n",
                          mesh.nodes, h5, kXdmfGroup, Escaped(name), row);
      text += "    </Attribute>\n";
    }
    text += "   </Grid>\n";
  }
  text += "  </Grid>\n </Domain>\n</Xdmf>\n";
  const std::filesystem::path partial = xdmf.string() + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      throw IoError(fmt::format("{}: cannot write the XDMF description", xdmf.string()));
    }
  }
  std::error_code error;
  std::filesystem::rename(partial, xdmf, error);
  if (error) {
    const std::string reason = error.message();
    std::filesystem::remove(partial, error);
    throw IoError(fmt::format("{}: cannot write the XDMF description ({})", xdmf.string(), reason));
  }
}

void CheckXdmfWritable(const std::filesystem::path& xdmf) {
  std::error_code error;
  const auto status = std::filesystem::symlink_status(xdmf, error);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
      !std::filesystem::is_symlink(status)) {
    throw InputError(fmt::format("{}: exists and is not a file; a plate's run writes its XDMF description there",
                                 xdmf.string()));
  }
  // Create and remove the temporary the description is written through: a folder that takes the
  // run file but not this is found before the run, not after it.
  const std::filesystem::path partial = xdmf.string() + ".partial";
  {
    std::ofstream probe(partial, std::ios::binary | std::ios::trunc);
    if (!probe) {
      throw IoError(fmt::format("{}: cannot be written ({}); a plate's run writes its XDMF description there",
                                partial.string(), std::strerror(errno)));
    }
  }
  std::filesystem::remove(partial, error);
}

}  // namespace pdeode
