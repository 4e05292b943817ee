#pragma once
/// @file
/// The closed loop as one sparse linear system  ẋ = A_cl x + B_ex d(t),  assembled from the
/// plant, the simulated PDE's discrete view and the design:
///  - actuator, state feedback (Theorem 3.2): x = [w, z_h], u = K_w w + K_z z_h + d(t);
///  - actuator, output feedback (Theorem 3.4, Remark 3.6): x = [w, z_h, w̃, z̃], with the
///    controller Σ_c (its own copy of the PDE's stable part) driven by y = G w + H C_h z_h;
///  - sensor, observer (Theorem 4.2, Remark 4.5): x = [w, z_h, ŵ, ẑ], plant input d(t);
///  - open loop: x = [w, z_h], u = d(t).
/// The simulated PDE may differ from the designed-for one (perturb section); it must have the
/// same discrete state size, since the gains act on its nodes.

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <string>
#include <vector>

#include "pdeode/pde/operator.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/synthesis/sylvester_design.h"

namespace pdeode::simulation {

struct StateBlock {
  std::string name;  ///< "w", "z", "controller", "w_hat", "z_hat"
  Eigen::Index offset{0};
  Eigen::Index size{0};
};

struct ClosedLoop {
  SparseMatrix A;           ///< n_x × n_x
  SparseMatrix B_ex;        ///< n_x × n_d: how d(t) enters
  SparseMatrix U;           ///< m_u × n_x: the control (actuator) or plant input (sensor), less d
  SparseMatrix U_ex;        ///< m_u × n_d: the part of the input that is d(t)
  SparseMatrix Y;           ///< p × n_x: the measured output (without d feedthrough)
  SparseMatrix Y_ex;        ///< p × n_d
  Eigen::VectorXd x0;
  std::vector<StateBlock> blocks;
  Role role{Role::kActuator};
  bool has_observer{false};     ///< w_hat / error are meaningful (sensor) or controller (output)
  Eigen::Index plant_states{0};
  /// For observers: e = w − ŵ = E_map x.
  SparseMatrix error_map;
  const StateBlock& Block(const std::string& name) const;
};

/// @param simulated the discrete view of the PDE as simulated (designed-for or perturbed; for a
///        filtered design it includes the filter state, as DesignPde::discrete()).
/// @throws InputError for initial profiles that do not fit, DesignError for unsupported loops.
ClosedLoop AssembleClosedLoop(const Scenario& scenario, const synthesis::DesignPde& pde,
                              const synthesis::SylvesterDesign* design,
                              const DiscreteSystem& simulated);

/// The discrete state whose profiles best match the given expressions in x (least squares on
/// the nodes); profiles not named are zero.
/// @throws InputError for an unknown profile name or an expression that does not parse.
Eigen::VectorXd InitialPdeState(const DiscreteSystem& system,
                                const std::map<std::string, std::string>& profiles,
                                const std::string& where);

}  // namespace pdeode::simulation
