#pragma once
/// @file
/// The Sylvester-equation designs of Natarajan's paper, for any plugin:
///  - actuator, state feedback (Theorem 3.4 with Remark 3.10): u = K w1 + K Π [w2; z], with K such
///    that E1 + (ΠB1 + J1) K is Hurwitz;
///  - actuator, output feedback (Theorem 3.7): the same K and L = [L1; 0] with E + LG Hurwitz,
///    the controller Σ_c being assembled by the simulation from (K1, K2, L);
///  - sensor, observer (Theorem 4.4 with Remark 4.8): L with E1 + L (C1Π + J1) Hurwitz, and the
///    observer's PDE injection Π2 L.
/// Solvability (Propositions 3.5 / 4.5) is tested through PBH margins before any gain is
/// computed; no design returns a gain whose closed-loop eigenvalues it has not checked.

#include <Eigen/Dense>

#include <memory>
#include <string>
#include <vector>

#include "pdeode/numerics/contour_projection.h"
#include "pdeode/numerics/pbh.h"
#include "pdeode/numerics/spectral_split.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/synthesis/cascade.h"
#include "pdeode/synthesis/design.h"
#include "pdeode/synthesis/problem.h"

namespace spdlog {
class logger;
}

namespace pdeode::synthesis {

/// The record of a Sylvester design (the `sylvester` method's DesignRecord holds one).
struct SylvesterDesign {
  Role role{Role::kActuator};
  DesignType type{DesignType::kState};
  AugmentedPlant plant;            ///< after moving the unstable PDE modes in
  numerics::SpectralSplit split;   ///< T⁻¹ E T = diag(E1, E2)
  Eigen::MatrixXd F1, G1, J1;      ///< split-coordinate blocks used by the design

  // Exact view (from the transfer function alone).
  Eigen::MatrixXd PiB;             ///< ΠB1 (n1 × m), actuator, without J1; of the filtered PDE when filtered
  /// With the Remark 3.8 filter: the PDE's own ΠB1 (its transfer function without the filter),
  /// reported beside PiB; empty otherwise.
  Eigen::MatrixXd PiB_unfiltered;
  double filter_pole{0.0};         ///< p of the input filter p / (s + p); 0 without a filter
  Eigen::MatrixXd CPi;             ///< C1Π (p × n1), sensor, without J1
  numerics::ContourProjection projection;
  numerics::PbhMarginResult margins;

  // Gains. K acts on w1 (split coordinates), L on split coordinates; *_w on the plant's w.
  Eigen::MatrixXd K;               ///< m × n1
  Eigen::MatrixXd L;               ///< n1 × p (L1)
  Eigen::MatrixXd K_w;             ///< m × n: u = K_w w + K_z z_h (augmented plant state w)
  Eigen::MatrixXd L_w;             ///< n × p: T [L1; 0]
  Eigen::VectorXcd achieved_eigs_K;  ///< σ(E1 + (ΠB1 + J1) K)
  Eigen::VectorXcd achieved_eigs_L;  ///< σ(E + L G) (actuator) or σ(E1 + L (C1Π + J1)) (sensor)
  std::string gain_method_K, gain_method_L;
  double condition_K{0.0}, condition_L{0.0};
  Eigen::MatrixXd X_K, X_L;        ///< the CARE solutions of LQR gains (empty for placed or given ones)

  // Discrete view.
  int resolution{0};
  int state_size{0};
  Eigen::MatrixXd Pi_h;            ///< n1 × N (actuator) or N × n1 (sensor), on the stable part
  Eigen::MatrixXd K_z;             ///< m × N (actuator): K Π_h plus the moved modes' share
  Eigen::MatrixXd Pi2L;            ///< N × p (sensor): Π2 L
  Eigen::MatrixXd PiB_h;           ///< Π_h B_h (actuator) or C_h Π_h (sensor): vs the exact value
  double pi_residual{0.0};
  int factorizations{0};

  std::vector<std::string> warnings;
};

/// Carries out the Sylvester design of `problem.design` for the cascade (problem.plant, pde).
/// @throws DesignError naming the eigenvalue, the margin and the tolerance when the problem is
///         not solvable, or when a gain does not make its closed loop Hurwitz.
/// @throws InputError for gains of the wrong size.
SylvesterDesign DesignSylvester(const CascadeProblem& problem, const DesignPde& pde,
                                const std::shared_ptr<spdlog::logger>& logger);

/// The `sylvester` design method (synthesis/design.h): DesignSylvester, its realization (static
/// state feedback, the output-feedback controller, or the cascade observer) and its promise
/// (the requested poles, σ(E2), the filter pole; the PDE's stable part is kept).
DesignResult DesignWithSylvester(const CascadeProblem& problem, const DesignPde& pde,
                                 const std::shared_ptr<spdlog::logger>& logger);

/// The discrete Sylvester equations with the moved modes deflated (their directions V, with
/// left vectors U, UᵀV = I, are excluded by bordering: one sparse (N+k) solve per eigenvalue).
///   actuator: E1 Π = Π A_h + F1 C_h on range(I − V Uᵀ), Π V = 0       (Π: n1 × N)
///   sensor:   Π E1 = A_h Π + (I − V Uᵀ) B_h G1, Uᵀ Π = 0            (Π: N × n1)
struct DeflatedSylvester {
  Eigen::MatrixXd pi;
  double relative_residual{0.0};
  int factorizations{0};
};
DeflatedSylvester SolveDeflatedSylvester(Role role, const Eigen::MatrixXd& e1,
                                         const SparseMatrix& a_h, const Eigen::MatrixXd& coupling,
                                         const SparseMatrix& boundary, const Eigen::MatrixXd& v,
                                         const Eigen::MatrixXd& u);

}  // namespace pdeode::synthesis
