#pragma once
/// @file
/// The plugin ABI. A plugin library exports exactly two Boost.DLL aliases:
///  - `pdeode_plugin_descriptor`: a C struct (below) that the host reads and checks *before*
///    calling any C++ in the plugin: struct size, ABI version, name, version, build fingerprint;
///  - `pdeode_create_plugin`: a factory returning a new `pdeode::PdePlugin`.
/// Write `PDEODE_REGISTER_PLUGIN(MyPlugin, "my_pde", "1.0.0")` once in the plugin's .cpp file.

#include <boost/dll/alias.hpp>

#include <cstdint>

#include "pdeode/pde/operator.h"

extern "C" {
/// Plain C so that a host can read it whatever compiler built the plugin.
struct PdeodePluginDescriptor {
  std::uint32_t struct_size;      ///< sizeof(PdeodePluginDescriptor) in the plugin's build
  std::uint32_t abi_version;      ///< pdeode::kPluginAbiVersion in the plugin's build
  const char* plugin_name;        ///< lower_snake, the name scenarios use
  const char* plugin_version;     ///< the plugin's own version
  const char* build_fingerprint;  ///< PDEODE_BUILD_FINGERPRINT in the plugin's build
};
}

namespace pdeode {

/// Bumped whenever PdePlugin, PdeModel or any type they exchange changes layout or meaning.
/// 2: ParameterSet::Key. 3: ModelInfo::stable_part_abscissa required, schema ranges as Range.
/// 4: UnstableMode::frequency and the imaginary couplings (complex-conjugate pairs).
/// 5: DiscreteSystem::nodes is (number of nodes) × d, DiscreteSystem::grid (2-D plates).
/// 6: ProfileMap::input_map (the value at a Dirichlet input node).
#define PDEODE_PLUGIN_ABI_VERSION 7
inline constexpr std::uint32_t kPluginAbiVersion = PDEODE_PLUGIN_ABI_VERSION;

using PluginFactory = PdePlugin*();

}  // namespace pdeode

#define PDEODE_STRINGIFY_DETAIL(x) #x
#define PDEODE_STRINGIFY(x) PDEODE_STRINGIFY_DETAIL(x)

/// What must agree between host and plugin for C++ objects to cross: compiler, standard library
/// ABI, language standard and Eigen (whose types appear in the interface).
#define PDEODE_BUILD_FINGERPRINT                                                   \
  "abi=" PDEODE_STRINGIFY(PDEODE_PLUGIN_ABI_VERSION) " gcc=" __VERSION__                                   \
  " cxx=" PDEODE_STRINGIFY(__cplusplus)                                            \
  " glibcxx_cxx11_abi=" PDEODE_STRINGIFY(_GLIBCXX_USE_CXX11_ABI)                   \
  " eigen=" PDEODE_STRINGIFY(EIGEN_WORLD_VERSION) "." PDEODE_STRINGIFY(           \
      EIGEN_MAJOR_VERSION) "." PDEODE_STRINGIFY(EIGEN_MINOR_VERSION)

/// Exports the descriptor and the factory of `PluginClass` (default-constructible PdePlugin).
#define PDEODE_REGISTER_PLUGIN(PluginClass, name, version)                              \
  namespace pdeode_plugin_export {                                                      \
  extern "C" const PdeodePluginDescriptor pdeode_descriptor_instance = {                \
      sizeof(PdeodePluginDescriptor), ::pdeode::kPluginAbiVersion, name, version,       \
      PDEODE_BUILD_FINGERPRINT};                                                        \
  ::pdeode::PdePlugin* pdeode_create_instance() { return new PluginClass(); }           \
  }                                                                                     \
  BOOST_DLL_ALIAS(pdeode_plugin_export::pdeode_descriptor_instance,                     \
                  pdeode_plugin_descriptor)                                             \
  BOOST_DLL_ALIAS(pdeode_plugin_export::pdeode_create_instance, pdeode_create_plugin)
