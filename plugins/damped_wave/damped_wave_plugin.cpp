// Registration of the damped_wave plugin: the schema, the factory, the Boost.DLL aliases.
#include <memory>

#include "pdeode/plugin/abi.h"
#include "plugins/damped_wave/damped_wave_model.h"

namespace pdeode::plugins::damped_wave {

class DampedWavePlugin final : public PdePlugin {
 public:
  std::string Description() const override {
    return "Damped wave z_tt = c^2 z_xx + beta z_xxt - d z_t on (0, l) (c > 0, beta >= 0; d >= "
           "0, or d < 0 with beta > 0: a galloping cable with finitely many unstable modes), "
           "state (z, z_t) in H1 x L2. At x = 0 (the ODE end): free z_x = 0, fixed z = 0 or "
           "damped z_x = k z_t (c k = 1 absorbs: the paper's Example 5.2). Input at x = l: "
           "Dirichlet z = u or Neumann z_x = u (with beta > 0: the force c^2 z_x + beta z_xt = "
           "c^2 u; beta > 0 needs a fixed end and Neumann input). Output z(0), z_t(0) or z_x(0). "
           "Exact G(s) in closed form via cosh(mu x), sinh(mu x)/mu with mu^2 = (s^2 + d s)/(c^2 "
           "+ beta s). Discretized by energy-"
           "consistent second-order finite differences (ghost nodes at Neumann/damped ends) with "
           "an O(h^2) Kelvin-Voigt grid viscosity that damps the grid-scale modes a central "
           "scheme leaves almost undamped.";
  }
  const ParameterSchema& Schema() const override { return DampedWaveSchema(); }
  std::unique_ptr<PdeModel> CreateModel(const ParameterSet& parameters,
                                        const HostServices& /*services*/) const override {
    return std::make_unique<DampedWaveModel>(ConfigFromParameters(parameters));
  }
};

}  // namespace pdeode::plugins::damped_wave

PDEODE_REGISTER_PLUGIN(pdeode::plugins::damped_wave::DampedWavePlugin, "damped_wave", "1.0.0")
