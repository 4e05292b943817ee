// Registration of the heat_plate plugin: the schema, the factory, the Boost.DLL aliases.
#include <memory>

#include "pdeode/plugin/abi.h"
#include "plugins/heat_plate/heat_plate_model.h"

namespace pdeode::plugins::heat_plate {

class HeatPlatePlugin final : public PdePlugin {
 public:
  std::string Description() const override {
    return "Heat plate z_t = a (z_xx + z_yy) + r z on the rectangle (0, L_x) x (0, L_y); each edge "
           "neumann, dirichlet or robin (dz/dn + beta z = 0). Input: the flux dz/dn = u on a segment of "
           "one edge; output: the mean of z over a segment of an edge. G(s) by separation of variables "
           "along the input edge (a series of 1-D cosh/sinh transfer functions, truncated below 1e-10); "
           "eigenvalues r - a (kx^2 + ky^2) in closed form (Robin wavenumbers by root finding); the "
           "constant mode of the all-neumann plate (r >= 0) is moved into the ODE. Discretized by the "
           "5-point stencil on (N + 1) x (N L_y/L_x + 1) vertices with half cells on the edges; "
           "area-weighted Gram matrix; second order.";
  }
  const ParameterSchema& Schema() const override { return HeatPlateSchema(); }
  std::unique_ptr<PdeModel> CreateModel(const ParameterSet& parameters,
                                        const HostServices& /*services*/) const override {
    return std::make_unique<HeatPlateModel>(ConfigFromParameters(parameters));
  }
};

}  // namespace pdeode::plugins::heat_plate

PDEODE_REGISTER_PLUGIN(pdeode::plugins::heat_plate::HeatPlatePlugin, "heat_plate", "1.0.0")
