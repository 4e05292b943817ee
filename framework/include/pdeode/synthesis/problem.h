#pragma once
/// @file
/// The bind step between the scenario and synthesis: the scenario's plant checked once against
/// the PDE's sizes and handed on as plain matrices, with the design section, as one
/// CascadeProblem. The scenario's sections are plain values (what was read and where it was
/// written, as InputLocation); no parse node reaches synthesis or simulation. Every dimension
/// error found here or later names the file, line and key (`plant.F`, `design.controller.poles`).
///
/// Sizes (n plant states, m PDE inputs, q PDE outputs, p measurements, m_u plant inputs):
///   actuator  ẇ = E w + F C_Λ z + J u,  ż = A z + B u,          y = G w + H C_Λ z
///             E n×n, F n×q, J n×m, G p×n, H p×q
///   sensor    ẇ = E w + F u,            ż = A z + B (G w + H u), y = C_Λ z + J w
///             E n×n, F n×m_u, G m×n, H m×m_u, J q×n

#include <Eigen/Dense>

#include <memory>

#include "pdeode/pde/operator.h"
#include "pdeode/scenario/scenario.h"

namespace pdeode::synthesis {

/// The scenario's plant with every size checked; absent H and J are zero matrices.
struct PlantMatrices {
  Eigen::MatrixXd E, F, G, H, J;
  Eigen::VectorXd initial_state;  ///< w0 (n entries)
  bool has_J{false};              ///< J was given and is not zero
  Eigen::Index states() const { return E.rows(); }
  /// The number of measured outputs p (actuator: rows of G; sensor: the PDE's q).
  Eigen::Index measurements(Role role) const { return role == Role::kActuator ? G.rows() : J.rows(); }
};

/// @throws InputError at the offending key (file:line, key path, expected and found sizes).
PlantMatrices BindPlant(const PlantSection& plant, Eigen::Index pde_inputs, Eigen::Index pde_outputs,
                        Role role);

struct Regulation;  // synthesis/regulation.h

/// What a design method is handed: the cascade's role, its plant with every size checked, and
/// the scenario's `design:` section (gain requests, tolerances, method options). With a
/// `regulation:` section the plant is the scenario's plant with the internal model appended
/// (synthesis/regulation.h), and `regulation` says how.
struct CascadeProblem {
  Role role{Role::kActuator};
  PlantMatrices plant;
  DesignSection design;
  std::shared_ptr<const Regulation> regulation;  ///< null: stabilization only
};

/// BindPlant, and the design section as read; with an enabled `regulation` section, the plant
/// with its internal model (synthesis/regulation.h).
CascadeProblem BindProblem(const PlantSection& plant, const DesignSection& design, Eigen::Index pde_inputs,
                           Eigen::Index pde_outputs, Role role, const RegulationSection& regulation = {});

}  // namespace pdeode::synthesis
