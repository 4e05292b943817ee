#pragma once
/// @file
/// Time integration of a linear system  ẋ = A x + B_ex d(t)  with SUNDIALS 6 (CVODE).
///  - `kBdf`: variable-order BDF with the KLU sparse direct solver and the exact constant
///    Jacobian A (evaluated once; CVODE refactors I − γA only when the step size changes enough);
///    for parabolic problems.
///  - `kAdams`: Adams–Moulton with fixed-point iteration, no Jacobian; for hyperbolic problems,
///    where BDF's numerical damping would smear the wave.
/// Every SUNDIALS handle is owned RAII; no exception crosses a C callback (it is stored and
/// rethrown after CVode returns); a solver failure is an IntegrationError with t and the flag.

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <functional>
#include <memory>
#include <string>

#include "pdeode/core/error.h"

namespace pdeode::simulation {

class IntegrationError : public Error {
 public:
  using Error::Error;
};

enum class Method { kBdf, kAdams };
const char* ToString(Method method);

struct IntegratorOptions {
  Method method{Method::kBdf};
  double rtol{1e-8};
  double atol{1e-10};
  double max_step{0.0};  ///< 0: no limit
  long max_steps_per_output{1000000};
};

struct IntegratorStats {
  long steps{0};
  long rhs_evaluations{0};
  long jacobian_evaluations{0};
  long linear_setups{0};  ///< factorizations of I − γA (BDF)
  long error_test_failures{0};
  long nonlinear_iterations{0};
  double last_step{0.0};
};

/// d(t): the exogenous signals, or an empty function when there are none.
using Forcing = std::function<void(double t, Eigen::VectorXd& d)>;

class LinearOdeIntegrator {
 public:
  LinearOdeIntegrator(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b_ex,
                      Forcing forcing, const Eigen::VectorXd& x0, double t0,
                      const IntegratorOptions& options);
  ~LinearOdeIntegrator();
  LinearOdeIntegrator(const LinearOdeIntegrator&) = delete;
  LinearOdeIntegrator& operator=(const LinearOdeIntegrator&) = delete;

  /// Integrates to t_out (CV_NORMAL: interpolated at t_out).
  /// @throws IntegrationError naming t and the CVODE flag; rethrows an exception of d(t).
  void AdvanceTo(double t_out);
  Eigen::Map<const Eigen::VectorXd> state() const;
  double time() const { return t_; }
  IntegratorStats Stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double t_{0.0};
};

}  // namespace pdeode::simulation
