#pragma once
/// @file
/// The diffusion (heat) PDE plugin's model.
///
/// PDE        z_t = (a(x) z_x)_x + r(x) z   on (0, ℓ),  a > 0 and r constants or expressions in x.
/// Ends       one end carries the input u, the other (the "free" end) a homogeneous condition:
///              dirichlet  z = 0
///              neumann    z_x = 0
///              robin      ∂z/∂n + α z = 0 with n the OUTWARD normal, i.e.
///                         z_x(ℓ) + α z(ℓ) = 0 at the right end, −z_x(0) + α z(0) = 0 at the left;
///                         α > 0 is a loss (heat transfer to a zero-temperature surrounding).
/// Input      value: z(end) = u (Dirichlet boundary control; B is not admissible on L²);
///            flux:  z_x(end) = u, the plain x-derivative (also at x = 0). In L² this is
///                   B = a(ℓ) δ_ℓ at the right end and B = −a(0) δ_0 at the left end.
/// Output     y = z(x_o) (value) or y = z_x(x_o) (flux) with x_o the free end, the input end or an
///            interior point. Identically zero outputs (z at a Dirichlet end, z_x at a Neumann end)
///            are refused.
/// Exact view Constant a, r: closed forms through cosh(μξ) and sinh(μξ)/μ, μ² = (s − r)/a, ξ the
///            distance from the free end (series for |μξ| ≤ 1, exponentially scaled beyond).
///            Variable a or r: shooting from the free end for (w, a w_ξ) with the exponential
///            midpoint rule (exact for frozen coefficients in each cell, symmetric, so its error
///            is a series in h²) and two Richardson extrapolations, order 6; relative accuracy
///            ≈ 1e-11 for smooth coefficients and |s| up to ~1e5 a/ℓ².
///            Example 5.1 (defaults): Neumann–Neumann on (0, 1), z_x(1) = u, y = z(0),
///            G(s) = 1/(√s sinh √s), one unstable mode λ = 0 with φ = ψ = 1.
/// Discrete   uniform grid x_j = jℓ/N, j = 0..N; conservative second-order differences
///            (a at the midpoints x_{j+1/2}); a Neumann, Robin or flux-input end is a half cell
///            (the ghost-node scheme), a Dirichlet node is eliminated (a Dirichlet input enters
///            B_h through its neighbour's stencil). States: the nodes that are not Dirichlet nodes,
///            N + 1 − (number of Dirichlet ends). Gram: trapezoid weights (h/2 at a boundary state,
///            h inside); W A_h is symmetric. Outputs: node value, linear interpolation, quadratic
///            stencil for z_x inside, one-sided three-point z_x at a Dirichlet end.
///            Observed order of |G_h(s) − G(s)|: 2.0 (all combinations, see diffusion_test.cpp).
/// Profiles   "z" at all N + 1 nodes. At a Dirichlet INPUT end the row is zero: the profile map
///            sees only the state, and the boundary value there is u itself.

#include <spdlog/logger.h>

#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "pdeode/core/expression.h"
#include "pdeode/pde/operator.h"
#include "pdeode/pde/parameters.h"

namespace pdeode::plugins::diffusion {

enum class End { kLeft, kRight };
enum class InputType { kValue, kFlux };
enum class BoundaryType { kDirichlet, kNeumann, kRobin };
enum class OutputType { kValue, kFlux };
enum class OutputLocation { kFreeEnd, kInputEnd, kPoint };

/// The configuration of one diffusion model; the defaults are the rod of the paper's Example 5.1.
struct DiffusionConfig {
  std::string key_path{"pde.parameters"};   ///< where the values were given (for messages)
  double length{1.0};                       ///< ℓ [m]
  std::string a{"1"};                       ///< diffusivity a(x) [m²/s]
  std::string r{"0"};                       ///< reaction coefficient r(x) [1/s]
  End input_end{End::kRight};
  InputType input_type{InputType::kFlux};
  BoundaryType free_end_bc{BoundaryType::kNeumann};
  double robin_coefficient{0.0};            ///< α [1/m], used only with a Robin free end
  OutputType output_type{OutputType::kValue};
  OutputLocation output_location{OutputLocation::kFreeEnd};
  double output_point{0.0};                 ///< x_o [m], used only with OutputLocation::kPoint

