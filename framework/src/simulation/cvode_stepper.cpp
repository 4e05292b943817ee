/// CVODE: BDF with KLU and the exact constant Jacobian (parabolic loops), or with GMRES and an exact
/// Woodbury preconditioner when the loop has a low-rank part; or Adams–Moulton with fixed-point
/// iteration (kept for comparison; RK4 is the default for hyperbolic loops).
#include <cvode/cvode.h>
#include <fmt/format.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "pdeode/numerics/shifted_low_rank_solver.h"
#include "stepper.h"

namespace pdeode::simulation::detail {
namespace {

struct MatrixDeleter {
  void operator()(_generic_SUNMatrix* m) const { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(_generic_SUNLinearSolver* s) const { SUNLinSolFree(s); }
};
struct NonlinearSolverDeleter {
  void operator()(_generic_SUNNonlinearSolver* s) const { SUNNonlinSolFree(s); }
};
struct CvodeDeleter {
  void operator()(void* memory) const { CVodeFree(&memory); }
};

std::string FlagName(long flag) { return SundialsFlagName(&CVodeGetReturnFlagName, flag); }

class CvodeStepper final : public Stepper {
 public:
  CvodeStepper(LinearRhs rhs, const Eigen::VectorXd& x0, double t0, const IntegratorOptions& options,
               std::shared_ptr<spdlog::logger> logger)
      : rhs_(std::move(rhs)), state_(x0), logger_(std::move(logger)), method_(options.method), t_(t0) {
    SUNContext context = *state_.context;
    const auto n = static_cast<sunindextype>(state_.size);
    cvode_.reset(CVodeCreate(method_ == Method::kBdf ? CV_BDF : CV_ADAMS, context));
    if (!cvode_) throw IntegrationError("CVodeCreate failed");
    void* memory = cvode_.get();
    Check(CVodeInit(memory, &CvodeStepper::Rhs, t0, state_.y.get()), "CVodeInit");
    Check(CVodeSetUserData(memory, this), "CVodeSetUserData");
    Check(CVodeSetErrHandlerFn(memory, &CvodeStepper::ErrorHandler, this), "CVodeSetErrHandlerFn");
    Check(CVodeSStolerances(memory, options.rtol, options.atol), "CVodeSStolerances");
    Check(CVodeSetMaxNumSteps(memory, options.max_steps_per_output), "CVodeSetMaxNumSteps");
    if (options.max_step > 0) Check(CVodeSetMaxStep(memory, options.max_step), "CVodeSetMaxStep");
    if (options.t_end > 0) Check(CVodeSetStopTime(memory, options.t_end), "CVodeSetStopTime");

    if (method_ == Method::kBdf && rhs_.a.rank() > 0) {
      // I − γ(S + P Q): GMRES on it, preconditioned by its exact inverse at the last setup's γ
      // (KLU on I − γS, Woodbury for P Q); between setups γ drifts and GMRES makes up the rest.
      newton_ = std::make_unique<numerics::ShiftedLowRankSolver>(rhs_.a);
      linear_solver_.reset(SUNLinSol_SPGMR(state_.y.get(), SUN_PREC_LEFT, 0, context));
      if (!linear_solver_) throw IntegrationError("SUNDIALS SPGMR setup failed");
      Check(CVodeSetLinearSolver(memory, linear_solver_.get(), nullptr), "CVodeSetLinearSolver");
      Check(CVodeSetPreconditioner(memory, &CvodeStepper::PreconditionerSetup, &CvodeStepper::PreconditionerSolve),
            "CVodeSetPreconditioner");
      Check(CVodeSetJacTimes(memory, nullptr, &CvodeStepper::JacobianTimes), "CVodeSetJacTimes");
    } else if (method_ == Method::kBdf) {
      jacobian_.reset(SUNSparseMatrix(n, n, std::max<sunindextype>(rhs_.a.sparse.nonZeros(), 1), CSC_MAT, context));
      linear_solver_.reset(SUNLinSol_KLU(state_.y.get(), jacobian_.get(), context));
      if (!jacobian_ || !linear_solver_) throw IntegrationError("SUNDIALS KLU setup failed");
      // AMD on A + Aᵀ: the closed loop's few dense rows (K Π) and columns (F C) are set aside by
      // AMD's dense-row rule, so the factors stay sparse (COLAMD, KLU's default here, fills them).
      if (SUNLinSol_KLUSetOrdering(linear_solver_.get(), 0) != 0) {
        throw IntegrationError("SUNLinSol_KLUSetOrdering failed");
      }
      Check(CVodeSetLinearSolver(memory, linear_solver_.get(), jacobian_.get()), "CVodeSetLinearSolver");
      Check(CVodeSetJacFn(memory, &CvodeStepper::Jacobian), "CVodeSetJacFn");
      // A constant Jacobian never needs re-evaluation; CVODE still re-forms I − γA when γ changes.
      Check(CVodeSetJacEvalFrequency(memory, 1000000000L), "CVodeSetJacEvalFrequency");
    } else {
      nonlinear_solver_.reset(SUNNonlinSol_FixedPoint(state_.y.get(), 0, context));
      if (!nonlinear_solver_) throw IntegrationError("SUNNonlinSol_FixedPoint failed");
      Check(CVodeSetNonlinearSolver(memory, nonlinear_solver_.get()), "CVodeSetNonlinearSolver");
    }
  }

