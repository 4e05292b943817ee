#include "pdeode/simulation/integrator.h"

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <spdlog/spdlog.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cstdlib>
#include <exception>
#include <vector>

#include "pdeode/core/logging.h"

namespace pdeode::simulation {

const char* ToString(Method method) { return method == Method::kBdf ? "bdf" : "adams"; }

namespace {

struct ContextDeleter {
  void operator()(SUNContext* context) const {
    SUNContext_Free(context);
    delete context;
  }
};
struct VectorDeleter {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};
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

std::string FlagName(long flag) {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by SUNDIALS
  std::string result = name ? name : fmt::format("flag {}", flag);
  std::free(name);
  return result;
}

}  // namespace

struct LinearOdeIntegrator::Impl {
  // Declaration order = reverse destruction order: CVODE first, the context last.
  std::unique_ptr<SUNContext, ContextDeleter> context;
  std::unique_ptr<_generic_N_Vector, VectorDeleter> y;
  std::unique_ptr<_generic_SUNMatrix, MatrixDeleter> jacobian;
  std::unique_ptr<_generic_SUNLinearSolver, LinearSolverDeleter> linear_solver;
  std::unique_ptr<_generic_SUNNonlinearSolver, NonlinearSolverDeleter> nonlinear_solver;
  std::unique_ptr<void, CvodeDeleter> cvode;

  Eigen::SparseMatrix<double> a;
  Eigen::SparseMatrix<double> b_ex;
  Forcing forcing;
  Eigen::VectorXd d;
  std::exception_ptr pending;
  std::shared_ptr<spdlog::logger> logger;
  Method method{Method::kBdf};

  static int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    try {
      const Eigen::Index n = self->a.rows();
      Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), n);
      Eigen::Map<Eigen::VectorXd> dx(N_VGetArrayPointer(ydot), n);
      dx.noalias() = self->a * x;
      if (self->forcing) {
        self->forcing(t, self->d);
        dx.noalias() += self->b_ex * self->d;
      }
      return 0;
    } catch (...) {
      self->pending = std::current_exception();
      return -1;
    }
  }

  static int Jacobian(sunrealtype, N_Vector, N_Vector, SUNMatrix jac, void* user, N_Vector, N_Vector,
                      N_Vector) {
    auto* self = static_cast<Impl*>(user);
    // J = A exactly (the system is linear); copy the CSC arrays.
    const auto& a = self->a;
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
    auto* self = static_cast<Impl*>(user);
    // Only log here: throwing through CVODE's C frames is undefined behaviour.
    self->logger->debug("{} {} ({}): {}", module, function, code, message);
  }

  void Check(int flag, const char* call) const {
    if (flag < 0) throw IntegrationError(fmt::format("{} failed: {}", call, FlagName(flag)));
  }
};

