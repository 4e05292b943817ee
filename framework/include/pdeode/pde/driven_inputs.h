#pragma once
/// @file
/// A PDE seen through the inputs a controller drives. Output regulation (docs/regulation.md) lets
/// some of a plugin's inputs carry disturbances instead (the rod's boundary flux, a second plate
/// segment): the design sees G(s) and B_h with those columns removed, and the closed loop adds
/// them back as exogenous inputs, B_h,d d_z(t).
#include <Eigen/SparseCore>

#include <memory>
#include <string>
#include <vector>

#include "pdeode/pde/operator.h"

namespace pdeode {

/// The columns of a PDE's input matrix split into those a controller drives and the others.
struct InputSplit {
  std::vector<Eigen::Index> driven;    ///< in the plugin's order
  std::vector<Eigen::Index> undriven;  ///< as listed
  /// @throws InputError (naming `key`) for an input the PDE does not have, or when none is left driven.
  static InputSplit Of(Eigen::Index inputs, const std::vector<Eigen::Index>& undriven, const std::string& key);
  SparseMatrix Driven(const SparseMatrix& B) const;
  SparseMatrix Undriven(const SparseMatrix& B) const;
  /// The discrete view with only the driven inputs (B, D and the profiles' input maps).
  DiscreteSystem Restrict(DiscreteSystem full) const;
};

/// `full` with only `split.driven` as inputs, in every view (G's columns, B_h's, the unstable
/// modes' input couplings, the input names). The model is owned.
class DrivenInputs final : public PdeModel {
 public:
  DrivenInputs(std::shared_ptr<const PdeModel> full, InputSplit split);

  ModelInfo Info() const override;
  Eigen::MatrixXcd TransferFunction(Complex s) const override;
  std::vector<Complex> KnownEigenvalues(int count) const override;
  std::vector<UnstableMode> UnstableModes() const override;
  DiscreteSystem Discretize(int resolution) const override;

  const PdeModel& full() const { return *full_; }
  const InputSplit& split() const { return split_; }

 private:
  Eigen::MatrixXcd Columns(const Eigen::MatrixXcd& matrix) const;
  std::shared_ptr<const PdeModel> full_;
  InputSplit split_;
};

}  // namespace pdeode
