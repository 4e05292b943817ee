// Broken on purpose, one way per build (HOSTILE_KIND): plugin code that must never abort the host.
//   1 the schema declares a parameter twice (in the plugin's constructor)
//   2 CreateModel throws something that is no std::exception (throw 42)
//   3 CreateModel reads a parameter its schema does not declare
//   4 the model's TransferFunction throws 42
//   5 the model's Discretize ends the process with status 0 (std::_Exit(0), in a batch's worker)
//   6 the model's Discretize never returns (it sleeps for an hour)
//   7 the plugin's constructor (its factory, run when the folder is scanned) never returns
#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>

#include "pdeode/plugin/abi.h"

#ifndef HOSTILE_KIND
#define HOSTILE_KIND 0
#endif
#define HOSTILE_STRINGIFY_(x) #x
#define HOSTILE_STRINGIFY(x) HOSTILE_STRINGIFY_(x)

namespace {

constexpr int kKind = HOSTILE_KIND;

class HostileModel final : public pdeode::PdeModel {
 public:
  pdeode::ModelInfo Info() const override {
    pdeode::ModelInfo info;
    info.roles = {pdeode::Role::kActuator};
    info.input_names = {"u"};
    info.output_names = {"z"};
    info.stable_part_abscissa = -1.0;
    info.description = "hostile lag";
    return info;
  }
  Eigen::MatrixXcd TransferFunction(pdeode::Complex s) const override {
    if (kKind == 4) throw 42;
    return Eigen::MatrixXcd::Constant(1, 1, 1.0 / (s + 1.0));
  }
  pdeode::DiscreteSystem Discretize(int /*resolution*/) const override {
    if (kKind == 5) std::_Exit(0);
    if (kKind == 6) std::this_thread::sleep_for(std::chrono::hours(1));
    pdeode::DiscreteSystem system;
    system.A.resize(1, 1);
    system.A.insert(0, 0) = -1.0;
    system.B.resize(1, 1);
    system.B.insert(0, 0) = 1.0;
    system.C.resize(1, 1);
    system.C.insert(0, 0) = 1.0;
    system.D.resize(1, 1);
    return system;
  }
};

class HostilePlugin final : public pdeode::PdePlugin {
 public:
  HostilePlugin() {
    if (kKind == 7) std::this_thread::sleep_for(std::chrono::hours(1));
    schema_.AddReal("rate", 1.0, "1/s", "decay rate", pdeode::Range::Above(0.0));
    if (kKind == 1) schema_.AddReal("rate", 2.0, "1/s", "the same name again");
  }
  std::string Description() const override { return "test plugin with a planted fault"; }
  const pdeode::ParameterSchema& Schema() const override { return schema_; }
  std::unique_ptr<pdeode::PdeModel> CreateModel(const pdeode::ParameterSet& parameters,
                                                const pdeode::HostServices& /*services*/) const override {
    if (kKind == 2) throw 42;
    if (kKind == 3) static_cast<void>(parameters.GetReal("undeclared"));
    return std::make_unique<HostileModel>();
  }

 private:
  pdeode::ParameterSchema schema_;
};

}  // namespace

PDEODE_REGISTER_PLUGIN(HostilePlugin, "abi_hostile_" HOSTILE_STRINGIFY(HOSTILE_KIND), "0.0.1")
