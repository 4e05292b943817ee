#include "pdeode/simulation/integrator.h"

#include <fmt/format.h>

#include <cstdlib>


#include "pdeode/core/logging.h"
#include "serial_vector_ops.h"
#include "stepper.h"

namespace pdeode::simulation {

const char* ToString(Method method) {
  switch (method) {
    case Method::kBdf: return "bdf";
    case Method::kAdams: return "adams";
    case Method::kErk: return "erk";
    case Method::kRk4: return "rk4";
    case Method::kCharacteristic: return "characteristic";
  }
  return "?";
}

namespace detail {

std::string SundialsFailure(const char* solver, Method method, double t, double last_step, const std::string& flag) {
  std::string hint;
  if (flag.find("TOO_MUCH_WORK") != std::string::npos) {
    hint = "; more steps than allowed in one output interval: a simulation.max_step far below "
           "simulation.dt_output, a stiff loop for an explicit method (integrator bdf), or an exogenous signal "
           "that is singular near t (simulation.disturbance, simulation.input, regulation.reference, "
           "regulation.disturbance)";
  } else if (flag.find("CONV_FAILURE") != std::string::npos || flag.find("ERR_FAILURE") != std::string::npos) {
    hint = "; the step could not meet rtol/atol however small: an input or disturbance that jumps, overflows "
           "or is not finite (simulation.input, simulation.disturbance, regulation.reference, regulation.disturbance), "
           "or a state beyond double precision";
  }
  return fmt::format("{} ({}) failed at t = {:.6g} (last step {:.3g}): {}{}", solver, ToString(method), t, last_step,
                     flag, hint);
}

std::string SundialsFlagName(char* (*name_of)(long), long flag) {
  char* name = name_of(flag);
  std::string result = name ? name : fmt::format("flag {}", flag);
  std::free(name);
  return result;
}

LinearRhs::LinearRhs(const numerics::SparsePlusLowRank& a_in, const Eigen::SparseMatrix<double>& b_ex_in,
                     Forcing forcing_in)
    : a(a_in), b_ex(b_ex_in), forcing(std::move(forcing_in)), d(Eigen::VectorXd::Zero(b_ex_in.cols())) {
  // Store the diagonal explicitly (zeros included): CVODE forms I − γJ in place, and a
  // Jacobian pattern without a full diagonal would force a reallocation and a new symbolic
  // factorization at every setup.
  Eigen::SparseMatrix<double> zero_diagonal(a_in.rows(), a_in.cols());
  zero_diagonal.setIdentity();
  a.sparse = a_in.sparse + 0.0 * zero_diagonal;
  a.sparse.makeCompressed();
}

int LinearRhs::Evaluate(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* self = static_cast<LinearRhs*>(user);
  try {
    const Eigen::Index n = self->a.rows();
    Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), n);
    Eigen::Map<Eigen::VectorXd> dx(N_VGetArrayPointer(ydot), n);
    self->a.Apply(x.data(), dx.data());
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

void LinearRhs::RethrowPending() {
  if (!pending) return;
  auto error = pending;
  pending = nullptr;
  std::rethrow_exception(error);
}

SerialState::SerialState(const Eigen::VectorXd& x0) : context(new SUNContext), size(x0.size()) {
  if (SUNContext_Create(nullptr, context.get()) != 0) {
    // The deleter would free a context that was never created.
    delete context.release();
    throw IntegrationError("SUNContext_Create failed");
  }
  y.reset(N_VNew_Serial(static_cast<sunindextype>(size), *context));
  if (!y) throw IntegrationError("N_VNew_Serial failed");
  UseEigenKernels(y.get());  // before any solver clones it
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(y.get()), size) = x0;
}

}  // namespace detail

LinearOdeIntegrator::LinearOdeIntegrator(const numerics::SparsePlusLowRank& a,
                                         const Eigen::SparseMatrix<double>& b_ex, Forcing forcing,
                                         const Eigen::VectorXd& x0, double t0, const IntegratorOptions& options)
    : t_(t0), size_(a.rows()) {
  detail::LinearRhs rhs(a, b_ex, std::move(forcing));
  if (options.method == Method::kCharacteristic) {
    stepper_ = detail::MakeCharacteristicStepper(std::move(rhs), x0, t0, options);
    return;
  }
  if (options.method == Method::kRk4) {
    stepper_ = detail::MakeRk4Stepper(std::move(rhs), x0, t0, options);
    return;
  }
  const bool erk = options.method == Method::kErk;
  auto logger = GetLogger(erk ? "pdeode.arkode" : "pdeode.cvode");
  stepper_ = erk ? detail::MakeErkStepper(std::move(rhs), x0, t0, options, logger)
                 : detail::MakeCvodeStepper(std::move(rhs), x0, t0, options, logger);
}

LinearOdeIntegrator::~LinearOdeIntegrator() = default;

void LinearOdeIntegrator::AdvanceTo(double t_out) { t_ = stepper_->AdvanceTo(t_out); }

Eigen::Map<const Eigen::VectorXd> LinearOdeIntegrator::state() const { return {stepper_->state(), size_}; }

IntegratorStats LinearOdeIntegrator::Stats() const { return stepper_->Stats(); }

}  // namespace pdeode::simulation
