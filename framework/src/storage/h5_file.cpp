#include "pdeode/storage/h5_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>
#include <hdf5.h>
#include <hdf5_hl.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <functional>
#include <numeric>
#include <type_traits>

#include "chunk_codec.h"
#include "pdeode/core/error.h"
#include "pdeode/storage/h5_handle.h"

namespace pdeode {

namespace {

using Handle = H5Handle;

/// HDF5's automatic error printing goes to stderr; pdeode reports errors itself.
struct SilenceHdf5 {
  SilenceHdf5() {
    // No library shutdown at exit: every file is closed by its owner; after a failed write
    // (disk full) HDF5 1.10 would retry closing the file there and crash (SIGSEGV).
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
};
const SilenceHdf5 silence_hdf5;

/// " (No space left on device)" when the failed HDF5 write left a system error, else "".
std::string SystemReason() {
  const int error = errno;
  return error == 0 ? "" : fmt::format(" ({})", std::strerror(error));
}

std::string Parent(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
}

}  // namespace

namespace {

/// Refuses to truncate a file another process is writing: HDF5 truncates on open before it
/// takes its lock, so the other writer's file would be destroyed. HDF5 locks with flock, which
/// conflicts with a probe through a second open file description.
void RefuseIfBeingWritten(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // absent (or unreadable: H5Fcreate reports it)
  const bool locked = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  if (locked) {
    throw IoError(fmt::format("{}: another process is writing this file; it was not overwritten", path.string()));
  }
}

}  // namespace

H5File::H5File(const std::filesystem::path& path, Mode mode) : path_(path) {
  if (mode == Mode::kTruncate) RefuseIfBeingWritten(path);
  // Attributes of any size (a scenario text beyond 64 KiB): dense attribute storage from the
  // first attribute on, which needs the HDF5 1.8 object format (read by every HDF5 since 2008).
  Handle creation(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (mode == Mode::kCreateNew || mode == Mode::kTruncate) {
    if (creation.get() < 0 || access.get() < 0 || H5Pset_attr_phase_change(creation.get(), 0, 0) < 0 ||
        H5Pset_libver_bounds(access.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST) < 0) {
      throw IoError(fmt::format("{}: cannot set up the HDF5 file's properties", path.string()));
    }
  }
  switch (mode) {
    case Mode::kCreateNew: file_ = H5Fcreate(path.c_str(), H5F_ACC_EXCL, creation.get(), access.get()); break;
    case Mode::kTruncate: file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, creation.get(), access.get()); break;
    case Mode::kReadOnly: file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT); break;
    case Mode::kReadWrite: file_ = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT); break;
  }
  if (file_ < 0) {
    const bool open = mode == Mode::kReadOnly || mode == Mode::kReadWrite;
    std::error_code error;
    const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    std::string why;
    if (open && !std::filesystem::exists(path, error)) {
      why = " (no such file)";
    } else if (!open && !std::filesystem::is_directory(folder, error)) {
      why = fmt::format(" (the folder '{}' does not exist)", folder.string());
    } else if (!open && ::access(folder.c_str(), W_OK) != 0) {
      why = fmt::format(" (the folder '{}' is not writable)", folder.string());
    } else if (open) {
      why = " (not an HDF5 file, or locked by a process writing it)";
    }
    throw IoError(fmt::format("{}: cannot {} the HDF5 file{}", path.string(), open ? "open" : "create", why));
  }
}

H5File::~H5File() {
  if (file_ >= 0) H5Fclose(file_);
}

void H5File::Fail(const std::string& object, const std::string& what) const {
  throw IoError(fmt::format("{}: {}: {}", path_.string(), object, what));
}

