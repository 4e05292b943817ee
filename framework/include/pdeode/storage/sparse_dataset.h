#pragma once
/// @file
/// A sparse matrix in an HDF5 group, as scipy.sparse.csc_matrix((data, indices, indptr), shape)
/// reads it: datasets `data` (float64, the nonzeros column by column), `indices` (int64, their
/// rows), `indptr` (int64, cols + 1 column starts); attributes `format` = "csc", `rows`, `cols`.
/// Written from and read into a compressed Eigen::SparseMatrix<double> exactly (same structure,
/// same bits), so a matrix read back drives a loop bit for bit as the original did.

#include <Eigen/SparseCore>

#include <cstdint>
#include <string>

#include "pdeode/storage/h5_file.h"

namespace pdeode {

void WriteSparseMatrix(H5File& file, const std::string& group, const Eigen::SparseMatrix<double>& matrix);

/// @throws IoError naming the file and group when it is not such a matrix (missing parts,
///         inconsistent sizes, rows out of range or unsorted within a column) or when it holds
///         more than `max_nonzeros` values or more than `max_dimension` rows or columns (checked
///         before anything is allocated).
Eigen::SparseMatrix<double> ReadSparseMatrix(const H5File& file, const std::string& group, std::int64_t max_nonzeros,
                                             std::int64_t max_dimension);

}  // namespace pdeode
