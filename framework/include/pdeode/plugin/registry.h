#pragma once
/// @file
/// Discovery, loading and lifetime of PDE plugins.
///
/// Search order: the built-in plugin folder, `pdeode/plugins` next to the framework library
/// (`<build>/lib/pdeode/plugins` in a build tree, `<prefix>/lib/pdeode/plugins` once installed:
/// both found from where libpdeode actually is, so a moved prefix still works), then
/// `PDEODE_PLUGIN_PATH` (colon-separated), then explicit paths (`--plugin-path`, a scenario's
/// `pde.plugin_path`). Files that are not shared libraries and
/// shared libraries that are not pdeode plugins are skipped with a debug message. A plugin name
/// found twice is reported (a warning naming both files); the first one found wins.
///
/// Lifetime: every object created from a plugin holds the plugin's library, so the library stays
/// loaded as long as any model lives, whatever happens to the registry (Boost.DLL tutorial 8).

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pdeode/pde/operator.h"

namespace boost::dll {
class shared_library;
}
namespace spdlog {
class logger;
}

namespace pdeode {

class LoadedPlugin;

/// Deleter that keeps the plugin library loaded until the model is gone.
struct LibraryHoldingDeleter {
  std::shared_ptr<const LoadedPlugin> plugin;
  void operator()(const PdeModel* model) const;
};
using PdeModelPtr = std::unique_ptr<const PdeModel, LibraryHoldingDeleter>;

/// What `pdeode plugins` shows for one plugin.
struct PluginListing {
  std::string name;
  std::string version;
  std::filesystem::path file;
  std::string description;
  const ParameterSchema* schema{nullptr};  ///< valid while the registry lives
};

class PluginRegistry {
 public:
  /// `pdeode/plugins` in the folder of the loaded framework library (empty if the loader cannot
  /// say where that is).
  static std::filesystem::path BuiltInFolder();
  /// The default folders: BuiltInFolder(), then each entry of PDEODE_PLUGIN_PATH.
  static std::vector<std::filesystem::path> DefaultSearchPath();

  explicit PluginRegistry(std::shared_ptr<spdlog::logger> logger);
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  /// Loads every plugin in `folder` (not recursive). A missing folder is skipped silently.
  void ScanFolder(const std::filesystem::path& folder);
  /// Scans DefaultSearchPath() in order.
  void ScanDefaultPath();
  /// Loads one file that must be a pdeode plugin.
  /// @throws PluginError naming the file: not a shared library, not a pdeode plugin, wrong ABI
  ///         version or struct size, build fingerprint mismatch, missing factory, factory threw.
  /// @returns the plugin name.
  std::string LoadFile(const std::filesystem::path& file);
  /// A scenario's `pde.plugin_path`: each folder scanned, each file loaded (again is a no-op).
  void LoadPluginPaths(const std::vector<std::filesystem::path>& paths);

  std::vector<PluginListing> List() const;
  bool Has(const std::string& name) const;
  /// @throws InputError listing the known plugins and the searched folders.
  const PdePlugin& Get(const std::string& name) const;

  /// Validates `raw` against the plugin's schema and creates the model.
  /// @param key_path where the parameters live, for messages ("pde.parameters").
  PdeModelPtr CreateModel(const std::string& name,
                          const std::map<std::string, RawParameter>& raw,
                          const std::string& key_path) const;

 private:
  std::shared_ptr<const LoadedPlugin> Find(const std::string& name) const;
  std::shared_ptr<const LoadedPlugin> Load(const std::filesystem::path& file) const;
  std::shared_ptr<const LoadedPlugin> Instantiate(boost::dll::shared_library library,
                                                  const std::filesystem::path& file) const;
  void Register(std::shared_ptr<const LoadedPlugin> plugin);

  std::shared_ptr<spdlog::logger> logger_;
  std::map<std::string, std::shared_ptr<const LoadedPlugin>> plugins_;
  std::vector<std::filesystem::path> searched_;
};

}  // namespace pdeode
