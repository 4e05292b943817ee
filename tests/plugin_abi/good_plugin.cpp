// A minimal, correct plugin: the first-order lag ż = −k z + u, y = z, G(s) = 1/(s + k).
#include "pdeode/plugin/abi.h"

namespace {

class LagModel final : public pdeode::PdeModel {
 public:
  explicit LagModel(double rate) : rate_(rate) {}
  pdeode::ModelInfo Info() const override {
    pdeode::ModelInfo info;
    info.roles = {pdeode::Role::kActuator, pdeode::Role::kSensor};
    info.input_names = {"u"};
    info.output_names = {"z"};
    info.stable_part_abscissa = -rate_;
    info.description = "first-order lag";
    return info;
  }
  Eigen::MatrixXcd TransferFunction(pdeode::Complex s) const override {
    Eigen::MatrixXcd g(1, 1);
    g(0, 0) = 1.0 / (s + rate_);
    return g;
  }
  pdeode::DiscreteSystem Discretize(int /*resolution*/) const override {
    pdeode::DiscreteSystem system;
    system.A.resize(1, 1);
    system.A.insert(0, 0) = -rate_;
    system.B.resize(1, 1);
    system.B.insert(0, 0) = 1.0;
    system.C.resize(1, 1);
    system.C.insert(0, 0) = 1.0;
    system.D.resize(1, 1);
    return system;
  }

 private:
  double rate_;
};

class LagPlugin final : public pdeode::PdePlugin {
 public:
  LagPlugin() { schema_.AddReal("rate", 1.0, "1/s", "decay rate k", pdeode::Range::AboveUpTo(0.0, 100.0)); }
  std::string Description() const override { return "test plugin: first-order lag"; }
  const pdeode::ParameterSchema& Schema() const override { return schema_; }
  std::unique_ptr<pdeode::PdeModel> CreateModel(const pdeode::ParameterSet& parameters,
                                                const pdeode::HostServices& services) const override {
    services.logger->debug("creating lag model");
    return std::make_unique<LagModel>(parameters.GetReal("rate"));
  }

 private:
  pdeode::ParameterSchema schema_;
};

}  // namespace

PDEODE_REGISTER_PLUGIN(LagPlugin, "abi_good", "2.1.0")
