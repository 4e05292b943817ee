// Broken on purpose: the factory throws (as a plugin whose constructor fails would).
#include <stdexcept>

#include "pdeode/plugin/abi.h"

namespace {
class ThrowingPlugin : public pdeode::PdePlugin {
 public:
  ThrowingPlugin() { throw std::runtime_error("cannot find my data table"); }
  std::string Description() const override { return ""; }
  const pdeode::ParameterSchema& Schema() const override { return schema_; }
  std::unique_ptr<pdeode::PdeModel> CreateModel(const pdeode::ParameterSet&,
                                                const pdeode::HostServices&) const override {
    return nullptr;
  }

 private:
  pdeode::ParameterSchema schema_;
};
}  // namespace

PDEODE_REGISTER_PLUGIN(ThrowingPlugin, "abi_throwing_factory", "0.0.1")
