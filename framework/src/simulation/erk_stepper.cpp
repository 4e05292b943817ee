/// ARKODE ERKStep for `erk`: the adaptive Dormand–Prince 5(4) pair under rtol/atol, for non-stiff
/// loops where the tolerance should hold for every discrete mode (`rk4` is rk4_stepper.cpp).
#include <arkode/arkode_erkstep.h>
#include <fmt/format.h>

#include "stepper.h"

namespace pdeode::simulation::detail {
namespace {

struct ErkDeleter {
  void operator()(void* memory) const { ERKStepFree(&memory); }
};

std::string FlagName(long flag) { return SundialsFlagName(&ERKStepGetReturnFlagName, flag); }

class ErkStepper final : public Stepper {
 public:
  ErkStepper(LinearRhs rhs, const Eigen::VectorXd& x0, double t0, const IntegratorOptions& options,
             std::shared_ptr<spdlog::logger> logger)
      : rhs_(std::move(rhs)), state_(x0), logger_(std::move(logger)), method_(options.method), t_(t0) {
    erk_.reset(ERKStepCreate(&LinearRhs::Evaluate, t0, state_.y.get(), *state_.context));
    if (!erk_) throw IntegrationError("ERKStepCreate failed");
    void* memory = erk_.get();
    Check(ERKStepSetUserData(memory, &rhs_), "ERKStepSetUserData");
    Check(ERKStepSetErrHandlerFn(memory, &ErkStepper::ErrorHandler, this), "ERKStepSetErrHandlerFn");
    Check(ERKStepSStolerances(memory, options.rtol, options.atol), "ERKStepSStolerances");
    Check(ERKStepSetMaxNumSteps(memory, options.max_steps_per_output), "ERKStepSetMaxNumSteps");
    if (options.max_step > 0) Check(ERKStepSetMaxStep(memory, options.max_step), "ERKStepSetMaxStep");
    if (options.t_end > 0) Check(ERKStepSetStopTime(memory, options.t_end), "ERKStepSetStopTime");
    // Dormand–Prince 5(4), scipy's RK45: on Example 5.2 at rtol 1e-8 it takes 30,676 steps
    // where ARKODE's default fourth-order pair takes 130,505.
    Check(ERKStepSetTableNum(memory, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
  }

  double AdvanceTo(double t_out) override {
    double reached = t_;
    const int flag = ERKStepEvolve(erk_.get(), t_out, state_.y.get(), &reached, ARK_NORMAL);
    rhs_.RethrowPending();
    if (flag < 0) {
      double step = 0.0;
      ERKStepGetLastStep(erk_.get(), &step);
      throw IntegrationError(SundialsFailure("ARKODE", method_, reached, step, FlagName(flag)));
    }
    t_ = reached;
    return reached;
  }

  const double* state() const override { return N_VGetArrayPointer(state_.y.get()); }

  IntegratorStats Stats() const override {
    IntegratorStats stats;
    void* memory = erk_.get();
    ERKStepGetNumSteps(memory, &stats.steps);
    ERKStepGetNumRhsEvals(memory, &stats.rhs_evaluations);
    ERKStepGetNumErrTestFails(memory, &stats.error_test_failures);
    ERKStepGetLastStep(memory, &stats.last_step);
    return stats;
  }

 private:
  static void ErrorHandler(int code, const char* module, const char* function, char* message, void* user) {
    // Only log here: throwing through ARKODE's C frames is undefined behaviour.
    static_cast<ErkStepper*>(user)->logger_->debug("{} {} ({}): {}", module, function, code, message);
  }

  static void Check(int flag, const char* call) {
    if (flag < 0) throw IntegrationError(fmt::format("{} failed: {}", call, FlagName(flag)));
  }

  // Declaration order = reverse destruction order: ARKODE first, the context (in state_) last.
  LinearRhs rhs_;
  SerialState state_;
  std::shared_ptr<spdlog::logger> logger_;
  Method method_;
  double t_;
  std::unique_ptr<void, ErkDeleter> erk_;
};

}  // namespace

std::unique_ptr<Stepper> MakeErkStepper(LinearRhs rhs, const Eigen::VectorXd& x0, double t0,
                                        const IntegratorOptions& options, std::shared_ptr<spdlog::logger> logger) {
  return std::make_unique<ErkStepper>(std::move(rhs), x0, t0, options, std::move(logger));
}

}  // namespace pdeode::simulation::detail
