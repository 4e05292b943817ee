#pragma once
/// @file
/// The closed loop as one sparse linear system  ẋ = A_cl x + B_ex d(t): the discrete cascade
/// x_p = [w; z_h] (synthesis/discrete_cascade.h) interconnected with one controller or observer
/// realization x_c (synthesis/realization.h), x = [x_p; x_c]:
///  - a controller's output is the cascade's input: u = K_x x_p + D_y y + C_c x_c + d(t);
///  - an observer's plant input is d(t) itself, and it reads y and d; e = w − ŵ;
///  - open loop: x = x_p, u = d(t).
/// No branch per design method: every design arrives as a realization. Assembly is sparse
/// products only, O(nnz) in time and memory. A gain's term (B K, L C, the feed of u) that would
/// more than double the loop's sparse part is kept factored in A's low-rank part (a plate's input
/// segment makes N/2 dense rows of it); the rod's, a boundary node's, is folded. The simulated cascade may differ from the one the
/// realization was built on (perturb section); it must have the same discrete state size.

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <optional>
#include <string>
#include <vector>

#include "pdeode/numerics/sparse_plus_low_rank.h"
#include "pdeode/pde/operator.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/synthesis/discrete_cascade.h"
#include "pdeode/synthesis/realization.h"

namespace pdeode::simulation {

using synthesis::StateBlock;

/// What a regulating loop adds (simulation/regulation_loop.h): the exogenous vector is
/// q = [d_u; r; d_p] and e = error x + error_ex q.
struct RegulationLoop {
  std::vector<double> frequencies;  ///< the internal model's ω_k
  Eigen::Index plant_states{0};     ///< the scenario's n: w is x[0, n), η follows
  StateBlock internal_model{"internal_model", 0, 0};
  Eigen::Index measurements{0};     ///< the plant's p: the first rows of Y (the rest read η)
  Eigen::Index input_disturbances{0}, references{0}, disturbances{0};  ///< m, p_r, n_d
  Eigen::Index pde_disturbances{0};  ///< n_z: signals at PDE inputs the controller does not drive
  Eigen::Index reference_offset() const { return input_disturbances; }
  Eigen::Index disturbance_offset() const { return input_disturbances + references; }
  Eigen::Index pde_disturbance_offset() const { return disturbance_offset() + disturbances; }
  SparseMatrix error, error_ex;     ///< p_r × n_x, p_r × n_q
};

struct ClosedLoop {
  numerics::SparsePlusLowRank A;  ///< n_x × n_x, sparse plus low rank
  SparseMatrix B_ex;        ///< n_x × n_d: how d(t) enters
  SparseMatrix U;           ///< m_u × n_x: the control (actuator) or plant input (sensor), less d
  SparseMatrix U_ex;        ///< m_u × n_d: the part of the input that is d(t)
  SparseMatrix Y;           ///< p × n_x: the measured output (without d feedthrough)
  SparseMatrix Y_ex;        ///< p × n_d
  /// Sensor: the PDE's boundary input Ḡ w + H u = pde_input x + pde_input_ex u, u the plant's
  /// input (U x + U_ex d); empty for an actuator, whose PDE input is the control u.
  SparseMatrix pde_input, pde_input_ex;
  Eigen::VectorXd x0;
  std::vector<StateBlock> blocks;
  Role role{Role::kActuator};
  bool has_observer{false};     ///< w_hat / error are meaningful (sensor) or controller (output)
  Eigen::Index plant_states{0};
  StateBlock controller{"controller", 0, 0};  ///< the realization's states x_c (may be empty)
  /// For observers: e = w − ŵ = E_map x.
  SparseMatrix error_map;
  /// Output regulation: how r and d enter and what e is; empty for stabilization.
  std::optional<RegulationLoop> regulation;
  const StateBlock& Block(const std::string& name) const;
};

/// The loop of `cascade` closed by `realization` (null: open loop), starting at [x_p0; 0].
/// @throws DesignError when the realization was built for a cascade of another size.
ClosedLoop AssembleClosedLoop(const synthesis::DiscreteCascade& cascade,
                              const synthesis::ControllerRealization* realization,
                              const Eigen::VectorXd& cascade_initial_state);

/// The discrete state whose profiles best match the given expressions in x (least squares on
/// the nodes); profiles not named are zero.
/// @throws InputError for an unknown profile name or an expression that does not parse.
Eigen::VectorXd InitialPdeState(const DiscreteSystem& system,
                                const std::map<std::string, std::string>& profiles,
                                const std::string& where);

}  // namespace pdeode::simulation
