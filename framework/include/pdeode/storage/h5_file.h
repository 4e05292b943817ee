#pragma once
/// @file
/// A small RAII layer over the HDF5 C API: files, groups, matrices, attributes and extendible,
/// chunked, compressed datasets that grow row by row. Every failure becomes an IoError naming
/// the file and the object path. Layout conventions (docs/hdf5-layout.md):
///  - matrices are stored row-major as (rows × cols) doubles, exactly as h5py shows them;
///  - complex vectors (eigenvalues) are stored as (n × 2) doubles [re, im].

#include <Eigen/Dense>

#include <cstdint>
#include <filesystem>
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
  void WriteComplexVector(const std::string& path, const Eigen::VectorXcd& vector);
  void WriteScalar(const std::string& path, double value);
  /// Attributes on an existing object ("/" for the file).
  void SetAttribute(const std::string& object, const std::string& name, const std::string& value);
  void SetAttribute(const std::string& object, const std::string& name, double value);
  void SetAttribute(const std::string& object, const std::string& name, std::int64_t value);
  std::string GetStringAttribute(const std::string& object, const std::string& name) const;
  /// A numeric (float or integer) scalar attribute, converted to double.
  double GetRealAttribute(const std::string& object, const std::string& name) const;
  Eigen::MatrixXd ReadMatrix(const std::string& path) const;
  bool Exists(const std::string& path) const;
  void Flush();

  /// The filter of the row streams created from now on: byte shuffle + deflate level 1 (the
  /// default), or none.
  void SetRowCompression(bool compress) { compress_rows_ = compress; }

  /// A dataset of shape (rows × width) that grows by appending rows; chunked, and compressed
  /// unless SetRowCompression(false).
  /// Rows are buffered up to one chunk (so memory is bounded by the chunk, not the horizon) and
  /// written when the chunk is full or the file is flushed.
  class RowAppender {
   public:
    RowAppender(H5File& file, const std::string& path, int width, int chunk_rows = 64);
    ~RowAppender();
    RowAppender(const RowAppender&) = delete;
    RowAppender& operator=(const RowAppender&) = delete;
    void Append(const Eigen::Ref<const Eigen::RowVectorXd>& row);
    std::int64_t rows() const { return rows_ + buffered_; }
    /// Writes the buffered rows (called by H5File::Flush).
    void WriteBuffered();

   private:
    H5File& file_;
    std::string path_;
    std::int64_t dataset_{-1};
    int width_{0};
    int chunk_rows_{0};
    std::int64_t rows_{0};      ///< rows in the file
    int buffered_{0};           ///< rows waiting in buffer_
    std::vector<double> buffer_;
  };

 private:
  friend class RowAppender;
  [[noreturn]] void Fail(const std::string& object, const std::string& what) const;
  std::filesystem::path path_;
  std::int64_t file_{-1};
  std::vector<RowAppender*> appenders_;
  bool compress_rows_{true};
};

}  // namespace pdeode
