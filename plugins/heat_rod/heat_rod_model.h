#pragma once
/// @file
/// The heat_rod PDE plugin's model: a rod with inputs and outputs inside the domain.
///
/// PDE        z_t = (a(x) z_x)_x + r(x) z + Σ_j b_j(x) u_j   on (0, ℓ), a > 0; a and r expressions in x.
/// Ends       each end Dirichlet (z = 0) or Neumann (z_x = 0).
/// Inputs     1 or 2 distributed inputs b_j = χ_[α_j, β_j] / (β_j − α_j): a unit of u_j is a unit of
///            heat per unit time spread evenly over [α_j, β_j] (bounded B, admissible on L²); with
///            flux_input: left|right a last input, the boundary flux z_x(end) = u at that Neumann end
///            (the plain x-derivative: B = −a(0) δ_0 on the left, a(ℓ) δ_ℓ on the right).
///            RORPack's heat_1d_3 problem (Paunonen et al.) is the default geometry with
///            a = 1 + 0.5 cos(5πx/2) and flux_input: left, the disturbance entering at x = 0.
/// Outputs    1 or 2 averages y_i = (1/(β_i − α_i)) ∫_{α_i}^{β_i} z dx.
/// Exact view G(s) by multi-domain Chebyshev collocation of s ẑ − (a ẑ_x)_x − r ẑ = b_j: the rod is cut at
///            every interval end (where b_j and the output weights jump) and into pieces of at most ℓ/5;
///            on each piece n + 1 Chebyshev–Lobatto points, the equation at the inner points, z and
///            z_x continuous across cuts, the end conditions at 0 and ℓ; the averages by Clenshaw–Curtis.
///            The coefficients are smooth on every piece, so the error falls exponentially in n (to the
///            rounding of the differentiation matrices, ~1e-11 relative); n
///            grows with |s| so that the boundary layers of width √(a/|s|) at the cuts stay resolved.
///            Eigenvalues: the same collocation with the conditions eliminated, at two n, kept where
///            they agree, each refined to its Rayleigh quotient; the modes with λ ≥ 0 with φ and
///            ψ = φ / ∫φ² (the operator is self-adjoint on L²).
/// Discrete   nodes x_j = jℓ/N; the lumped-mass linear finite element scheme, which is the conservative
///            difference scheme of plugins/diffusion with a at the midpoints; Neumann ends are half
///            cells, Dirichlet nodes are eliminated. B_h = W⁻¹ (∫ b_j φ_k)_k and C_h = (∫ c_i φ_k)_k
///            with the hat functions φ_k, integrated exactly, so the interval ends need not be nodes.
///            Gram: trapezoid weights W. Observed order of |G_h(s) − G(s)|: 2.

#include <Eigen/Dense>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "pdeode/core/expression.h"
#include "pdeode/pde/operator.h"
#include "pdeode/pde/parameters.h"

namespace pdeode::plugins::heat_rod {

enum class EndCondition { kDirichlet, kNeumann };
enum class FluxInput { kNone, kLeft, kRight };

/// [from, to] ⊂ [0, ℓ], from < to.
struct Interval {
  double from{0.0};
  double to{0.0};
  double length() const { return to - from; }
};

/// The configuration of one rod; the defaults are RORPack's heat_1d_3 geometry with a = 1.
struct HeatRodConfig {
  std::string key_path{"pde.parameters"};
  double length{1.0};
  std::string a{"1"};
  std::string r{"0"};
  EndCondition left{EndCondition::kNeumann};
  EndCondition right{EndCondition::kDirichlet};
  std::vector<Interval> inputs{{0.3, 0.4}, {0.6, 0.7}};
  std::vector<Interval> outputs{{0.1, 0.2}, {0.8, 0.9}};
  FluxInput flux_input{FluxInput::kNone};

  /// @throws InputError for an interval outside the rod or empty, a flux input at a Dirichlet end,
  ///         or an interval of an unused input/output that was set.
  static HeatRodConfig FromParameters(const ParameterSet& parameters);
};

const ParameterSchema& HeatRodSchema();

class HeatRodModel final : public PdeModel {
 public:
  /// @throws InputError for a ≤ 0 somewhere on the rod, a coefficient that is not finite.
  explicit HeatRodModel(HeatRodConfig config);

  ModelInfo Info() const override;
  Eigen::MatrixXcd TransferFunction(Complex s) const override;
  std::vector<Complex> KnownEigenvalues(int count) const override;
  std::vector<UnstableMode> UnstableModes() const override;
  DiscreteSystem Discretize(int resolution) const override;

  /// G(s) with n + 1 collocation points on every piece (tests: convergence in n).
  Eigen::MatrixXcd CollocationTransferFunction(Complex s, int points) const;
  /// The collocation points per piece TransferFunction uses at s.
  int PointsFor(Complex s) const;
  const HeatRodConfig& config() const { return config_; }

 private:
  // One piece [left, right] of the cut rod, sampled at its n + 1 Chebyshev–Lobatto points.
  struct Piece {
    double left, right;
    Eigen::VectorXd x, a, da, r;   // points, a, a_x (spectral derivative of the samples), r
    Eigen::MatrixXd D, D2;         // d/dx and d²/dx² on the points
    Eigen::VectorXd weights;       // Clenshaw–Curtis weights on [left, right]
  };
  struct Mode {
    double eigenvalue;
    std::vector<Eigen::VectorXd> phi;  // per piece, at its points
  };

  double A(double x) const;
  double R(double x) const;
  std::vector<Piece> Sample(int points) const;
  // The collocation rows of s z − (a z_x)_x − r z = f (constraint rows: z, z_x continuous; ends).
  Eigen::MatrixXcd Solve(const std::vector<Piece>& pieces, Complex s) const;
  std::vector<Mode> Modes(int points) const;
  // ∫_interval v over the pieces (the interval's ends are cuts).
  double Integrate(const std::vector<Piece>& pieces, const std::vector<Eigen::VectorXd>& v,
                   const Interval& interval) const;

  HeatRodConfig config_;
  Expression a_expr_, r_expr_;
  mutable std::mutex expression_mutex_;  // muparser is not reentrant
  std::vector<double> cuts_;             // 0 = cuts_[0] < … < cuts_.back() = ℓ
  double a_min_{1.0};
  std::vector<Mode> modes_;              // the leading resolved eigenvalues, with eigenfunctions
  int mode_points_{0};
};

}  // namespace pdeode::plugins::heat_rod
