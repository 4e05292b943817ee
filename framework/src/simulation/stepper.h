#pragma once
/// @file
/// Internal: one SUNDIALS time stepper behind LinearOdeIntegrator, and what every stepper shares
/// (the right-hand side ẋ = A x + B_ex d(t), RAII handles, the context).

#include <nvector/nvector_serial.h>
#include <spdlog/logger.h>
#include <sundials/sundials_context.h>

#include <exception>
#include <memory>
#include <string>

#include "pdeode/simulation/integrator.h"

namespace pdeode::simulation::detail {

struct ContextDeleter {
  void operator()(SUNContext* context) const {
    SUNContext_Free(context);
    delete context;
  }
};
struct VectorDeleter {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};

/// The name of a solver's return flag from its GetReturnFlagName function (which mallocs it).
std::string SundialsFlagName(char* (*name_of)(long), long flag);
/// "CVODE (bdf) failed at t = … (last step …): FLAG", with what the flag usually means in a
/// pdeode run (too many steps per output interval, a tolerance that cannot be met).
std::string SundialsFailure(const char* solver, Method method, double t, double last_step, const std::string& flag);

/// ẋ = A x + B_ex d(t). An exception of d(t) is kept in `pending` (it must not cross SUNDIALS'
/// C frames) and rethrown by the stepper after the solver call returns.
struct LinearRhs {
  LinearRhs(const numerics::SparsePlusLowRank& a, const Eigen::SparseMatrix<double>& b_ex, Forcing forcing);
  numerics::SparsePlusLowRank a;  ///< its sparse part compressed, with an explicit (possibly zero) diagonal
  Eigen::SparseMatrix<double> b_ex;
  Forcing forcing;
  Eigen::VectorXd d;
  std::exception_ptr pending;

  /// SUNDIALS' signature (CVRhsFn and ARKRhsFn agree); `user` is the LinearRhs.
  static int Evaluate(sunrealtype t, N_Vector y, N_Vector ydot, void* user);
  void RethrowPending();
};

/// A SUNContext and the state vector, created together (every solver needs both).
struct SerialState {
  SerialState(const Eigen::VectorXd& x0);
  std::unique_ptr<SUNContext, ContextDeleter> context;
  std::unique_ptr<_generic_N_Vector, VectorDeleter> y;
  Eigen::Index size{0};
};

class Stepper {
 public:
  virtual ~Stepper() = default;
  /// Integrates to t_out (interpolated there); returns the time reached.
  virtual double AdvanceTo(double t_out) = 0;
  virtual const double* state() const = 0;
  virtual IntegratorStats Stats() const = 0;
};

std::unique_ptr<Stepper> MakeCvodeStepper(LinearRhs rhs, const Eigen::VectorXd& x0, double t0,
                                          const IntegratorOptions& options, std::shared_ptr<spdlog::logger> logger);
std::unique_ptr<Stepper> MakeCharacteristicStepper(LinearRhs rhs, const Eigen::VectorXd& x0, double t0,
                                                   const IntegratorOptions& options);
std::unique_ptr<Stepper> MakeRk4Stepper(LinearRhs rhs, const Eigen::VectorXd& x0, double t0,
                                        const IntegratorOptions& options);
std::unique_ptr<Stepper> MakeErkStepper(LinearRhs rhs, const Eigen::VectorXd& x0, double t0,
                                        const IntegratorOptions& options, std::shared_ptr<spdlog::logger> logger);

}  // namespace pdeode::simulation::detail
