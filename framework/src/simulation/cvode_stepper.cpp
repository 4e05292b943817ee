/// CVODE: BDF with KLU and the exact constant Jacobian (parabolic loops); when the loop has a
/// low-rank part, with a solver of its own that factors the loop's blocks (numerics/
/// block_shifted_solver.h), or else GMRES with an exact Woodbury preconditioner; or Adams–Moulton
/// with fixed-point iteration (kept for comparison; RK4 is the default for hyperbolic loops).
#include <cvode/cvode.h>
#include <fmt/format.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>

#include "pdeode/numerics/block_shifted_solver.h"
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
      blocks_ = numerics::BlockShiftedSolver::Create(rhs_.a);
    }
    if (blocks_) {
      // I − γ(S + P Q) solved directly at the γ it was last factored at (see EmbeddedSolve).
      linear_solver_.reset(MakeEmbeddedSolver(context));
      Check(CVodeSetLinearSolver(memory, linear_solver_.get(), nullptr), "CVodeSetLinearSolver");
    } else if (method_ == Method::kBdf && rhs_.a.rank() > 0) {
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
    if (blocks_) {
      stats.linear_setups = factorizations_;
    } else if (method_ == Method::kBdf) {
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

  /// A SUNDIALS linear solver of the matrix-embedded kind: CVODE hands it the Newton systems
  /// (I − γA) x = b and γ; it decides itself when to factor.
  SUNLinearSolver MakeEmbeddedSolver(SUNContext context) {
    SUNLinearSolver solver = SUNLinSolNewEmpty(context);
    if (solver == nullptr) throw IntegrationError("SUNLinSolNewEmpty failed");
    solver->content = this;
    solver->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_MATRIX_EMBEDDED; };
    solver->ops->solve = &CvodeStepper::EmbeddedSolve;
    solver->ops->free = [](SUNLinearSolver s) {
      s->content = nullptr;
      SUNLinSolFreeEmpty(s);
      return 0;
    };
    return solver;
  }

  /// The Newton system at CVODE's current γ, by the factorization at γ_f. The loop is linear
  /// and A constant, so I − γA changes only with γ; it is refactored by CVODE's own rules for a
  /// direct solver (below), and in between the solution is scaled by 2/(1 + γ/γ_f), as CVODE
  /// scales a direct solver's: exact for the slowest and the stiffest modes, and Newton
  /// converges at the rate |γ − γ_f|/(γ + γ_f) at worst. Without the 20-step rule a γ 45 %
  /// off was seen to pin the step (Example 5.1's plate at 100 × 100: the inexact Newton
  /// solutions kept the error estimate just above what a larger step allows, 238,326 steps
  /// instead of 480).
  static int EmbeddedSolve(SUNLinearSolver solver, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
    auto* self = static_cast<CvodeStepper*>(solver->content);
    try {
      return self->SolveNewtonSystem(x, b);
    } catch (...) {
      // Not through CVODE's C frames: AdvanceTo rethrows it once CVode has returned.
      self->rhs_.pending = std::current_exception();
      return SUNLS_PACKAGE_FAIL_UNREC;
    }
  }

  int SolveNewtonSystem(N_Vector x, N_Vector b) {
    double gamma = 0.0;
    if (CVodeGetCurrentGamma(cvode_.get(), &gamma) != CV_SUCCESS) return SUNLS_PACKAGE_FAIL_UNREC;
    // CVODE's own rules for a new setup of a direct solver: γ has moved by more than 30 %, a
    // Newton iteration has failed to converge since (the failure has cut the step), or 20
    // steps have passed (which also keeps a stale γ from pinning the step size).
    long convergence_failures = 0, steps = 0;
    CVodeGetNumNonlinSolvConvFails(cvode_.get(), &convergence_failures);
    CVodeGetNumSteps(cvode_.get(), &steps);
    const bool stale = factored_gamma_ <= 0 ||
                       std::abs(gamma / factored_gamma_ - 1.0) > kRefactorGamma ||
                       (gamma != factored_gamma_ &&
                        (convergence_failures > failures_at_factorization_ ||
                         steps >= steps_at_factorization_ + kRefactorSteps));
    if (stale) {
      steps_at_factorization_ = steps;
      failures_at_factorization_ = convergence_failures;
      try {
        blocks_->Factor(1.0, -gamma);
      } catch (const NumericalError& error) {
        // Singular at this γ, recoverable: CVODE retries with a smaller step, so another γ.
        logger_->debug("Newton matrix at gamma {:.3g}: {}", gamma, error.what());
        factored_gamma_ = 0.0;
        return SUNLS_PACKAGE_FAIL_REC;
      }
      if (factorizations_++ == 0) logger_->debug("BDF's Newton systems: {}", blocks_->Describe());
      factored_gamma_ = gamma;
    }
    N_VScale(1.0, b, x);
    blocks_->Solve(N_VGetArrayPointer(x));
    if (gamma != factored_gamma_) N_VScale(2.0 / (1.0 + gamma / factored_gamma_), x, x);
    return SUNLS_SUCCESS;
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
  std::unique_ptr<numerics::ShiftedLowRankSolver> newton_;  ///< BDF with a low-rank part, no block structure
  std::unique_ptr<numerics::BlockShiftedSolver> blocks_;    ///< BDF with a low-rank part, by blocks
  static constexpr double kRefactorGamma = 0.3;
  double factored_gamma_{0.0};
  long factorizations_{0};
  static constexpr long kRefactorSteps = 20;
  long failures_at_factorization_{0};  ///< CVODE's count of Newton convergence failures then
  long steps_at_factorization_{0};
  std::unique_ptr<void, CvodeDeleter> cvode_;
};

}  // namespace

std::unique_ptr<Stepper> MakeCvodeStepper(LinearRhs rhs, const Eigen::VectorXd& x0, double t0,
                                          const IntegratorOptions& options, std::shared_ptr<spdlog::logger> logger) {
  return std::make_unique<CvodeStepper>(std::move(rhs), x0, t0, options, std::move(logger));
}

}  // namespace pdeode::simulation::detail
