#pragma once
/// @file
/// What every design hands to the simulation: one linear system that reads signals of the
/// discrete cascade (synthesis/discrete_cascade.h) and produces the control u (controllers) or
/// the estimate ŵ (observers),
///     x_c' = A_c x_c + Σ B_s s,   out = C_c x_c + Σ D_s s,   s ∈ {x = [w; z_h], y, u_plant},
/// with sparse blocks (A_c with a low-rank part). The closed loop is one generic interconnection of the cascade with it
/// (simulation/closed_loop.h), whatever method made the design.
///
/// The three shapes the designs use:
///  - static state feedback u = K_w w + K_z z_h (Theorem 3.4; backstepping laws): no states;
///  - observer-based feedback (Theorem 3.7; backstepping with the separation principle): a copy
///    x̂ = [w̃; z̃] of the discrete cascade, x̂' = A x̂ + B u + L (C x̂ − y), u = K x̂;
///  - cascade observer (Theorem 4.4 with Remark 4.8): x̂' = A x̂ + B u + L (C x̂ − y), ŵ = [I 0] x̂.
/// With unstable PDE modes moved into the ODE, the design's augmented ODE state [w; ζ] and the
/// stable part z_s of the PDE are one discrete PDE state: ζ = Uᵀ z_h and z_s = (I − V Uᵀ) z_h
/// (V, U the discrete right and left eigenvectors at the moved modes). The copy therefore keeps
/// the full discrete PDE once, and the moved modes' share of the observer gain enters as V L_ζ:
/// every controller state is driven and read, none is duplicated.

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <string>
#include <vector>

#include "pdeode/numerics/sparse_plus_low_rank.h"
#include "pdeode/synthesis/discrete_cascade.h"

namespace pdeode::synthesis {

/// A signal of the open cascade a realization can read.
enum class Signal {
  kCascadeState,  ///< x = [w; z_h]: state feedback
  kMeasurement,   ///< y
  kPlantInput,    ///< the sensor plant's known input u (observers only)
};
const char* ToString(Signal signal);

struct RealizationInput {
  Signal signal{Signal::kMeasurement};
  SparseMatrix B;  ///< n_c × (signal size)
  SparseMatrix D;  ///< outputs × (signal size)
};

struct ControllerRealization {
  enum class Output { kControl, kPlantEstimate };
  Output output{Output::kControl};  ///< u into the cascade, or ŵ (not fed back)
  std::string law;                  ///< what it realizes, e.g. "Theorem 3.7 output feedback"
  /// n_c × n_c, a sparse part and the gains' low-rank terms (an observer's L C and B K): the
  /// interconnection decides which to fold (simulation/closed_loop.h).
  numerics::SparsePlusLowRank A;
  SparseMatrix C;                   ///< outputs × n_c
  std::vector<RealizationInput> inputs;
  std::vector<StateBlock> blocks;   ///< named ranges of x_c
  Eigen::Index states() const { return A.rows(); }
  Eigen::Index outputs() const { return C.rows(); }
  /// The input port reading `signal`, or null.
  const RealizationInput* Input(Signal signal) const;
};

/// u = K_w w + K_z z_h (K_w m × n, K_z m × N).
ControllerRealization StateFeedbackRealization(const Eigen::MatrixXd& k_w, const Eigen::MatrixXd& k_z,
                                               std::string law);

/// x̂' = A x̂ + B u + L (C x̂ − y), u = K x̂, with L = [l_w; l_z] (n × p over N × p) and
/// K = [k_w, k_z]. States: controller_w (n), controller_z (N).
ControllerRealization ObserverBasedRealization(const DiscreteCascade& cascade, const Eigen::MatrixXd& l_w,
                                               const Eigen::MatrixXd& l_z, const Eigen::MatrixXd& k_w,
                                               const Eigen::MatrixXd& k_z, std::string law);

/// An observer gain on the design's augmented ODE coordinates [w; ζ] ((n + k) × p), put onto the
/// discrete cascade (N PDE states): its w rows, and its ζ rows acting along V (`mode_right`,
/// N × k; k = 0 when no mode was moved).
struct CascadeGain {
  Eigen::MatrixXd on_w;  ///< n × p
  Eigen::MatrixXd on_z;  ///< N × p
};
CascadeGain ObserverGainOnCascade(const Eigen::MatrixXd& augmented, Eigen::Index plant_states,
                                  Eigen::Index pde_states, const Eigen::MatrixXd& mode_right);

/// x̂' = A x̂ + B u + L (C x̂ − y), output ŵ = [I 0] x̂. States: w_hat (n), z_hat (N).
ControllerRealization CascadeObserverRealization(const DiscreteCascade& cascade, const Eigen::MatrixXd& l_w,
                                                 const Eigen::MatrixXd& l_z, std::string law);

}  // namespace pdeode::synthesis
