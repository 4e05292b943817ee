// Broken on purpose: a descriptor claiming a future ABI version. The host must refuse it before
// calling the factory (which would abort the test if it were called).
#include <cstdlib>

#include "pdeode/plugin/abi.h"

namespace broken {
extern "C" const PdeodePluginDescriptor descriptor = {sizeof(PdeodePluginDescriptor), 999,
                                                      "abi_wrong_version", "0.0.1",
                                                      PDEODE_BUILD_FINGERPRINT};
pdeode::PdePlugin* create() { std::abort(); }
}  // namespace broken

BOOST_DLL_ALIAS(broken::descriptor, pdeode_plugin_descriptor)
BOOST_DLL_ALIAS(broken::create, pdeode_create_plugin)