bool H5File::HasAttribute(const std::string& object, const std::string& name) const {
  return Exists(object) && H5Aexists_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

bool H5File::Exists(const std::string& path) const {
  // Walk the path so that a missing intermediate group is "no", not an error.
  std::string partial;
  std::size_t start = 1;
  while (start <= path.size()) {
    const auto slash = path.find('/', start);
    partial = path.substr(0, slash);
    if (H5Lexists(file_, partial.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return true;
}

void H5File::EnsureGroup(const std::string& group) {
  if (group == "/" || Exists(group)) return;
  EnsureGroup(Parent(group));
  Handle created(H5Gcreate2(file_, group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!created.valid()) Fail(group, "cannot create group");
}

void H5File::WriteMatrix(const std::string& path, const Eigen::MatrixXd& matrix) {
  EnsureGroup(Parent(path));
  const hsize_t dims[2] = {static_cast<hsize_t>(matrix.rows()), static_cast<hsize_t>(matrix.cols())};
  Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose);
  Handle dataset(H5Dcreate2(file_, path.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                            H5P_DEFAULT, H5P_DEFAULT),
                 H5Dclose);
  if (!dataset.valid()) Fail(path, "cannot create dataset");
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major = matrix;
  if (matrix.size() > 0 &&
      H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, row_major.data()) < 0) {
    Fail(path, "cannot write dataset");
  }
}

void H5File::WriteVector(const std::string& path, const Eigen::VectorXd& vector) {
  EnsureGroup(Parent(path));
  const hsize_t dims[1] = {static_cast<hsize_t>(vector.size())};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  Handle dataset(H5Dcreate2(file_, path.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                            H5P_DEFAULT, H5P_DEFAULT),
                 H5Dclose);
  if (!dataset.valid()) Fail(path, "cannot create dataset");
  if (vector.size() > 0 &&
      H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, vector.data()) < 0) {
    Fail(path, "cannot write dataset");
  }
}

void H5File::WriteIndexVector(const std::string& path, const std::vector<std::int64_t>& indices) {
  EnsureGroup(Parent(path));
  const hsize_t dims[1] = {static_cast<hsize_t>(indices.size())};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  Handle dataset(H5Dcreate2(file_, path.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                 H5Dclose);
  if (!dataset.valid()) Fail(path, "cannot create dataset");
  if (!indices.empty() &&
      H5Dwrite(dataset.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, indices.data()) < 0) {
    Fail(path, "cannot write dataset");
  }
}

void H5File::WriteIndexTable(const std::string& path, const std::vector<std::int64_t>& values, int columns) {
  if (columns <= 0 || values.size() % static_cast<std::size_t>(columns) != 0) Fail(path, "a table needs whole rows");
  EnsureGroup(Parent(path));
  const hsize_t dims[2] = {static_cast<hsize_t>(values.size() / static_cast<std::size_t>(columns)),
                           static_cast<hsize_t>(columns)};
  Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose);
  Handle dataset(H5Dcreate2(file_, path.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                 H5Dclose);
  if (!dataset.valid()) Fail(path, "cannot create dataset");
  if (!values.empty() && H5Dwrite(dataset.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    Fail(path, "cannot write dataset");
  }
}

void H5File::CreateRowView(const std::string& path, const std::string& source, std::int64_t row) {
  Handle dataset(H5Dopen2(file_, source.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) Fail(source, "no such dataset");
  Handle source_space(H5Dget_space(dataset.get()), H5Sclose);
  const int rank = source_space.valid() ? H5Sget_simple_extent_ndims(source_space.get()) : -1;
  if (rank < 1 || rank > 3) Fail(source, "expected a dataset of one to three axes");
  std::array<hsize_t, 3> dims{};
  H5Sget_simple_extent_dims(source_space.get(), dims.data(), nullptr);
  if (row < 0 || static_cast<hsize_t>(row) >= dims[0]) Fail(source, fmt::format("has no row {}", row));
  std::array<hsize_t, 3> start{}, count = dims;
  start[0] = static_cast<hsize_t>(row);
  count[0] = 1;
  hsize_t size = 1;
  for (int i = 1; i < rank; ++i) size *= dims[static_cast<std::size_t>(i)];
  if (H5Sselect_hyperslab(source_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0) {
    Fail(source, "cannot select a row");
  }
  EnsureGroup(Parent(path));
  Handle view_space(H5Screate_simple(1, &size, nullptr), H5Sclose);
  Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  // "." is this file: the view follows the run file wherever it is moved.
  if (!properties.valid() || H5Pset_virtual(properties.get(), view_space.get(), ".", source.c_str(), source_space.get()) < 0) {
    Fail(path, "cannot describe a row view");
  }
  Handle view(H5Dcreate2(file_, path.c_str(), H5T_IEEE_F64LE, view_space.get(), H5P_DEFAULT, properties.get(),
                         H5P_DEFAULT),
              H5Dclose);
  if (!view.valid()) Fail(path, "cannot create a row view");
}

void H5File::WriteComplexVector(const std::string& path, const Eigen::VectorXcd& vector) {
  Eigen::MatrixXd pairs(vector.size(), 2);
  pairs.col(0) = vector.real();
  pairs.col(1) = vector.imag();
  WriteMatrix(path, pairs);
}

void H5File::WriteScalar(const std::string& path, double value) {
  EnsureGroup(Parent(path));
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle dataset(H5Dcreate2(file_, path.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                            H5P_DEFAULT, H5P_DEFAULT),
                 H5Dclose);
  if (!dataset.valid() ||
      H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value) < 0) {
    Fail(path, "cannot write scalar");
  }
}

void H5File::MakeDimensionScale(const std::string& path, const std::string& name) {
  Handle dataset(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid() || H5DSset_scale(dataset.get(), name.c_str()) < 0) Fail(path, "cannot make a dimension scale");
}

void H5File::AttachDimensionScale(const std::string& dataset, const std::string& scale, unsigned axis) {
  Handle data(H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  Handle coordinate(H5Dopen2(file_, scale.c_str(), H5P_DEFAULT), H5Dclose);
  if (!data.valid() || !coordinate.valid() || H5DSattach_scale(data.get(), coordinate.get(), axis) < 0) {
    Fail(dataset, fmt::format("cannot attach the dimension scale {} to axis {}", scale, axis));
  }
}

namespace {
/// Opens `object` for attributes and removes an existing attribute `name` (so setters overwrite).
hid_t OpenForAttribute(hid_t file, const std::string& object, const std::string& name) {
  const hid_t id = H5Oopen(file, object.c_str(), H5P_DEFAULT);
  if (id >= 0 && H5Aexists(id, name.c_str()) > 0) H5Adelete(id, name.c_str());
  return id;
}
}  // namespace

void H5File::SetAttribute(const std::string& object, const std::string& name, const std::string& value) {
  Handle target(OpenForAttribute(file_, object, name), H5Oclose);
  if (!target.valid()) Fail(object, "cannot open object for attribute " + name);
  // Variable-length UTF-8: what h5py, xarray and netCDF read as a str (fixed-length strings come
  // back as bytes), and what the batch index uses too.
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(H5Acreate2(target.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT,
                              H5P_DEFAULT),
                   H5Aclose);
  const char* text = value.c_str();
  if (!attribute.valid() || H5Awrite(attribute.get(), type.get(), &text) < 0) {
    Fail(object, "cannot write attribute " + name);
  }
}

void H5File::SetAttribute(const std::string& object, const std::string& name, double value) {
  Handle target(OpenForAttribute(file_, object, name), H5Oclose);
  if (!target.valid()) Fail(object, "cannot open object for attribute " + name);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(H5Acreate2(target.get(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                              H5P_DEFAULT),
                   H5Aclose);
  if (!attribute.valid() || H5Awrite(attribute.get(), H5T_NATIVE_DOUBLE, &value) < 0) {
    Fail(object, "cannot write attribute " + name);
  }
}

void H5File::SetAttribute(const std::string& object, const std::string& name, std::int64_t value) {
  Handle target(OpenForAttribute(file_, object, name), H5Oclose);
  if (!target.valid()) Fail(object, "cannot open object for attribute " + name);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(H5Acreate2(target.get(), name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT,
                              H5P_DEFAULT),
                   H5Aclose);
  if (!attribute.valid() || H5Awrite(attribute.get(), H5T_NATIVE_INT64, &value) < 0) {
    Fail(object, "cannot write attribute " + name);
  }
}

std::string H5File::GetStringAttribute(const std::string& object, const std::string& name) const {
  Handle attribute(H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  if (!attribute.valid()) Fail(object, "no attribute " + name);
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  std::string value;
  if (!ReadStringAttribute(attribute.get(), type.get(), &value)) Fail(object, "cannot read attribute " + name);
  return value;
}

bool ReadStringAttribute(hid_t attribute, hid_t type, std::string* value) {
  if (H5Tget_class(type) != H5T_STRING) return false;
  Handle memory(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_cset(memory.get(), H5Tget_cset(type));  // HDF5 does not convert UTF-8 to ASCII
  if (H5Tis_variable_str(type) > 0) {  // layout 2 and the batch index
    H5Tset_size(memory.get(), H5T_VARIABLE);
    char* text = nullptr;
    if (H5Aread(attribute, memory.get(), &text) < 0) return false;
    *value = text != nullptr ? text : "";
    Handle space(H5Aget_space(attribute), H5Sclose);
    H5Dvlen_reclaim(memory.get(), space.get(), H5P_DEFAULT, &text);
    return true;
  }
  const std::size_t size = H5Tget_size(type);  // layout 1: fixed length
  std::string fixed(size, '\0');
  H5Tset_size(memory.get(), size);
  if (H5Aread(attribute, memory.get(), fixed.data()) < 0) return false;
  while (!fixed.empty() && fixed.back() == '\0') fixed.pop_back();
  *value = fixed;
  return true;
}

namespace {

/// The attribute `name` of `object` (to be closed by the caller), refused unless it holds exactly
/// one value: H5Aread writes every element, and an array attribute would overrun a scalar.
hid_t OpenSingleValueAttribute(hid_t file, const std::filesystem::path& path, const std::string& object,
                               const std::string& name) {
  const hid_t attribute = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (attribute < 0) throw IoError(fmt::format("{}: {}: no attribute {}", path.string(), object, name));
  Handle space(H5Aget_space(attribute), H5Sclose);
  if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1) {
    H5Aclose(attribute);
    throw IoError(fmt::format("{}: {}: attribute {} is not a single number", path.string(), object, name));
  }
  return attribute;
}

}  // namespace

double H5File::GetRealAttribute(const std::string& object, const std::string& name) const {
  Handle attribute(OpenSingleValueAttribute(file_, path_, object, name), H5Aclose);
  double value = 0.0;
  if (H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value) < 0) Fail(object, "cannot read attribute " + name + " as a number");
  return value;
}

std::int64_t H5File::GetIntegerAttribute(const std::string& object, const std::string& name) const {
  Handle attribute(OpenSingleValueAttribute(file_, path_, object, name), H5Aclose);
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  if (!type.valid() || H5Tget_class(type.get()) != H5T_INTEGER) Fail(object, "attribute " + name + " is not an integer");
  std::int64_t value = 0;
  if (H5Aread(attribute.get(), H5T_NATIVE_INT64, &value) < 0) Fail(object, "cannot read attribute " + name + " as an integer");
  return value;
}

Eigen::MatrixXd H5File::ReadMatrix(const std::string& path) const {
  Handle dataset(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) Fail(path, "no such dataset");
  Handle space(H5Dget_space(dataset.get()), H5Sclose);
  hsize_t dims[2] = {1, 1};
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0 || rank > 2) Fail(path, "expected a 0-, 1- or 2-dimensional dataset");
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  const Eigen::Index rows = rank >= 1 ? static_cast<Eigen::Index>(dims[0]) : 1;
  const Eigen::Index cols = rank == 2 ? static_cast<Eigen::Index>(dims[1]) : 1;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> data(rows, cols);
  if (data.size() > 0 &&
      H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0) {
    Fail(path, "cannot read dataset");
  }
  return data;
}

std::int64_t H5File::ElementCount(const std::string& path) const {
  Handle dataset(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) Fail(path, "no such dataset");
  Handle space(H5Dget_space(dataset.get()), H5Sclose);
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 0 || rank > 2) Fail(path, "expected a 0-, 1- or 2-dimensional dataset");
  const hssize_t points = H5Sget_simple_extent_npoints(space.get());
  if (points < 0) Fail(path, "has no readable extent");
  return static_cast<std::int64_t>(points);
}

std::vector<std::int64_t> H5File::ReadIndexVector(const std::string& path) const {
  Handle dataset(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) Fail(path, "no such dataset");
  Handle space(H5Dget_space(dataset.get()), H5Sclose);
  Handle type(H5Dget_type(dataset.get()), H5Tclose);
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 0 || rank > 1 || H5Tget_class(type.get()) != H5T_INTEGER) Fail(path, "expected a 1-D integer dataset");
  std::vector<std::int64_t> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get())));
  if (!values.empty() && H5Dread(dataset.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    Fail(path, "cannot read dataset");
  }
  return values;
}

void H5File::Flush() {
  for (RowAppender* appender : appenders_) appender->WriteBuffered(true);
  errno = 0;
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) Fail("/", "cannot flush" + SystemReason());
}

void H5File::FlushCompleted() {
  for (RowAppender* appender : appenders_) appender->WriteBuffered(false);
  errno = 0;
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) Fail("/", "cannot flush" + SystemReason());
}

