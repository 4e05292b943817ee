// Registration of the transport plugin: the schema, the factory, the Boost.DLL aliases.
#include <memory>

#include "pdeode/plugin/abi.h"
#include "plugins/transport/transport_model.h"

namespace pdeode::plugins::transport {

class TransportPlugin final : public PdePlugin {
 public:
  std::string Description() const override {
    return "Transport line z_t = c z_x + r z on (0, l), c > 0: the signal travels toward x = 0 "
           "(where the ODE sits) from the inflow z(l) = u; output z(0). G(s) = "
           "exp(-(s - r) l / c) (a delay l/c with gain exp(r l / c)); the spectrum is empty. "
           "Discretized by the method of lines with second-order upwind differences (upwind side "
           "x + h, central stencil next to the inflow; 'upwind1' for first order); states "
           "z(x_0..x_{N-1}), L2 trapezoid Gram matrix.";
  }
  const ParameterSchema& Schema() const override { return TransportSchema(); }
  std::unique_ptr<PdeModel> CreateModel(const ParameterSet& parameters,
                                        const HostServices& /*services*/) const override {
    return std::make_unique<TransportModel>(ConfigFromParameters(parameters));
  }
};

}  // namespace pdeode::plugins::transport

PDEODE_REGISTER_PLUGIN(pdeode::plugins::transport::TransportPlugin, "transport", "1.0.0")
