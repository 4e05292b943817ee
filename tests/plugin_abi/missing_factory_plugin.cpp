// Broken on purpose: a valid descriptor but no factory symbol.
#include "pdeode/plugin/abi.h"

namespace broken {
extern "C" const PdeodePluginDescriptor descriptor = {
    sizeof(PdeodePluginDescriptor), pdeode::kPluginAbiVersion, "abi_missing_factory", "0.0.1",
    PDEODE_BUILD_FINGERPRINT};
}  // namespace broken

BOOST_DLL_ALIAS(broken::descriptor, pdeode_plugin_descriptor)