  double AdvanceTo(double t_out) override {
    double reached = t_;
    const int flag = CVode(cvode_.get(), t_out, state_.y.get(), &reached, CV_NORMAL);
    rhs_.RethrowPending();
    if (flag < 0) {
      double step = 0.0;
      CVodeGetLastStep(cvode_.get(), &step);
      throw IntegrationError(SundialsFailure("CVODE", method_, reached, step, FlagName(flag)));
    }
    t_ = reached;
    return reached;
  }

  const double* state() const override { return N_VGetArrayPointer(state_.y.get()); }

  IntegratorStats Stats() const override {
    IntegratorStats stats;
    void* memory = cvode_.get();
    CVodeGetNumSteps(memory, &stats.steps);
    CVodeGetNumRhsEvals(memory, &stats.rhs_evaluations);
    CVodeGetNumErrTestFails(memory, &stats.error_test_failures);
    CVodeGetNumNonlinSolvIters(memory, &stats.nonlinear_iterations);
    CVodeGetLastStep(memory, &stats.last_step);
    if (method_ == Method::kBdf) {
      CVodeGetNumLinSolvSetups(memory, &stats.linear_setups);
      if (newton_) {
        CVodeGetNumLinIters(memory, &stats.linear_iterations);
      } else {
        CVodeGetNumJacEvals(memory, &stats.jacobian_evaluations);
      }
    }
    return stats;
  }

 private:
  static int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    return LinearRhs::Evaluate(t, y, ydot, &static_cast<CvodeStepper*>(user)->rhs_);
  }

  static int PreconditionerSetup(sunrealtype, N_Vector, N_Vector, sunbooleantype, sunbooleantype* current,
                                 sunrealtype gamma, void* user) {
    auto* self = static_cast<CvodeStepper*>(user);
    *current = SUNTRUE;
    try {
      self->newton_->Factor(1.0, -gamma);
      return 0;
    } catch (const std::exception& error) {
      // Recoverable: CVODE retries with a smaller step, so another γ.
      self->logger_->debug("preconditioner setup at gamma {:.3g}: {}", gamma, error.what());
      return 1;
    }
  }

  static int PreconditionerSolve(sunrealtype, N_Vector, N_Vector, N_Vector r, N_Vector z, sunrealtype, sunrealtype,
                                 int, void* user) {
    auto* self = static_cast<CvodeStepper*>(user);
    N_VScale(1.0, r, z);
    self->newton_->Solve(N_VGetArrayPointer(z));
    return 0;
  }

  static int JacobianTimes(N_Vector v, N_Vector jv, sunrealtype, N_Vector, N_Vector, void* user, N_Vector) {
    static_cast<CvodeStepper*>(user)->rhs_.a.Apply(N_VGetArrayPointer(v), N_VGetArrayPointer(jv));
    return 0;
  }

  static int Jacobian(sunrealtype, N_Vector, N_Vector, SUNMatrix jac, void* user, N_Vector, N_Vector, N_Vector) {
    const auto& a = static_cast<CvodeStepper*>(user)->rhs_.a.sparse;
    // J = A exactly (the system is linear); copy the CSC arrays.
    sunindextype* pointers = SUNSparseMatrix_IndexPointers(jac);
    sunindextype* indices = SUNSparseMatrix_IndexValues(jac);
    sunrealtype* values = SUNSparseMatrix_Data(jac);
    for (Eigen::Index j = 0; j <= a.cols(); ++j) pointers[j] = a.outerIndexPtr()[j];
    for (Eigen::Index k = 0; k < a.nonZeros(); ++k) {
      indices[k] = a.innerIndexPtr()[k];
      values[k] = a.valuePtr()[k];
    }
    return 0;
  }

  static void ErrorHandler(int code, const char* module, const char* function, char* message, void* user) {
    // Only log here: throwing through CVODE's C frames is undefined behaviour.
    static_cast<CvodeStepper*>(user)->logger_->debug("{} {} ({}): {}", module, function, code, message);
  }

  static void Check(int flag, const char* call) {
    if (flag < 0) throw IntegrationError(fmt::format("{} failed: {}", call, FlagName(flag)));
  }

  // Declaration order = reverse destruction order: CVODE first, the context (in state_) last.
  LinearRhs rhs_;
  SerialState state_;
  std::shared_ptr<spdlog::logger> logger_;
  Method method_;
  double t_;
  std::unique_ptr<_generic_SUNMatrix, MatrixDeleter> jacobian_;
  std::unique_ptr<_generic_SUNLinearSolver, LinearSolverDeleter> linear_solver_;
  std::unique_ptr<_generic_SUNNonlinearSolver, NonlinearSolverDeleter> nonlinear_solver_;
  std::unique_ptr<numerics::ShiftedLowRankSolver> newton_;  ///< BDF with a low-rank part
  std::unique_ptr<void, CvodeDeleter> cvode_;
};

}  // namespace

std::unique_ptr<Stepper> MakeCvodeStepper(LinearRhs rhs, const Eigen::VectorXd& x0, double t0,
                                          const IntegratorOptions& options, std::shared_ptr<spdlog::logger> logger) {
  return std::make_unique<CvodeStepper>(std::move(rhs), x0, t0, options, std::move(logger));
}

}  // namespace pdeode::simulation::detail
