#include "pdeode/plugin/registry.h"

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <elf.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "pdeode/core/error.h"
#include "pdeode/core/logging.h"
#include "pdeode/pde/contract.h"
#include "pdeode/plugin/abi.h"
#include "pdeode/plugin/call_limit.h"
#include "pdeode/plugin/checked_model.h"

namespace fs = std::filesystem;

namespace pdeode {

/// A loaded library and the plugin object created from it. Member order matters: `plugin_`
/// (code from the library) is destroyed before `library_` unloads it.
class LoadedPlugin {
 public:
  LoadedPlugin(boost::dll::shared_library library, std::unique_ptr<PdePlugin> plugin,
               std::string name, std::string version, fs::path file)
      : library_(std::move(library)),
        plugin_(std::move(plugin)),
        name_(std::move(name)),
        version_(std::move(version)),
        file_(std::move(file)) {}
  ~LoadedPlugin() { plugin_.reset(); }

  const PdePlugin& plugin() const { return *plugin_; }
  const std::string& name() const { return name_; }
  const std::string& version() const { return version_; }
  const fs::path& file() const { return file_; }

 private:
  boost::dll::shared_library library_;
  std::unique_ptr<PdePlugin> plugin_;
  std::string name_;
  std::string version_;
  fs::path file_;
};

void LibraryHoldingDeleter::operator()(const PdeModel* model) const {
  delete model;  // runs the plugin's destructor while `plugin` still holds the library
}

namespace {

constexpr const char* kDescriptorAlias = "pdeode_plugin_descriptor";
constexpr const char* kFactoryAlias = "pdeode_create_plugin";

bool LooksLikeSharedLibrary(const fs::path& file) {
  const std::string name = file.filename().string();
  return file.extension() == ".so" || name.find(".so.") != std::string::npos ||
         file.extension() == ".dylib";
}

/// Whether `file` is a 64-bit ELF file whose headers and loadable segments all lie inside it.
/// dlopen maps the segments a truncated library claims, and touching them ends the process with
/// SIGBUS: a half-copied plugin in a search folder must be skipped, not kill every command.
bool WholeElfFile(const fs::path& file, std::string* reason) {
  std::error_code error;
  const auto size = fs::file_size(file, error);
  std::ifstream in(file, std::ios::binary);
  Elf64_Ehdr header{};
  if (error || !in.read(reinterpret_cast<char*>(&header), sizeof header) ||
      std::memcmp(header.e_ident, ELFMAG, SELFMAG) != 0 || header.e_ident[EI_CLASS] != ELFCLASS64) {
    *reason = "not a loadable shared library (not a 64-bit ELF file)";
    return false;
  }
  const auto inside = [size](std::uint64_t offset, std::uint64_t length) {
    return offset <= size && length <= size - offset;
  };
  if (header.e_phentsize != sizeof(Elf64_Phdr) ||
      !inside(header.e_phoff, std::uint64_t{header.e_phnum} * sizeof(Elf64_Phdr)) ||
      !inside(header.e_shoff, std::uint64_t{header.e_shnum} * header.e_shentsize)) {
    *reason = fmt::format("truncated or damaged ELF file ({} bytes; its headers lie beyond the end)", size);
    return false;
  }
  in.seekg(static_cast<std::streamoff>(header.e_phoff));
  for (int i = 0; i < header.e_phnum; ++i) {
    Elf64_Phdr segment{};
    if (!in.read(reinterpret_cast<char*>(&segment), sizeof segment)) {
      *reason = "truncated ELF file (program headers)";
      return false;
    }
    if (segment.p_type == PT_LOAD && !inside(segment.p_offset, segment.p_filesz)) {
      *reason = fmt::format("truncated ELF file ({} bytes; a loadable segment ends at byte {})", size,
                            segment.p_offset + segment.p_filesz);
      return false;
    }
  }
  return true;
}

/// Opens `file` as a shared library and checks that it exports the pdeode descriptor.
/// Returns false with `reason` set when the file is no library or a library that is no plugin:
/// both are skipped quietly when scanning folders, and are errors when a file is named.
/// (Boost 1.74's library_info could read the symbols without loading the library, but it
/// misreads small ELF files, so the library is opened with dlopen; it runs only static
/// initializers of a foreign library, never any pdeode code.)
bool OpenPluginLibrary(const fs::path& file, boost::dll::shared_library* library,
                       std::string* reason) {
  if (!WholeElfFile(file, reason)) return false;
  try {
    library->load(file, boost::dll::load_mode::rtld_lazy | boost::dll::load_mode::rtld_local);
  } catch (const std::system_error& error) {
    *reason = fmt::format("not a loadable shared library ({})", error.what());
    return false;
  }
  if (!library->has(kDescriptorAlias)) {
    *reason = fmt::format(
        "shared library is not a pdeode plugin (no '{}' symbol; plugins end their source with "
        "PDEODE_REGISTER_PLUGIN)",
        kDescriptorAlias);
    library->unload();
    return false;
  }
  return true;
}

}  // namespace

fs::path PluginRegistry::BuiltInFolder() {
  // The folder of the file this line was loaded from (dladdr), i.e. of libpdeode itself, not of
  // the program: the build tree and an installed prefix both keep the built-in plugins at
  // <folder of libpdeode>/pdeode/plugins, so neither a build path nor an install prefix is
  // compiled in and a prefix still works after it was moved. canonical() resolves the soname
  // symlink and any `bin/../lib` the loader used, so the folder is where the library really is.
  std::error_code error;
  const fs::path library = boost::dll::this_line_location(error);
  if (error || library.empty()) return {};
  fs::path real = fs::canonical(library, error);
  if (error) real = fs::absolute(library, error);
  return real.parent_path() / PDEODE_PLUGIN_SUBDIR;
}

std::vector<fs::path> PluginRegistry::DefaultSearchPath() {
  std::vector<fs::path> path;
  if (fs::path built_in = BuiltInFolder(); !built_in.empty()) path.push_back(std::move(built_in));
  if (const char* env = std::getenv("PDEODE_PLUGIN_PATH")) {
    std::stringstream entries(env);
    std::string entry;
    while (std::getline(entries, entry, ':')) {
      if (!entry.empty()) path.emplace_back(entry);
    }
  }
  return path;
}

PluginRegistry::PluginRegistry(std::shared_ptr<spdlog::logger> logger)
    : logger_(logger ? std::move(logger) : GetLogger("pdeode.plugins")) {}

PluginRegistry::~PluginRegistry() = default;

std::shared_ptr<const LoadedPlugin> PluginRegistry::Load(const fs::path& file) const {
  boost::dll::shared_library library;
  std::string reason;
  bool opened = false;
  {
    // Loading runs the library's static initialisers: plugin code as much as any call.
    const PluginCallTimer timer(file.filename().string(), "loading the library " + file.string());
    opened = OpenPluginLibrary(file, &library, &reason);
  }
  if (!opened) {
    throw PluginError(fmt::format("{}: {}", file.string(), reason));
  }
  return Instantiate(std::move(library), file);
}

std::shared_ptr<const LoadedPlugin> PluginRegistry::Instantiate(boost::dll::shared_library library,
                                                                const fs::path& file) const {
  const std::string where = file.string();
  // The descriptor is plain data: read and check it before touching any C++ in the plugin.
  const auto& descriptor = library.get_alias<const PdeodePluginDescriptor>(kDescriptorAlias);
  if (descriptor.abi_version != kPluginAbiVersion) {
    throw PluginError(fmt::format(
        "{}: plugin ABI version {} does not match this host's ABI version {}; rebuild the plugin "
        "against this pdeode",
        where, descriptor.abi_version, kPluginAbiVersion));
  }
  if (descriptor.struct_size != sizeof(PdeodePluginDescriptor)) {
    throw PluginError(fmt::format("{}: plugin descriptor has size {}, expected {}", where,
                                  descriptor.struct_size, sizeof(PdeodePluginDescriptor)));
  }
  const std::string name = descriptor.plugin_name ? descriptor.plugin_name : "";
  const std::string version = descriptor.plugin_version ? descriptor.plugin_version : "";
  const std::string fingerprint =
      descriptor.build_fingerprint ? descriptor.build_fingerprint : "";
  if (name.empty()) {
    throw PluginError(fmt::format("{}: plugin descriptor has no plugin name", where));
  }
  if (fingerprint != PDEODE_BUILD_FINGERPRINT) {
    throw PluginError(fmt::format(
        "{}: plugin '{}' was built differently from this host (plugin: '{}'; host: '{}'); "
        "rebuild it with the same compiler and pdeode",
        where, name, fingerprint, PDEODE_BUILD_FINGERPRINT));
  }
  if (!library.has(kFactoryAlias)) {
    throw PluginError(fmt::format("{}: plugin '{}' exports no factory symbol '{}'", where, name,
                                  kFactoryAlias));
  }
  auto& factory = library.get_alias<PluginFactory>(kFactoryAlias);
  std::unique_ptr<PdePlugin> plugin;
  try {
    const PluginCallTimer timer(name, "its factory");
    plugin.reset(factory());
  } catch (const std::exception& error) {
    throw PluginError(
        fmt::format("{}: the factory of plugin '{}' threw: {}", where, name, error.what()));
  } catch (...) {
    throw PluginError(
        fmt::format("{}: the factory of plugin '{}' threw a non-standard exception", where, name));
  }
  if (!plugin) {
    throw PluginError(fmt::format("{}: the factory of plugin '{}' returned null", where, name));
  }
  // The schema is static data: a broken one is refused at load, before any scenario uses it. Its
  // construction and the description are plugin code too: whatever they throw names the plugin.
  std::vector<std::string> schema_violations;
  try {
    const PluginCallTimer timer(name, "Schema() or Description()");
    schema_violations = SchemaViolations(plugin->Schema(), name);
    static_cast<void>(plugin->Description());
  } catch (const std::exception& error) {
    throw PluginError(fmt::format("{}: plugin '{}' broke its contract: {}", where, name, error.what()));
  } catch (...) {
    throw PluginError(fmt::format("{}: plugin '{}' broke its contract: its schema or description threw a "
                                  "non-standard exception", where, name));
  }
  if (!schema_violations.empty()) {
    throw PluginError(fmt::format("{}: plugin '{}' broke its contract: {}", where, name,
                                  fmt::join(schema_violations, "; ")));
  }
  return std::make_shared<const LoadedPlugin>(std::move(library), std::move(plugin), name,
                                              version, fs::absolute(file));
}

void PluginRegistry::Register(std::shared_ptr<const LoadedPlugin> plugin) {
  const auto it = plugins_.find(plugin->name());
  if (it != plugins_.end()) {
    if (fs::equivalent(it->second->file(), plugin->file())) return;
    logger_->warn("plugin '{}' found twice: {} and {}; using the first", plugin->name(),
                  it->second->file().string(), plugin->file().string());
    return;
  }
  logger_->debug("loaded plugin '{}' {} from {}", plugin->name(), plugin->version(),
                 plugin->file().string());
  plugins_.emplace(plugin->name(), std::move(plugin));
}

void PluginRegistry::ScanFolder(const fs::path& folder) {
  searched_.push_back(folder);
  std::error_code error;
  if (!fs::is_directory(folder, error)) {
    logger_->debug("plugin folder {} does not exist; skipped", folder.string());
    return;
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    if (entry.is_regular_file(error)) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());  // deterministic order, hence deterministic precedence
  for (const auto& file : files) {
    if (!LooksLikeSharedLibrary(file)) {
      logger_->debug("{}: not a shared library name; skipped", file.string());
      continue;
    }
    boost::dll::shared_library library;
    std::string reason;
    if (!OpenPluginLibrary(file, &library, &reason)) {
      logger_->debug("{}: {}; skipped", file.string(), reason);
      continue;
    }
    try {
      Register(Instantiate(std::move(library), file));
    } catch (const PluginError& broken) {
      // A broken plugin in a search folder must not stop the others from loading.
      logger_->warn("{}", broken.what());
    }
  }
}

void PluginRegistry::ScanDefaultPath() {
  for (const auto& folder : DefaultSearchPath()) ScanFolder(folder);
}

void PluginRegistry::LoadPluginPaths(const std::vector<fs::path>& paths) {
  for (const auto& path : paths) {
    if (fs::is_directory(path)) {
      ScanFolder(path);
    } else {
      LoadFile(path);
    }
  }
}

std::string PluginRegistry::LoadFile(const fs::path& file) {
  std::error_code error;
  if (!fs::is_regular_file(file, error)) {
    throw PluginError(fmt::format("{}: plugin file does not exist", file.string()));
  }
  auto plugin = Load(file);
  std::string name = plugin->name();
  Register(std::move(plugin));
  return name;
}

std::vector<PluginListing> PluginRegistry::List() const {
  std::vector<PluginListing> listing;
  for (const auto& [name, loaded] : plugins_) {
    listing.push_back({name, loaded->version(), loaded->file(), loaded->plugin().Description(),
                       &loaded->plugin().Schema()});
  }
  return listing;
}

bool PluginRegistry::Has(const std::string& name) const { return plugins_.count(name) > 0; }

std::shared_ptr<const LoadedPlugin> PluginRegistry::Find(const std::string& name) const {
  const auto it = plugins_.find(name);
  if (it != plugins_.end()) return it->second;
  std::string known;
  for (const auto& entry : plugins_) known += (known.empty() ? "" : ", ") + entry.first;
  std::string folders;
  for (const auto& folder : searched_) folders += (folders.empty() ? "" : ", ") + folder.string();
  throw InputError(fmt::format(
      "unknown plugin '{}'; loaded plugins: {}; searched: {} (add a folder with "
      "PDEODE_PLUGIN_PATH or pde.plugin_path)",
      name, known.empty() ? "none" : known, folders.empty() ? "nothing" : folders));
}

const PdePlugin& PluginRegistry::Get(const std::string& name) const {
  return Find(name)->plugin();
}

PdeModelPtr PluginRegistry::CreateModel(const std::string& name,
                                        const std::map<std::string, RawParameter>& raw,
                                        const std::string& key_path) const {
  auto loaded = Find(name);
  const ParameterSet parameters = ValidateParameters(loaded->plugin().Schema(), raw, name, key_path);
  HostServices services{GetLogger("pdeode.plugin." + name)};
  std::unique_ptr<PdeModel> model;
  try {
    const PluginCallTimer timer(name, "CreateModel");
    model = loaded->plugin().CreateModel(parameters, services);
  } catch (const PluginError& error) {  // e.g. a parameter read that the schema does not declare
    throw PluginError(fmt::format("plugin '{}' ({}) failed to create a model: {}", name, loaded->file().string(),
                                  error.what()));
  } catch (const Error&) {
    throw;  // already a user-facing message
  } catch (const std::exception& error) {
    throw PluginError(fmt::format("plugin '{}' ({}) failed to create a model: {}", name,
                                  loaded->file().string(), error.what()));
  } catch (...) {
    throw PluginError(fmt::format("plugin '{}' ({}) failed to create a model: it threw a non-standard exception",
                                  name, loaded->file().string()));
  }
  if (!model) {
    throw PluginError(fmt::format("plugin '{}' ({}): CreateModel returned no model", name,
                                  loaded->file().string()));
  }
  // Every result the model hands over is checked from here on (plugin/checked_model.h); the
  // inner pointer holds the library, the guard itself is host code.
  PdeModelPtr inner(model.release(), LibraryHoldingDeleter{std::move(loaded)});
  return PdeModelPtr(new CheckedModel(std::move(inner), name), LibraryHoldingDeleter{});
}

}  // namespace pdeode