LinearOdeIntegrator::LinearOdeIntegrator(const Eigen::SparseMatrix<double>& a,
                                         const Eigen::SparseMatrix<double>& b_ex, Forcing forcing,
                                         const Eigen::VectorXd& x0, double t0,
                                         const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>()), t_(t0) {
  auto& impl = *impl_;
  // Store the diagonal explicitly (zeros included): CVODE forms I − γJ in place, and a
  // Jacobian pattern without a full diagonal would force a reallocation and a new symbolic
  // factorization at every setup.
  Eigen::SparseMatrix<double> zero_diagonal(a.rows(), a.cols());
  zero_diagonal.setIdentity();
  impl.a = a + 0.0 * zero_diagonal;
  impl.a.makeCompressed();
  impl.b_ex = b_ex;
  impl.forcing = std::move(forcing);
  impl.d = Eigen::VectorXd::Zero(b_ex.cols());
  impl.logger = GetLogger("pdeode.cvode");
  impl.method = options.method;
  const sunindextype n = static_cast<sunindextype>(a.rows());

  impl.context.reset(new SUNContext);
  if (SUNContext_Create(nullptr, impl.context.get()) != 0) throw IntegrationError("SUNContext_Create failed");
  SUNContext context = *impl.context;
  impl.y.reset(N_VNew_Serial(n, context));
  if (!impl.y) throw IntegrationError("N_VNew_Serial failed");
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(impl.y.get()), n) = x0;

  impl.cvode.reset(CVodeCreate(options.method == Method::kBdf ? CV_BDF : CV_ADAMS, context));
  if (!impl.cvode) throw IntegrationError("CVodeCreate failed");
  void* memory = impl.cvode.get();
  impl.Check(CVodeInit(memory, &Impl::Rhs, t0, impl.y.get()), "CVodeInit");
  impl.Check(CVodeSetUserData(memory, &impl), "CVodeSetUserData");
  impl.Check(CVodeSetErrHandlerFn(memory, &Impl::ErrorHandler, &impl), "CVodeSetErrHandlerFn");
  impl.Check(CVodeSStolerances(memory, options.rtol, options.atol), "CVodeSStolerances");
  impl.Check(CVodeSetMaxNumSteps(memory, options.max_steps_per_output), "CVodeSetMaxNumSteps");
  if (options.max_step > 0) impl.Check(CVodeSetMaxStep(memory, options.max_step), "CVodeSetMaxStep");

  if (options.method == Method::kBdf) {
    impl.jacobian.reset(SUNSparseMatrix(n, n, std::max<sunindextype>(impl.a.nonZeros(), 1), CSC_MAT, context));
    impl.linear_solver.reset(SUNLinSol_KLU(impl.y.get(), impl.jacobian.get(), context));
    if (!impl.jacobian || !impl.linear_solver) throw IntegrationError("SUNDIALS KLU setup failed");
    // AMD on A + Aᵀ: the closed loop's few dense rows (K Π) and columns (F C) are set aside by
    // AMD's dense-row rule, so the factors stay sparse (COLAMD, KLU's default here, fills them).
    if (SUNLinSol_KLUSetOrdering(impl.linear_solver.get(), 0) != 0) {
      throw IntegrationError("SUNLinSol_KLUSetOrdering failed");
    }
    impl.Check(CVodeSetLinearSolver(memory, impl.linear_solver.get(), impl.jacobian.get()),
               "CVodeSetLinearSolver");
    impl.Check(CVodeSetJacFn(memory, &Impl::Jacobian), "CVodeSetJacFn");
    // A constant Jacobian never needs re-evaluation; CVODE still re-forms I − γA when γ changes.
    impl.Check(CVodeSetJacEvalFrequency(memory, 1000000000L), "CVodeSetJacEvalFrequency");
  } else {
    impl.nonlinear_solver.reset(SUNNonlinSol_FixedPoint(impl.y.get(), 0, context));
    if (!impl.nonlinear_solver) throw IntegrationError("SUNNonlinSol_FixedPoint failed");
    impl.Check(CVodeSetNonlinearSolver(memory, impl.nonlinear_solver.get()), "CVodeSetNonlinearSolver");
  }
}

LinearOdeIntegrator::~LinearOdeIntegrator() = default;

void LinearOdeIntegrator::AdvanceTo(double t_out) {
  auto& impl = *impl_;
  double reached = t_;
  const int flag = CVode(impl.cvode.get(), t_out, impl.y.get(), &reached, CV_NORMAL);
  if (impl.pending) {
    auto pending = impl.pending;
    impl.pending = nullptr;
    std::rethrow_exception(pending);
  }
  if (flag < 0) {
    double step = 0.0;
    CVodeGetLastStep(impl.cvode.get(), &step);
    throw IntegrationError(fmt::format("CVODE ({}) failed at t = {:.6g} (last step {:.3g}): {}",
                                       ToString(impl.method), reached, step, FlagName(flag)));
  }
  t_ = reached;
}

Eigen::Map<const Eigen::VectorXd> LinearOdeIntegrator::state() const {
  return {N_VGetArrayPointer(impl_->y.get()), impl_->a.rows()};
}

IntegratorStats LinearOdeIntegrator::Stats() const {
  IntegratorStats stats;
  void* memory = impl_->cvode.get();
  CVodeGetNumSteps(memory, &stats.steps);
  CVodeGetNumRhsEvals(memory, &stats.rhs_evaluations);
  CVodeGetNumErrTestFails(memory, &stats.error_test_failures);
  CVodeGetNumNonlinSolvIters(memory, &stats.nonlinear_iterations);
  CVodeGetLastStep(memory, &stats.last_step);
  if (impl_->method == Method::kBdf) {
    CVodeGetNumJacEvals(memory, &stats.jacobian_evaluations);
    CVodeGetNumLinSolvSetups(memory, &stats.linear_setups);
  }
  return stats;
}

}  // namespace pdeode::simulation
