#include "pdeode/storage/sparse_dataset.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "pdeode/core/error.h"

namespace pdeode {

void WriteSparseMatrix(H5File& file, const std::string& group, const Eigen::SparseMatrix<double>& matrix) {
  Eigen::SparseMatrix<double> compressed = matrix;
  compressed.makeCompressed();
  const Eigen::Index nonzeros = compressed.nonZeros();
  const Eigen::Index cols = compressed.cols();
  std::vector<std::int64_t> indices(compressed.innerIndexPtr(), compressed.innerIndexPtr() + nonzeros);
  std::vector<std::int64_t> indptr(compressed.outerIndexPtr(), compressed.outerIndexPtr() + cols + 1);
  file.EnsureGroup(group);
  file.WriteVector(group + "/data", Eigen::Map<const Eigen::VectorXd>(compressed.valuePtr(), nonzeros));
  file.WriteIndexVector(group + "/indices", indices);
  file.WriteIndexVector(group + "/indptr", indptr);
  file.SetAttribute(group, "format", std::string("csc"));
  file.SetAttribute(group, "rows", static_cast<std::int64_t>(compressed.rows()));
  file.SetAttribute(group, "cols", static_cast<std::int64_t>(cols));
}

Eigen::SparseMatrix<double> ReadSparseMatrix(const H5File& file, const std::string& group, std::int64_t max_nonzeros,
                                             std::int64_t max_dimension) {
  const auto fail = [&](const std::string& what) -> void {
    throw IoError(fmt::format("{}: {}: not a stored sparse matrix: {}", file.path().string(), group, what));
  };
  for (const char* part : {"/data", "/indices", "/indptr"}) {
    if (!file.Exists(group + part)) fail(std::string("no dataset ") + (part + 1));
  }
  if (file.GetStringAttribute(group, "format") != "csc") fail("format is not csc");
  const double rows_value = file.GetRealAttribute(group, "rows");
  const double cols_value = file.GetRealAttribute(group, "cols");
  if (!(rows_value >= 0 && rows_value <= static_cast<double>(max_dimension) && cols_value >= 0 &&
        cols_value <= static_cast<double>(max_dimension))) {
    fail(fmt::format("shape {} x {}: expected at most {} rows and columns", rows_value, cols_value, max_dimension));
  }
  const auto rows = static_cast<Eigen::Index>(rows_value);
  const auto cols = static_cast<Eigen::Index>(cols_value);
  const std::int64_t nonzeros = file.ElementCount(group + "/data");
  // Eigen's sparse matrices index with int.
  const std::int64_t limit = std::min<std::int64_t>(max_nonzeros, std::numeric_limits<int>::max());
  if (nonzeros > limit) fail(fmt::format("{} values: expected at most {}", nonzeros, limit));
  if (file.ElementCount(group + "/indices") != nonzeros) fail("indices and data differ in length");
  if (file.ElementCount(group + "/indptr") != cols + 1) fail("indptr does not have cols + 1 entries");
  const Eigen::MatrixXd data = file.ReadMatrix(group + "/data");
  const std::vector<std::int64_t> indices = file.ReadIndexVector(group + "/indices");
  const std::vector<std::int64_t> indptr = file.ReadIndexVector(group + "/indptr");
  if (indptr.front() != 0 || indptr.back() != nonzeros) fail("indptr does not run from 0 to the number of values");
  std::vector<int> inner(indices.size());
  std::vector<int> outer(indptr.size());
  for (Eigen::Index j = 0; j < cols; ++j) {
    const std::int64_t begin = indptr[static_cast<std::size_t>(j)];
    const std::int64_t end = indptr[static_cast<std::size_t>(j) + 1];
    if (end < begin) fail(fmt::format("indptr decreases at column {}", j));
    if (end > nonzeros) fail(fmt::format("indptr runs past the {} values at column {}", nonzeros, j));
    for (std::int64_t k = begin; k < end; ++k) {
      const std::int64_t row = indices[static_cast<std::size_t>(k)];
      if (row < 0 || row >= rows) fail(fmt::format("row index {} out of range in column {}", row, j));
      if (k > begin && row <= indices[static_cast<std::size_t>(k) - 1]) {
        fail(fmt::format("row indices not increasing in column {}", j));
      }
      inner[static_cast<std::size_t>(k)] = static_cast<int>(row);
    }
  }
  for (std::size_t j = 0; j < indptr.size(); ++j) outer[j] = static_cast<int>(indptr[j]);
  const Eigen::Map<const Eigen::SparseMatrix<double>> view(rows, cols, static_cast<Eigen::Index>(nonzeros),
                                                           outer.data(), inner.data(), data.data());
  return Eigen::SparseMatrix<double>(view);
}

}  // namespace pdeode
