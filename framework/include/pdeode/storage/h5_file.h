#pragma once
/// @file
/// A small RAII layer over the HDF5 C API: files, groups, matrices, attributes and extendible,
/// chunked, compressed datasets that grow row by row. Every failure becomes an IoError naming
/// the file and the object path. Layout conventions (docs/hdf5-layout.md):
///  - matrices are stored row-major as (rows × cols) doubles, exactly as h5py shows them;
///  - complex vectors (eigenvalues) are stored as (n × 2) doubles [re, im].

#include <Eigen/Dense>

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <future>
#include <string>
#include <vector>

namespace pdeode {

class H5File {
 public:
  enum class Mode { kCreateNew, kTruncate, kReadOnly, kReadWrite };  ///< kReadWrite: add to a file
  H5File(const std::filesystem::path& path, Mode mode);
  ~H5File();
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;

  const std::filesystem::path& path() const { return path_; }

  /// Creates `group` (and its parents) if missing.
  void EnsureGroup(const std::string& group);
  void WriteMatrix(const std::string& path, const Eigen::MatrixXd& matrix);
  void WriteVector(const std::string& path, const Eigen::VectorXd& vector);
  void WriteIndexVector(const std::string& path, const std::vector<std::int64_t>& indices);  ///< int64
  /// `values` as an int64 table of `columns` columns (C order: row after row).
  void WriteIndexTable(const std::string& path, const std::vector<std::int64_t>& values, int columns);
  /// A virtual dataset at `path`: row `row` of the dataset `source` in this file (its first axis
  /// indexed), flattened to one axis. Readers see the row's values; nothing is copied.
  void CreateRowView(const std::string& path, const std::string& source, std::int64_t row);
  void WriteComplexVector(const std::string& path, const Eigen::VectorXcd& vector);
  void WriteScalar(const std::string& path, double value);
  /// Makes the 1-D dataset `path` a dimension scale named `name` (a netCDF coordinate variable).
  void MakeDimensionScale(const std::string& path, const std::string& name);
  /// Attaches the scale `scale` to axis `axis` of `dataset` (xarray then shows it as a coordinate).
  void AttachDimensionScale(const std::string& dataset, const std::string& scale, unsigned axis);
  /// Attributes on an existing object ("/" for the file).
  void SetAttribute(const std::string& object, const std::string& name, const std::string& value);
  void SetAttribute(const std::string& object, const std::string& name, double value);
  void SetAttribute(const std::string& object, const std::string& name, std::int64_t value);
  std::string GetStringAttribute(const std::string& object, const std::string& name) const;
  /// A numeric (float or integer) scalar attribute, converted to double.
  double GetRealAttribute(const std::string& object, const std::string& name) const;
  /// A scalar attribute stored as an integer (SetAttribute's int64), read exactly; a float or
  /// any other type is refused (a double cannot hold every int64, and NaN none).
  std::int64_t GetIntegerAttribute(const std::string& object, const std::string& name) const;
  Eigen::MatrixXd ReadMatrix(const std::string& path) const;
  /// An integer dataset of rank 0 or 1, as int64 (HDF5 converts narrower integer types).
  std::vector<std::int64_t> ReadIndexVector(const std::string& path) const;
  /// The number of values in the dataset `path` (rank 0, 1 or 2), read before reading it: a
  /// file from elsewhere is checked against what the reader expects before anything is allocated.
  std::int64_t ElementCount(const std::string& path) const;
  bool Exists(const std::string& path) const;
  /// Whether the existing object `object` ("/" for the file) has the attribute `name`.
  bool HasAttribute(const std::string& object, const std::string& name) const;
  /// Writes every row appended so far (waiting for their compression) and flushes the file.
  void Flush();
  /// Writes the full chunks whose compression has finished and flushes: what a kill leaves
  /// readable, without making the caller wait for zlib. Partial chunks are written only by
  /// Flush(), or by a stream that wrote nothing for 5 s: every rewrite of a chunk frees file
  /// space that HDF5 may reuse before the next flush, and a killed writer's index could then
  /// point at other data, so rewrites are kept rare.
  void FlushCompleted();

  /// The filter of the row streams created from now on: byte shuffle + deflate level 1 (the
  /// default), or none.
  void SetRowCompression(bool compress) { compress_rows_ = compress; }

  /// A dataset of shape (rows × width) that grows by appending rows; chunked, and compressed
  /// unless SetRowCompression(false). Rows are buffered up to one chunk; a full chunk is
  /// compressed on another thread (shuffle + deflate, exactly HDF5's filters) and written with
  /// H5Dwrite_chunk when done, so the caller does not wait for zlib. At most two chunks per
  /// dataset are in flight (memory is bounded by three chunks, not the horizon); HDF5 itself is
  /// only called from the owner's thread. After a failed chunk nothing more is written.
  class RowAppender {
   public:
    /// `chunk_rows` 0: 64 rows, fewer for wide rows so that a chunk holds about 1 MiB (a wide
    /// profile's chunk then fills within a few outputs, which bounds what a kill loses).
    /// `one_dimensional` (width 1): a dataset of shape (rows), e.g. the time axis.
    RowAppender(H5File& file, const std::string& path, int width, int chunk_rows = 0, bool one_dimensional = false);
    /// Rows of shape `row_shape` (empty: scalars, {w}: vectors, {n_y, n_x}: 2-D profiles): a
    /// dataset of shape (rows, row_shape...); Append takes each row flattened in C order.
    RowAppender(H5File& file, const std::string& path, const std::vector<int>& row_shape, int chunk_rows = 0);
    ~RowAppender();
    RowAppender(const RowAppender&) = delete;
    RowAppender& operator=(const RowAppender&) = delete;
    void Append(const Eigen::Ref<const Eigen::RowVectorXd>& row);
    std::int64_t rows() const { return full_chunks_ * chunk_rows_ + buffered_; }
    /// With `wait`: every row appended so far goes into the file (the current chunk padded; it is
    /// rewritten only if rows follow). Without: the full chunks whose compression has finished.
    /// (H5File::Flush / FlushCompleted.)
    void WriteBuffered(bool wait = true);

   private:
    /// One chunk on its way to the file: chunk `index`, whose rows end at `rows_after`.
    struct PendingChunk {
      std::int64_t index;
      std::int64_t rows_after;
      std::future<std::vector<std::uint8_t>> bytes;
    };
    void Submit(std::vector<double> values, std::int64_t rows_after);
    void WriteFront();
    void WriteReady(bool wait);

    H5File& file_;
    std::string path_;
    std::int64_t dataset_{-1};
    int width_{0};
    int rank_{2};
    std::array<unsigned long long, 3> dims_{};  ///< hsize_t: (rows in the file, row shape...)
    int chunk_rows_{0};
    bool compress_{true};
    std::int64_t full_chunks_{0};   ///< chunks filled (submitted or written)
    std::int64_t extent_{0};        ///< rows of the dataset in the file
    std::int64_t partial_rows_{0};  ///< rows_after of the last partial chunk submitted
    int buffered_{0};               ///< rows of the current chunk in buffer_
    std::vector<double> buffer_;
    std::deque<PendingChunk> pending_;
    bool failed_{false};
    std::chrono::steady_clock::time_point last_write_;
    static constexpr int kSlowStreamSeconds = 5;
  };

 private:
  friend class RowAppender;
  static constexpr int kDeflateLevel = 1;
  [[noreturn]] void Fail(const std::string& object, const std::string& what) const;
  std::filesystem::path path_;
  std::int64_t file_{-1};
  std::vector<RowAppender*> appenders_;
  bool compress_rows_{true};
};

}  // namespace pdeode