static_assert(std::is_same_v<hsize_t, unsigned long long>, "RowAppender::dims_ holds hsize_t");

H5File::RowAppender::RowAppender(H5File& file, const std::string& path, int width, int chunk_rows,
                                 bool one_dimensional)
    : RowAppender(file, path, one_dimensional ? std::vector<int>{} : std::vector<int>{width}, chunk_rows) {
  if (one_dimensional && width != 1) file.Fail(path, "a one-dimensional row stream has width 1");
}

H5File::RowAppender::RowAppender(H5File& file, const std::string& path, const std::vector<int>& row_shape,
                                 int chunk_rows)
    : file_(file),
      path_(path),
      width_(std::accumulate(row_shape.begin(), row_shape.end(), 1, std::multiplies<>())),
      rank_(1 + static_cast<int>(row_shape.size())),
      chunk_rows_(chunk_rows > 0 ? chunk_rows : std::clamp((1 << 17) / std::max(width_, 1), 1, 64)),
      compress_(file.compress_rows_) {
  if (row_shape.size() > 2) file.Fail(path, "a row stream's rows have at most 2 dimensions");
  buffer_.assign(static_cast<std::size_t>(chunk_rows_) * static_cast<std::size_t>(width_), 0.0);
  file.EnsureGroup(Parent(path));
  // dims_: the dataset's shape with the row count first; the chunk is chunk_rows_ whole rows,
  // so a chunk's bytes are the same rows in C order whatever the row's own shape is.
  dims_ = {0, 1, 1};
  for (std::size_t i = 0; i < row_shape.size(); ++i) dims_[i + 1] = static_cast<hsize_t>(row_shape[i]);
  std::array<hsize_t, 3> max_dims = dims_;
  max_dims[0] = H5S_UNLIMITED;
  Handle space(H5Screate_simple(rank_, dims_.data(), max_dims.data()), H5Sclose);
  Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  std::array<hsize_t, 3> chunk = dims_;
  chunk[0] = static_cast<hsize_t>(chunk_rows_);
  for (int i = 1; i < rank_; ++i) chunk[i] = std::max<hsize_t>(chunk[i], 1);
  H5Pset_chunk(properties.get(), rank_, chunk.data());
  if (compress_) {
    // Shuffle first: the bytes of neighbouring doubles (exponents together) compress better and
    // faster than the doubles themselves; level 1 because runs are written as they integrate.
    // The chunks are encoded by storage_detail::ShuffleDeflate; this pipeline decodes them.
    H5Pset_shuffle(properties.get());
    H5Pset_deflate(properties.get(), kDeflateLevel);
  }
  dataset_ = H5Dcreate2(file.file_, path.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                        properties.get(), H5P_DEFAULT);
  if (dataset_ < 0) file.Fail(path, "cannot create extendible dataset");
  // Last: a constructor that throws must not leave its address in the file's list.
  file.appenders_.push_back(this);
  last_write_ = std::chrono::steady_clock::now();
}

