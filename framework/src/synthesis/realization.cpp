#include "pdeode/synthesis/realization.h"

#include <utility>

#include "pdeode/core/error.h"

namespace pdeode::synthesis {

namespace {

/// [a; b] stacked (same number of columns), as one dense matrix.
Eigen::MatrixXd Stack(const Eigen::MatrixXd& top, const Eigen::MatrixXd& bottom) {
  Eigen::MatrixXd stacked(top.rows() + bottom.rows(), std::max(top.cols(), bottom.cols()));
  stacked << top, bottom;
  return stacked;
}

Eigen::MatrixXd Beside(const Eigen::MatrixXd& left, const Eigen::MatrixXd& right) {
  Eigen::MatrixXd joined(std::max(left.rows(), right.rows()), left.cols() + right.cols());
  joined << left, right;
  return joined;
}

/// The Luenberger copy A + L C of the cascade (its y-port is −L, its u-port B). L is (n + N) × p,
/// dense in general (V L_ζ, Π2 L), so L C has a dense column per entry of C: kept as a rank-p term.
numerics::SparsePlusLowRank LuenbergerCopy(const DiscreteCascade& cascade, const SparseMatrix& l) {
  numerics::SparsePlusLowRank copy(cascade.A);
  copy.Add(l, cascade.C, 0.0);
  return copy;
}

}  // namespace

const char* ToString(Signal signal) {
  switch (signal) {
    case Signal::kCascadeState: return "x";
    case Signal::kMeasurement: return "y";
    case Signal::kPlantInput: return "u";
  }
  return "?";
}

const RealizationInput* ControllerRealization::Input(Signal signal) const {
  for (const auto& input : inputs) {
    if (input.signal == signal) return &input;
  }
  return nullptr;
}

ControllerRealization StateFeedbackRealization(const Eigen::MatrixXd& k_w, const Eigen::MatrixXd& k_z,
                                               std::string law) {
  PDEODE_DEMAND(k_w.rows() == k_z.rows());
  ControllerRealization realization;
  realization.output = ControllerRealization::Output::kControl;
  realization.law = std::move(law);
  const Eigen::Index m = k_w.rows();
  const Eigen::Index size = k_w.cols() + k_z.cols();
  realization.A = numerics::SparsePlusLowRank(SparseMatrix(0, 0));
  realization.C = SparseMatrix(m, 0);
  realization.inputs.push_back({Signal::kCascadeState, SparseMatrix(0, size), ToSparse(Beside(k_w, k_z))});
  return realization;
}

ControllerRealization ObserverBasedRealization(const DiscreteCascade& cascade, const Eigen::MatrixXd& l_w,
                                               const Eigen::MatrixXd& l_z, const Eigen::MatrixXd& k_w,
                                               const Eigen::MatrixXd& k_z, std::string law) {
  const Eigen::Index n = cascade.plant_states, big_n = cascade.pde_states;
  PDEODE_DEMAND(l_w.rows() == n && l_z.rows() == big_n && k_w.cols() == n && k_z.cols() == big_n);
  const SparseMatrix l = ToSparse(Stack(l_w, l_z));
  const SparseMatrix k = ToSparse(Beside(k_w, k_z));
  ControllerRealization realization;
  realization.output = ControllerRealization::Output::kControl;
  realization.law = std::move(law);
  // x̂' = (A + L C + B K) x̂ − L y: the feedback B K has the rows of B (boundary nodes and the
  // plant's J rows), each as long as K: a rank-m term.
  realization.A = LuenbergerCopy(cascade, l);
  realization.A.Add(cascade.B, k, 0.0);
  realization.C = k;
  realization.inputs.push_back({Signal::kMeasurement, SparseMatrix(-l), SparseMatrix(k.rows(), l.cols())});
  realization.blocks = {{"controller_w", 0, n}, {"controller_z", n, big_n}};
  return realization;
}

ControllerRealization CascadeObserverRealization(const DiscreteCascade& cascade, const Eigen::MatrixXd& l_w,
                                                 const Eigen::MatrixXd& l_z, std::string law) {
  const Eigen::Index n = cascade.plant_states, big_n = cascade.pde_states;
  PDEODE_DEMAND(l_w.rows() == n && l_z.rows() == big_n);
  const SparseMatrix l = ToSparse(Stack(l_w, l_z));
  ControllerRealization realization;
  realization.output = ControllerRealization::Output::kPlantEstimate;
  realization.law = std::move(law);
  realization.A = LuenbergerCopy(cascade, l);
  SparseMatrix select(n, n + big_n);  // ŵ = [I 0] x̂
  for (Eigen::Index i = 0; i < n; ++i) select.insert(i, i) = 1.0;
  select.makeCompressed();
  realization.C = select;
  realization.inputs.push_back({Signal::kMeasurement, SparseMatrix(-l), SparseMatrix(n, l.cols())});
  realization.inputs.push_back({Signal::kPlantInput, cascade.B, SparseMatrix(n, cascade.inputs())});
  realization.blocks = {{"w_hat", 0, n}, {"z_hat", n, big_n}};
  return realization;
}

CascadeGain ObserverGainOnCascade(const Eigen::MatrixXd& augmented, Eigen::Index plant_states,
                                  Eigen::Index pde_states, const Eigen::MatrixXd& mode_right) {
  CascadeGain gain;
  gain.on_w = augmented.topRows(plant_states);
  gain.on_z = Eigen::MatrixXd::Zero(pde_states, augmented.cols());
  if (mode_right.cols() > 0) gain.on_z = mode_right * augmented.bottomRows(mode_right.cols());
  return gain;
}

}  // namespace pdeode::synthesis
