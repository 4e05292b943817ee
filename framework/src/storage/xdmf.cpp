#include "pdeode/storage/xdmf.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>

#include "pdeode/core/error.h"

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

}  // namespace

void WriteXdmf(const std::filesystem::path& xdmf, const std::filesystem::path& run_file,
               const std::vector<double>& times, long nx, long ny, const std::vector<std::string>& profiles) {
  const std::string h5 = Escaped(run_file.filename().string());
  const long rows = static_cast<long>(times.size());
  std::string text;
  text += "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n <Domain>\n";
  text += "  <Grid Name=\"plate\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (long row = 0; row < rows; ++row) {
    text += fmt::format("   <Grid Name=\"row {}\" GridType=\"Uniform\">\n    <Time Value=\"{}\"/>\n", row, times[static_cast<std::size_t>(row)]);
    text += fmt::format("    <Topology TopologyType=\"2DRectMesh\" Dimensions=\"{} {}\"/>\n", ny, nx);
    text += "    <Geometry GeometryType=\"VXVY\">\n";
    text += fmt::format("     <DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{}:/trajectory/z/x</DataItem>\n", nx, h5);
    text += fmt::format("     <DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{}:/trajectory/z/y</DataItem>\n", ny, h5);
    text += "    </Geometry>\n";
    for (const auto& name : profiles) {
      // Row `row` of the (t, n_y, n_x) dataset: start, stride, count.
      text += fmt::format("    <Attribute Name=\"{}\" AttributeType=\"Scalar\" Center=\"Node\">\n", Escaped(name));
      text += fmt::format("     <DataItem ItemType=\"HyperSlab\" Dimensions=\"{} {}\" Type=\"HyperSlab\">\n", ny, nx);
      text += fmt::format("      <DataItem Dimensions=\"3 3\" Format=\"XML\">{} 0 0 1 1 1 1 {} {}</DataItem>\n", row, ny, nx);
      text += fmt::format("      <DataItem Dimensions=\"{} {} {}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{}:/trajectory/z/{}</DataItem>\n",
                          rows, ny, nx, h5, Escaped(name));
      text += "     </DataItem>\n    </Attribute>\n";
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
