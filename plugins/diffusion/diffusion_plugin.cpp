// Registration of the diffusion plugin: description, schema, factory, Boost.DLL aliases.
#include <memory>
#include <string>

#include "pdeode/plugin/abi.h"
#include "plugins/diffusion/diffusion_model.h"

namespace pdeode::plugins::diffusion {

class DiffusionPlugin final : public PdePlugin {
 public:
  std::string Description() const override {
    return "Diffusion (heat) rod z_t = (a(x) z_x)_x + r(x) z on (0, length), a > 0 and r "
           "constants or expressions in x. The input u acts at input_end as a value z = u "
           "(Dirichlet; not admissible on L2) or a flux z_x = u (B = a(end) delta_end on the "
           "right, -a(0) delta_0 on the left); the other end is dirichlet, neumann or robin "
           "(dz/dn + alpha z = 0, outward normal). Output: z or z_x at the free end, the input "
           "end or an interior point. Defaults: the rod of Example 5.1, z_x(0) = 0, z_x(1) = u, "
           "y = z(0), G(s) = 1/(sqrt(s) sinh sqrt(s)), one unstable mode lambda = 0. Exact G in "
           "closed form for constant coefficients, by an order-6 shooting solve otherwise. "
           "Discretized by conservative second-order finite differences on a uniform grid "
           "(half cells at Neumann/Robin/flux ends, Dirichlet nodes eliminated), L2 trapezoid "
           "Gram matrix, profile 'z' at all nodes (zero at a Dirichlet input node).";
  }
  const ParameterSchema& Schema() const override { return DiffusionSchema(); }
  std::unique_ptr<PdeModel> CreateModel(const ParameterSet& parameters,
                                        const HostServices& services) const override {
    return std::make_unique<DiffusionModel>(DiffusionConfig::FromParameters(parameters),
                                            services.logger);
  }
};

}  // namespace pdeode::plugins::diffusion

using pdeode::plugins::diffusion::DiffusionPlugin;
PDEODE_REGISTER_PLUGIN(DiffusionPlugin, "diffusion", "1.0.0")
