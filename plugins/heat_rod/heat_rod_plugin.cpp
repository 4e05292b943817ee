// Registration of the heat_rod plugin: description, schema, factory, Boost.DLL aliases.
#include <memory>
#include <string>

#include "pdeode/plugin/abi.h"
#include "plugins/heat_rod/heat_rod_model.h"

namespace pdeode::plugins::heat_rod {

class HeatRodPlugin final : public PdePlugin {
 public:
  std::string Description() const override {
    return "Heat rod with inputs and outputs inside the domain: z_t = (a(x) z_x)_x + r(x) z + sum_j b_j(x) u_j "
           "on (0, length), each end dirichlet or neumann. One or two inputs spread evenly over intervals "
           "(b_j = 1/(to - from) on [from, to]), optionally a last input z_x(end) = u at a neumann end "
           "(flux_input); one or two outputs, the averages of z over intervals. Defaults: RORPack's "
           "heat_1d_3 geometry (inputs on [0.3, 0.4] and [0.6, 0.7], outputs on [0.1, 0.2] and [0.8, 0.9], "
           "neumann at 0, dirichlet at 1). Exact G by multi-domain Chebyshev collocation cut at every "
           "interval end; lumped-mass linear elements on a uniform grid (the conservative difference "
           "scheme), B and C integrated exactly against the hat functions, L2 trapezoid Gram matrix.";
  }
  const ParameterSchema& Schema() const override { return HeatRodSchema(); }
  std::unique_ptr<PdeModel> CreateModel(const ParameterSet& parameters,
                                        const HostServices& /*services*/) const override {
    return std::make_unique<HeatRodModel>(HeatRodConfig::FromParameters(parameters));
  }
};

}  // namespace pdeode::plugins::heat_rod

using pdeode::plugins::heat_rod::HeatRodPlugin;
PDEODE_REGISTER_PLUGIN(HeatRodPlugin, "heat_rod", "1.0.0")
