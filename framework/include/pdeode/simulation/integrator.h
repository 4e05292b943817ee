#pragma once
/// @file
/// Time integration of a linear system  ẋ = A x + B_ex d(t)  with SUNDIALS 6.
///  - `kBdf` (CVODE): variable-order BDF with the KLU sparse direct solver and the exact constant
///    Jacobian A (evaluated once; CVODE refactors I − γA only when the step size changes enough);
///    for parabolic problems. When A has a low-rank part (numerics/sparse_plus_low_rank.h), the
///    Newton systems are solved by the loop's blocks (numerics/block_shifted_solver.h: a plate
///    and its copy factored once, the rest by Woodbury) where it has them, or else go to GMRES
///    preconditioned by the exact (I − γA)⁻¹ of the last setup (KLU on I − γS, Woodbury).
///  - `kRk4`: the classical fourth-order Runge–Kutta method at a fixed step (rk4_stepper.cpp), for
///    hyperbolic problems, whose step is bounded by the CFL condition, not by stiffness, and where
///    BDF's numerical damping would smear the wave. The caller chooses the step (StableRk4Step);
///    rtol and atol do not apply.
///  - `kErk` (ARKODE ERKStep): the adaptive Dormand–Prince 5(4) pair under rtol/atol. On a wave
///    the tolerance makes it resolve every discrete mode in time, the unphysical fastest ones too:
///    about 10 times the steps of `kRk4` on Example 5.2 (docs/integrators.md).
///  - `kCharacteristic`: transport lines stepped along their characteristics, a shift at
///    Courant number 1 (exact for the delay), and the rest of the loop solved exactly over each
///    step against the lines' values, linear in time (framework/src/simulation/characteristic_stepper.cpp).
///    Only for loops whose PDE blocks are uniform first-order upwind lines (CharacteristicStep).
///  - `kAdams` (CVODE): Adams–Moulton with fixed-point iteration; the hyperbolic choice before
///    RK4, kept for comparison (its order-12 history costs more per step than the RHS does).
/// Every SUNDIALS handle is owned RAII; no exception crosses a C callback (it is stored and
/// rethrown after the solver returns); a solver failure is an IntegrationError with t and the flag.
/// The steppers themselves are in framework/src/simulation (cvode_stepper.cpp, erk_stepper.cpp).

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/numerics/sparse_plus_low_rank.h"

namespace pdeode::simulation {

class IntegrationError : public Error {
 public:
  using Error::Error;
};

enum class Method { kBdf, kAdams, kErk, kRk4, kCharacteristic };
const char* ToString(Method method);

/// A contiguous range of loop states (a PDE block).
struct StateRange {
  Eigen::Index offset{0};
  Eigen::Index size{0};
};

struct IntegratorOptions {
  Method method{Method::kBdf};
  double rtol{1e-8};
  double atol{1e-10};
  double max_step{0.0};  ///< 0: no limit
  double fixed_step{0.0};  ///< kRk4: the step (required); kCharacteristic: h/c, for the record
  std::vector<StateRange> lines;  ///< kCharacteristic: the loop's PDE blocks
  long max_steps_per_output{1000000};
  /// > 0: the adaptive methods never step past it (CVODE's and ARKODE's stop time), so d(t) is
  /// not evaluated beyond the horizon, where it need not be defined (sqrt(15 - t)).
  double t_end{0.0};
};

struct IntegratorStats {
  long steps{0};
  long rhs_evaluations{0};
  long jacobian_evaluations{0};
  long linear_setups{0};  ///< factorizations of I − γA (BDF; of its blocks when solved by them)
  long linear_iterations{0};  ///< GMRES iterations (BDF on a loop with a low-rank part)
  long error_test_failures{0};
  long nonlinear_iterations{0};  ///< CVODE only
  double last_step{0.0};
};

/// d(t): the exogenous signals, or an empty function when there are none.
using Forcing = std::function<void(double t, Eigen::VectorXd& d)>;

namespace detail {
class Stepper;
}

/// The largest |h λ| in the closed left half-plane for which the classical RK4 method is stable:
/// the stability region's smallest radius there (at arg z ≈ 123°; 2√2 on the imaginary axis).
inline constexpr double kRk4StableRadius = 2.6156;

/// The fixed RK4 step for ẋ = A x between outputs dt_output apart: 0.9 kRk4StableRadius / ρ(A)
/// (ρ by Arnoldi, analysis::SpectralRadius), reduced by 0.7 while a probe of the discrete
/// propagator grows faster at that step than at half of it (a non-normal A, such as upwind
/// transport, is unstable below 2.6156 / ρ), then rounded down to divide dt_output, and at most
/// dt_output. Returns 0 when ρ(A) could not be estimated or the probe never passes.
/// `spectral_radius` receives ρ(A), `probe_reductions` how often the probe cut the step.
double StableRk4Step(const Eigen::SparseMatrix<double>& a, double dt_output, double* spectral_radius = nullptr,
                     int* probe_reductions = nullptr);

/// The step of characteristic stepping for the loop ẋ = A x + B_ex d(t), whose PDE blocks are
/// `lines`: 1/α when every block is a uniform first-order upwind line, i.e. each row but the last
/// reads only ż_j = α (z_{j+1} − z_j) + r z_j (the same α > 0 and r throughout, no d(t)); the
/// last row is ż_{n−1} = α (u − z_{n−1}) + r z_{n−1} with any inflow u; and at most 200 states lie
/// outside the lines. Otherwise 0, and `obstacle` says which row is not so.
double CharacteristicStep(const numerics::SparsePlusLowRank& a, const Eigen::SparseMatrix<double>& b_ex,
                          const std::vector<StateRange>& lines, std::string* obstacle = nullptr);

class LinearOdeIntegrator {
 public:
  LinearOdeIntegrator(const numerics::SparsePlusLowRank& a, const Eigen::SparseMatrix<double>& b_ex,
                      Forcing forcing, const Eigen::VectorXd& x0, double t0,
                      const IntegratorOptions& options);
  LinearOdeIntegrator(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b_ex,
                      Forcing forcing, const Eigen::VectorXd& x0, double t0,
                      const IntegratorOptions& options)
      : LinearOdeIntegrator(numerics::SparsePlusLowRank(a), b_ex, std::move(forcing), x0, t0, options) {}
  ~LinearOdeIntegrator();
  LinearOdeIntegrator(const LinearOdeIntegrator&) = delete;
  LinearOdeIntegrator& operator=(const LinearOdeIntegrator&) = delete;

  /// Integrates to t_out (interpolated at t_out).
  /// @throws IntegrationError naming t and the CVODE flag; rethrows an exception of d(t).
  void AdvanceTo(double t_out);
  Eigen::Map<const Eigen::VectorXd> state() const;
  double time() const { return t_; }
  IntegratorStats Stats() const;

 private:
  std::unique_ptr<detail::Stepper> stepper_;
  double t_{0.0};
  Eigen::Index size_{0};
};

}  // namespace pdeode::simulation
