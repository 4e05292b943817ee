#pragma once
/// @file
/// The cascade a design works on: the scenario's plant and the plugin's PDE, with
///  - the finitely many unstable PDE modes moved into the ODE (paper, below Assumption 3.1 and
///    Example 5.1; Remarks 3.10 / 4.8 supply the J terms this creates), and
///  - where the plugin declares B not admissible, the first-order input filter of Remark 3.8
///    (ẋ_u = −x_u + v, u = x_u) placed in front of the PDE (actuator case).
/// Both are done on the exact view (transfer function) and on the discrete view alike.

#include <Eigen/Dense>

#include <memory>
#include <string>
#include <vector>

#include "pdeode/pde/operator.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/synthesis/problem.h"

namespace pdeode::synthesis {

/// The plant after the unstable PDE modes were moved in. Sizes (actuator): E n×n, F n×q,
/// J n×m, G p×n, H p×q. Sensor: E n×n, F n×m_u, G q×n, H q×m_u, J p×n.
struct AugmentedPlant {
  Eigen::MatrixXd E, F, G, H, J;
  Eigen::Index original_states{0};  ///< n of the scenario's plant; the rest are PDE modes
};

/// What a design method needs of the PDE it is handed (each method states its own, see
/// synthesis/design.h). The defaults are the Sylvester designs' needs: an exponentially stable
/// stable part (Assumptions 3.1 / 4.1) and the Remark 3.8 filter for a non-admissible input. The
/// backstepping laws act on the plain PDE (Dirichlet inputs are their setting) and bring their
/// own target damping (the undamped string), so they ask for neither.
struct PdeRequirements {
  bool exponentially_stable_part{true};
  bool filter_non_admissible_input{true};
};

/// The PDE as the design sees it: stable (after moving modes), possibly filtered.
class DesignPde {
 public:
  /// @throws InputError if the plugin does not support `role`; DesignError if `needs` asks for an
  ///         exponentially stable part and the PDE is not, once its unstable modes are moved.
  /// `filter`: the scenario's design.input_filter; it applies only when `needs` asks for the
  /// filter and the role is an actuator (`auto`: when the input is not admissible).
  DesignPde(const PdeModel& model, Role role, int resolution, const PdeRequirements& needs = {},
            const InputFilter& filter = {});

  /// G_s(s): the stable part's transfer function, times p / (s + p) when filtered.
  Eigen::MatrixXcd Transfer(Complex s) const;
  /// The stable part's transfer function without the filter (the PDE's own).
  Eigen::MatrixXcd UnfilteredTransfer(Complex s) const;
  /// The growth bound the contour must stay right of (< 0), with the filter pole when filtered.
  double stable_abscissa() const { return stable_abscissa_; }
  /// The same bound for UnfilteredTransfer.
  double unfiltered_abscissa() const { return unfiltered_abscissa_; }
  const std::vector<UnstableMode>& moved_modes() const { return moved_modes_; }
  bool filtered() const { return filtered_; }
  double filter_pole() const { return filter_pole_; }  ///< p of x_u' = p (v − x_u) when filtered
  /// Why the design runs outside the paper's hypotheses, if it does (e.g. the filter turned off
  /// in front of a non-admissible input): shown as design warnings.
  const std::vector<std::string>& notes() const { return notes_; }
  int inputs() const { return inputs_; }    ///< m (of the PDE as designed for)
  int outputs() const { return outputs_; }  ///< q
  int resolution() const { return resolution_; }  ///< N given to Discretize

  /// The moved modes in real form, k = Σ states() coordinates (1 per real mode, 2 per pair, in
  /// the order of moved_modes(); see UnstableMode): ζ' = Λ ζ + (input coupling) u, the PDE
  /// output gains (output coupling) ζ.
  Eigen::Index moved_states() const { return moved_generator_.rows(); }
  /// The first coordinate of moved_modes()[j].
  Eigen::Index mode_offset(std::size_t j) const { return mode_offsets_[j]; }
  const Eigen::MatrixXd& moved_generator() const { return moved_generator_; }             ///< Λ, k × k
  const Eigen::MatrixXd& moved_output_coupling() const { return moved_output_coupling_; }  ///< q × k
  const Eigen::MatrixXd& moved_input_coupling() const { return moved_input_coupling_; }    ///< k × m

  /// The discrete view used by the design and the simulation: the plugin's, plus the filter
  /// state (last m states) when filtered. Unstable modes stay in it; `mode_right` (N × k) and
  /// `mode_left` (N × k) span A_h's right and left invariant subspaces at them in the same real
  /// form (a pair: [Re r, Im r] and [2 Re y, −2 Im y] for A_h r = λ_h r, yᵀ A_h = λ_h yᵀ,
  /// yᵀ r = 1), mode_leftᵀ mode_right = I, scaled so that C_h mode_right matches the plugin's C φ.
  const DiscreteSystem& discrete() const { return discrete_; }
  const Eigen::MatrixXd& mode_right() const { return mode_right_; }
  const Eigen::MatrixXd& mode_left() const { return mode_left_; }
  /// σ(mode_leftᵀ A_h mode_right): one per moved coordinate (a pair gives λ_h and its conjugate).
  const Eigen::VectorXcd& discrete_mode_eigenvalues() const { return discrete_mode_eigenvalues_; }
  const PdeModel& model() const { return model_; }
  const ModelInfo& info() const { return info_; }

 private:
  const PdeModel& model_;
  ModelInfo info_;
  std::vector<UnstableMode> moved_modes_;
  bool filtered_{false};
  double filter_pole_{1.0};
  std::vector<std::string> notes_;
  int inputs_{0};
  int outputs_{0};
  int resolution_{0};
  double stable_abscissa_{-1.0};
  double unfiltered_abscissa_{-1.0};
  DiscreteSystem discrete_;
  std::vector<Eigen::Index> mode_offsets_;
  Eigen::MatrixXd moved_generator_, moved_output_coupling_, moved_input_coupling_;
  Eigen::MatrixXd mode_right_, mode_left_;
  Eigen::VectorXcd discrete_mode_eigenvalues_;
};

/// The discrete system with the Remark 3.8 input filter x_u' = p (v − x_u) in front: state
/// [z; x_u], input v.
DiscreteSystem WithInputFilter(const DiscreteSystem& plain, double pole);

/// The bound plant with the PDE's unstable modes moved in (sizes were checked by BindPlant).
AugmentedPlant AugmentPlant(const PlantMatrices& plant, const DesignPde& pde, Role role);

}  // namespace pdeode::synthesis
