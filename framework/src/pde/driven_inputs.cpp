#include "pdeode/pde/driven_inputs.h"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "pdeode/core/error.h"

namespace pdeode {

namespace {

SparseMatrix SelectColumns(const SparseMatrix& matrix, const std::vector<Eigen::Index>& columns) {
  std::vector<Eigen::Triplet<double>> entries;
  for (std::size_t j = 0; j < columns.size(); ++j) {
    for (SparseMatrix::InnerIterator it(matrix, columns[j]); it; ++it) {
      entries.emplace_back(it.row(), static_cast<Eigen::Index>(j), it.value());
    }
  }
  SparseMatrix result(matrix.rows(), static_cast<Eigen::Index>(columns.size()));
  result.setFromTriplets(entries.begin(), entries.end());
  return result;
}

}  // namespace

InputSplit InputSplit::Of(Eigen::Index inputs, const std::vector<Eigen::Index>& undriven, const std::string& key) {
  InputSplit split;
  for (const Eigen::Index input : undriven) {
    PDEODE_THROW_UNLESS(input >= 0 && input < inputs, "{}: the PDE has {} input(s), numbered 1 to {}; there is no input {}",
                        key, inputs, inputs, input + 1);
  }
  split.undriven = undriven;
  for (Eigen::Index j = 0; j < inputs; ++j) {
    if (std::find(undriven.begin(), undriven.end(), j) == undriven.end()) split.driven.push_back(j);
  }
  PDEODE_THROW_UNLESS(!split.driven.empty(), "{}: all {} input(s) of the PDE are listed; the controller needs one to drive",
                      key, inputs);
  return split;
}

SparseMatrix InputSplit::Driven(const SparseMatrix& B) const { return SelectColumns(B, driven); }
SparseMatrix InputSplit::Undriven(const SparseMatrix& B) const { return SelectColumns(B, undriven); }

DrivenInputs::DrivenInputs(std::shared_ptr<const PdeModel> full, InputSplit split)
    : full_(std::move(full)), split_(std::move(split)) {}

Eigen::MatrixXcd DrivenInputs::Columns(const Eigen::MatrixXcd& matrix) const {
  if (matrix.size() == 0) return matrix;  // "not available" stays so
  Eigen::MatrixXcd result(matrix.rows(), static_cast<Eigen::Index>(split_.driven.size()));
  for (std::size_t j = 0; j < split_.driven.size(); ++j) result.col(static_cast<Eigen::Index>(j)) = matrix.col(split_.driven[j]);
  return result;
}

ModelInfo DrivenInputs::Info() const {
  ModelInfo info = full_->Info();
  std::vector<std::string> names;
  for (const Eigen::Index j : split_.driven) {
    if (j < static_cast<Eigen::Index>(info.input_names.size())) names.push_back(info.input_names[static_cast<std::size_t>(j)]);
  }
  info.input_names = std::move(names);
  return info;
}

Eigen::MatrixXcd DrivenInputs::TransferFunction(Complex s) const { return Columns(full_->TransferFunction(s)); }

std::vector<Complex> DrivenInputs::KnownEigenvalues(int count) const { return full_->KnownEigenvalues(count); }

std::vector<UnstableMode> DrivenInputs::UnstableModes() const {
  std::vector<UnstableMode> modes = full_->UnstableModes();
  const auto select = [&](const Eigen::RowVectorXd& row) {
    if (row.size() == 0) return row;
    Eigen::RowVectorXd result(static_cast<Eigen::Index>(split_.driven.size()));
    for (std::size_t j = 0; j < split_.driven.size(); ++j) {
      const Eigen::Index from = split_.driven[j];
      result(static_cast<Eigen::Index>(j)) = from < row.size() ? row(from) : 0.0;
    }
    return result;
  };
  for (auto& mode : modes) {
    mode.input_coupling = select(mode.input_coupling);
    mode.input_coupling_imag = select(mode.input_coupling_imag);
  }
  return modes;
}

DiscreteSystem InputSplit::Restrict(DiscreteSystem system) const {
  system.B = Driven(system.B);
  system.D = Driven(system.D);
  for (auto& profile : system.profiles) {
    if (profile.input_map.size() > 0) profile.input_map = Driven(profile.input_map);
  }
  return system;
}

DiscreteSystem DrivenInputs::Discretize(int resolution) const { return split_.Restrict(full_->Discretize(resolution)); }

}  // namespace pdeode
