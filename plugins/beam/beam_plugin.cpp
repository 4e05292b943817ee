// Registration of the beam plugin: description, schema, factory, Boost.DLL aliases.
#include <memory>
#include <string>

#include "pdeode/plugin/abi.h"
#include "plugins/beam/beam_model.h"

namespace pdeode::plugins::beam {

class BeamPlugin final : public PdePlugin {
 public:
  std::string Description() const override {
    return "Kelvin-Voigt Euler-Bernoulli beam w_tt + d w_t + EI (w + beta w_t)_xxxx = 0 on (0, l), clamped or "
           "pinned at 0, free at l and loaded there by a force (EI (w + beta w_t)_xxx(l) = -u) or a moment "
           "(EI (w + beta w_t)_xx(l) = u); output w or w_t at sensor_position * l. Exact G from a 4 x 4 boundary "
           "system in Krylov functions (small |k|) or bounded exponentials (overflow-free), "
           "k^4 = -(s^2 + d s)/(EI (1 + beta s)); eigenvalues from the frequency equation (clamped: "
           "1 + cos cosh = 0, pinned: tan = tanh and the rigid rotation), accumulating at -1/beta. Five-point "
           "finite differences with ghost nodes (the tip a half cell), energy Gram matrix, O(h^2).";
  }
  const ParameterSchema& Schema() const override { return BeamSchema(); }
  std::unique_ptr<PdeModel> CreateModel(const ParameterSet& parameters,
                                        const HostServices& /*services*/) const override {
    return std::make_unique<BeamModel>(BeamConfig::FromParameters(parameters));
  }
};

}  // namespace pdeode::plugins::beam

using pdeode::plugins::beam::BeamPlugin;
PDEODE_REGISTER_PLUGIN(BeamPlugin, "beam", "1.1.0")