  /// Reads validated parameters (see DiffusionSchema()).
  /// @throws InputError for values that are set but unused (robin_coefficient without a Robin
  ///         end, output_point without output_location: point).
  static DiffusionConfig FromParameters(const ParameterSet& parameters);
};

/// The parameter schema of the plugin (shared by the plugin and the tests).
const ParameterSchema& DiffusionSchema();

/// One configured diffusion PDE: the exact and the discrete view of the same system.
class DiffusionModel final : public PdeModel {
 public:
  /// @throws InputError for a bad length, an expression that does not parse or is not finite,
  ///         a ≤ 0 somewhere on the check grid, an output point outside [0, ℓ], or an output that
  ///         is identically zero.
  explicit DiffusionModel(DiffusionConfig config,
                          std::shared_ptr<spdlog::logger> logger = nullptr);

  ModelInfo Info() const override;
  Eigen::MatrixXcd TransferFunction(Complex s) const override;
  /// Closed form for constant coefficients; empty matrix for variable ones.
  /// Closed forms (Dirichlet/Neumann), characteristic-function roots (Robin) for constant
  /// coefficients; for variable ones Richardson-extrapolated eigenvalues of A_h refined by a
  /// secant iteration on the shooting characteristic function.
  std::vector<Complex> KnownEigenvalues(int count) const override;
  std::vector<UnstableMode> UnstableModes() const override;
  DiscreteSystem Discretize(int resolution) const override;

  /// True when both a and r are constant expressions (the closed forms are used).
  bool HasConstantCoefficients() const { return constant_coefficients_; }
  /// G(s) from the closed form; only for constant coefficients.
  Complex ClosedFormTransferFunction(Complex s) const;
  /// G(s) from the shooting solve, whatever the coefficients (for tests and diagnostics).
  /// @param error_estimate  if not null, receives |difference of the last two extrapolants|
  Complex ShootingTransferFunction(Complex s, double* error_estimate = nullptr) const;
  const DiffusionConfig& config() const { return config_; }

 private:
  // The state (w, p = a dw/dξ) of the free-end solution at the nodes of a shooting level, with a
  // complex logarithmic scale per node: true value = value · exp(log_scale).
  struct ShotNode {
    Complex w;
    Complex p;
    Complex log_scale;
  };
  // A stretch of [0, ℓ] in ξ (distance from the free end) between breakpoints.
  struct Leg {
    double start;
    double length;
    int base_cells;
  };
  struct EigenData {
    double eigenvalue;
    std::vector<double> xi;   // nodes in ξ
    std::vector<double> phi;  // φ at the nodes, ∫φ² = 1
    double phi_out;           // φ at the output point (value) or φ_ξ there (flux)
    double phi_xi_input;      // φ_ξ at the input end
    double phi_input;         // φ at the input end
  };

  double A(double x) const;  // a(x), serialised (muparser is not reentrant)
  double R(double x) const;  // r(x)
  double XiToX(double xi) const;
  // Free-end data (w, w_ξ) at ξ = 0.
  double FreeW0() const;
  double FreeW1() const;
  double Sigma() const { return config_.input_end == End::kRight ? 1.0 : -1.0; }

  void BuildShootingGrid();
  int ShootingStartLevel(Complex s) const;
  std::vector<ShotNode> Shoot(Complex s, int level, int node_level) const;
  std::pair<Complex, Complex> ShotTraces(const std::vector<ShotNode>& nodes,
                                         Complex reference) const;
  double ShootingCharacteristic(double lambda) const;  // w(ℓ) or p(ℓ), Richardson-extrapolated

  std::vector<double> ConstantEigenvalues(int count) const;
  std::vector<double> VariableEigenvalues(int count) const;
  EigenData Eigenfunction(double lambda) const;

  DiffusionConfig config_;
  std::shared_ptr<spdlog::logger> logger_;
  Expression a_expr_;
  Expression r_expr_;
  mutable std::mutex expression_mutex_;
  bool constant_coefficients_{false};
  double a0_{1.0};  // the constant values (when constant_coefficients_)
  double r0_{0.0};
  double xi_out_{0.0};  // the output point in ξ

  // Shooting grid: per level L, the frozen coefficients at the cell midpoints, legs in order.
  std::vector<Leg> legs_;
  std::vector<std::vector<double>> shoot_a_;
  std::vector<std::vector<double>> shoot_r_;
  int output_leg_end_{0};  // number of legs before the output breakpoint
  double a_min_{1.0};
  double r_abs_max_{0.0};
  double a_input_{1.0};
  double a_free_{1.0};
  double a_out_{1.0};

  // Cached at construction: the eigenvalues with Re ≥ 0 and the next one.
  std::vector<double> leading_eigenvalues_;
};

}  // namespace pdeode::plugins::diffusion