H5File::RowAppender::~RowAppender() {
  try {
    WriteBuffered(true);
  } catch (const std::exception&) {
    // A destructor must not throw; the rows already in the file stay readable.
  }
  pending_.clear();  // waits for compressions still running
  auto& list = file_.appenders_;
  list.erase(std::remove(list.begin(), list.end(), this), list.end());
  if (dataset_ >= 0) H5Dclose(dataset_);
}

void H5File::RowAppender::Append(const Eigen::Ref<const Eigen::RowVectorXd>& row) {
  if (row.size() != width_) file_.Fail(path_, fmt::format("row of width {}, expected {}", row.size(), width_));
  std::copy(row.data(), row.data() + width_, buffer_.begin() + static_cast<std::ptrdiff_t>(buffered_) * width_);
  if (++buffered_ < chunk_rows_) return;
  ++full_chunks_;
  std::vector<double> full(buffer_.size(), 0.0);
  full.swap(buffer_);
  buffered_ = 0;
  Submit(std::move(full), full_chunks_ * chunk_rows_);
  WriteReady(false);
  // Bounded memory: when zlib falls behind, the caller waits for the oldest chunk.
  while (pending_.size() > 2) WriteFront();
}

void H5File::RowAppender::Submit(std::vector<double> values, std::int64_t rows_after) {
  if (failed_) return;
  const std::int64_t index = (rows_after - 1) / chunk_rows_;
  if (compress_) {
    pending_.push_back({index, rows_after, std::async(std::launch::async, [values = std::move(values)] {
                          return storage_detail::ShuffleDeflate(values, kDeflateLevel);
                        })});
  } else {
    pending_.push_back({index, rows_after, std::async(std::launch::deferred, [values = std::move(values)] {
                          const auto* bytes = reinterpret_cast<const std::uint8_t*>(values.data());
                          return std::vector<std::uint8_t>(bytes, bytes + values.size() * sizeof(double));
                        })});
  }
}

void H5File::RowAppender::WriteFront() {
  PendingChunk chunk = std::move(pending_.front());
  pending_.pop_front();
  try {
    const std::vector<std::uint8_t> bytes = chunk.bytes.get();  // rethrows a zlib failure
    errno = 0;
    const std::int64_t before = extent_;
    // The chunk must lie inside the extent when it is written (dims beyond rank_ are ignored).
    if (chunk.rows_after > extent_) {
      std::array<hsize_t, 3> new_dims = dims_;
      new_dims[0] = static_cast<hsize_t>(chunk.rows_after);
      if (H5Dset_extent(dataset_, new_dims.data()) < 0) file_.Fail(path_, "cannot extend dataset" + SystemReason());
      extent_ = chunk.rows_after;
    }
    const hsize_t offset[3] = {static_cast<hsize_t>(chunk.index * chunk_rows_), 0, 0};
    // Filter mask 0: every filter of the dataset's pipeline was applied.
    if (width_ > 0 && H5Dwrite_chunk(dataset_, H5P_DEFAULT, 0, offset, bytes.size(), bytes.data()) < 0) {
      const std::string reason = SystemReason();
      // Back to the rows that are there: a failed write never leaves rows that read back as zeros.
      std::array<hsize_t, 3> old_dims = dims_;
      old_dims[0] = static_cast<hsize_t>(before);
      if (H5Dset_extent(dataset_, old_dims.data()) >= 0) extent_ = before;
      file_.Fail(path_, "cannot append rows" + reason);
    }
    last_write_ = std::chrono::steady_clock::now();
  } catch (...) {
    // Nothing after a lost chunk is written: the dataset keeps the rows before it.
    failed_ = true;
    pending_.clear();
    throw;
  }
}

void H5File::RowAppender::WriteReady(bool wait) {
  while (!failed_ && !pending_.empty() &&
         (wait || pending_.front().bytes.wait_for(std::chrono::seconds(0)) != std::future_status::timeout)) {
    WriteFront();
  }
}

void H5File::RowAppender::WriteBuffered(bool wait) {
  // The current chunk so far, padded with zeros: HDF5 stores edge chunks at full size and never
  // shows the rows beyond the extent. A later full chunk replaces it (the queue is in order).
  // Without `wait` only a stream that has written nothing for kSlowStream seconds (a slow run:
  // seconds per output) submits its partial chunk, so a kill loses at most that much of it.
  const std::int64_t rows_now = rows();
  const bool slow = std::chrono::steady_clock::now() - last_write_ > std::chrono::seconds(kSlowStreamSeconds);
  if ((wait || (slow && pending_.empty())) && buffered_ > 0 && rows_now > partial_rows_) {
    Submit(buffer_, rows_now);
    partial_rows_ = rows_now;
  }
  WriteReady(wait);
}

}  // namespace pdeode
