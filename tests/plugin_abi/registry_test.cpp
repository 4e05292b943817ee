// Loading real and deliberately broken plugins through the registry: each failure has its own
// message naming the file; foreign files are skipped; models keep their library alive.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "pdeode/core/error.h"
#include "pdeode/plugin/registry.h"

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

namespace pdeode {
namespace {

const fs::path kPluginDir = ABI_PLUGIN_DIR;

fs::path PluginFile(const std::string& name) { return kPluginDir / (name + ".so"); }

/// A fresh empty folder under the system temp dir, removed at scope exit.
class TempFolder {
 public:
  explicit TempFolder(const std::string& tag) {
    path_ = fs::temp_directory_path() /
            ("pdeode-test-" + tag + "-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "-" + std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempFolder() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// A registry whose log goes to a string, so tests can read what it reported.
struct CapturingRegistry {
  std::ostringstream log;
  std::shared_ptr<spdlog::logger> logger;
  std::unique_ptr<PluginRegistry> registry;
  CapturingRegistry() {
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(log);
    logger = std::make_shared<spdlog::logger>("test.plugins", sink);
    logger->set_level(spdlog::level::debug);
    registry = std::make_unique<PluginRegistry>(logger);
  }
};

std::string LoadError(const fs::path& file) {
  CapturingRegistry capture;
  try {
    capture.registry->LoadFile(file);
  } catch (const PluginError& error) {
    return error.what();
  }
  ADD_FAILURE() << "loading " << file << " did not fail";
  return "";
}

TEST(PluginRegistry, LoadsAGoodPluginAndCreatesModels) {
  CapturingRegistry capture;
  EXPECT_EQ(capture.registry->LoadFile(PluginFile("abi_good")), "abi_good");
  const auto listing = capture.registry->List();
  ASSERT_EQ(listing.size(), 1u);
  EXPECT_EQ(listing[0].version, "2.1.0");
  EXPECT_EQ(listing[0].file.filename(), "abi_good.so");
  auto model = capture.registry->CreateModel("abi_good", {{"rate", {"2", ""}}}, "pde.parameters");
  // G(s) = 1/(s + k) with k = 2, at s = 1.
  EXPECT_NEAR(std::abs(model->TransferFunction(1.0)(0, 0) - 1.0 / 3.0), 0.0, 1e-15);
}

TEST(PluginRegistry, RefusesWrongAbiVersionBeforeCallingTheFactory) {
  // The factory of this plugin aborts: reaching it would kill the test.
  EXPECT_THAT(LoadError(PluginFile("abi_wrong_version")),
              AllOf(HasSubstr(PluginFile("abi_wrong_version").string()),
                    HasSubstr("plugin ABI version 999 does not match")));
}

TEST(PluginRegistry, RefusesMissingFactory) {
  EXPECT_THAT(LoadError(PluginFile("abi_missing_factory")),
              AllOf(HasSubstr(PluginFile("abi_missing_factory").string()),
                    HasSubstr("exports no factory symbol 'pdeode_create_plugin'")));
}

TEST(PluginRegistry, ReportsAThrowingFactory) {
  EXPECT_THAT(LoadError(PluginFile("abi_throwing_factory")),
              AllOf(HasSubstr(PluginFile("abi_throwing_factory").string()),
                    HasSubstr("factory of plugin 'abi_throwing_factory' threw: cannot find my "
                              "data table")));
}

TEST(PluginRegistry, RefusesASharedLibraryThatIsNoPlugin) {
  EXPECT_THAT(LoadError(PluginFile("abi_not_a_plugin")),
              AllOf(HasSubstr(PluginFile("abi_not_a_plugin").string()),
                    HasSubstr("shared library is not a pdeode plugin")));
}

TEST(PluginRegistry, RefusesAFileThatIsNoLibrary) {
  TempFolder folder("nolib");
  const fs::path fake = folder.path() / "fake.so";
  std::ofstream(fake) << "this is text, not ELF\n";
  EXPECT_THAT(LoadError(fake),
              AllOf(HasSubstr(fake.string()), HasSubstr("not a loadable shared library")));
}

TEST(PluginRegistry, ScanSkipsForeignFilesAndKeepsGoodPlugins) {
  TempFolder folder("scan");
  std::ofstream(folder.path() / "README.txt") << "notes\n";
  std::ofstream(folder.path() / "junk.so") << "not a library\n";
  fs::copy_file(PluginFile("abi_not_a_plugin"), folder.path() / "libforeign.so");
  fs::copy_file(PluginFile("abi_good"), folder.path() / "abi_good.so");
  CapturingRegistry capture;
  capture.registry->ScanFolder(folder.path());
  EXPECT_TRUE(capture.registry->Has("abi_good"));
  EXPECT_EQ(capture.registry->List().size(), 1u);
  EXPECT_THAT(capture.log.str(), AllOf(HasSubstr("junk.so: not a loadable shared library"),
                                       HasSubstr("libforeign.so: shared library is not a pdeode plugin"),
                                       HasSubstr("README.txt: not a shared library name")));
}

TEST(PluginRegistry, ATruncatedPluginIsSkippedInsteadOfCrashingTheProcess) {
  // dlopen of a half-copied library maps segments past its end: the first touch is SIGBUS.
  TempFolder folder("truncated");
  const fs::path copy = folder.path() / "abi_good.so";
  fs::copy_file(PluginFile("abi_good"), copy);
  fs::resize_file(copy, fs::file_size(copy) / 2);
  CapturingRegistry capture;
  capture.registry->ScanFolder(folder.path());
  EXPECT_FALSE(capture.registry->Has("abi_good"));
  EXPECT_THAT(capture.log.str(), HasSubstr("truncated"));
  EXPECT_THAT(LoadError(copy), AllOf(HasSubstr(copy.string()), HasSubstr("truncated")));
}

TEST(PluginRegistry, ScanOfTheBrokenPluginFolderWarnsButDoesNotThrow) {
  CapturingRegistry capture;
  EXPECT_NO_THROW(capture.registry->ScanFolder(kPluginDir));
  EXPECT_TRUE(capture.registry->Has("abi_good"));
  EXPECT_FALSE(capture.registry->Has("abi_wrong_version"));
  EXPECT_THAT(capture.log.str(), HasSubstr("plugin ABI version 999"));
}

// ---- hostile plugin code (hostile_plugin.cpp): refused by name, never an abort of the host ------

const fs::path kHostileDir = HOSTILE_PLUGIN_DIR;

fs::path HostileFile(int kind) { return kHostileDir / ("abi_hostile_" + std::to_string(kind) + ".so"); }

TEST(HostilePlugin, ADuplicateParameterIsRefusedByNameAndSkippedWhenScanning) {
  EXPECT_THAT(LoadError(HostileFile(1)),
              AllOf(HasSubstr("plugin 'abi_hostile_1'"), HasSubstr("declares parameter 'rate' twice")));
  CapturingRegistry capture;
  EXPECT_NO_THROW(capture.registry->ScanFolder(kHostileDir));
  EXPECT_NO_THROW(capture.registry->ScanFolder(kPluginDir));
  EXPECT_FALSE(capture.registry->Has("abi_hostile_1"));
  EXPECT_TRUE(capture.registry->Has("abi_hostile_2"));
  EXPECT_TRUE(capture.registry->Has("abi_good"));  // one broken plugin does not stop the others
  EXPECT_THAT(capture.log.str(), HasSubstr("declares parameter 'rate' twice"));
}

TEST(HostilePlugin, NonStandardExceptionsAndUndeclaredParametersArePluginErrors) {
  CapturingRegistry capture;
  capture.registry->ScanFolder(kHostileDir);
  const auto create_error = [&](const std::string& name) -> std::string {
    try {
      capture.registry->CreateModel(name, {}, "pde.parameters");
    } catch (const PluginError& error) {
      return error.what();
    }
    ADD_FAILURE() << name << ": CreateModel did not fail";
    return "";
  };
  EXPECT_THAT(create_error("abi_hostile_2"), AllOf(HasSubstr("plugin 'abi_hostile_2'"), HasSubstr("non-standard exception")));
  EXPECT_THAT(create_error("abi_hostile_3"),
              AllOf(HasSubstr("plugin 'abi_hostile_3'"), HasSubstr("parameter 'undeclared' is read but not declared")));
  const PdeModelPtr model = capture.registry->CreateModel("abi_hostile_4", {}, "pde.parameters");
  try {
    model->TransferFunction(Complex(0.0, 1.0));
    ADD_FAILURE() << "TransferFunction did not fail";
  } catch (const PluginError& error) {
    EXPECT_THAT(std::string(error.what()), AllOf(HasSubstr("plugin 'abi_hostile_4'"), HasSubstr("non-standard exception")));
  }
}

TEST(PluginRegistry, SameNameTwiceIsReportedWithBothFiles) {
  TempFolder first("dup1");
  TempFolder second("dup2");
  fs::copy_file(PluginFile("abi_good"), first.path() / "abi_good.so");
  fs::copy_file(PluginFile("abi_good"), second.path() / "lag_copy.so");
  CapturingRegistry capture;
  capture.registry->ScanFolder(first.path());
  capture.registry->ScanFolder(second.path());
  EXPECT_THAT(capture.log.str(),
              AllOf(HasSubstr("plugin 'abi_good' found twice"),
                    HasSubstr((first.path() / "abi_good.so").string()),
                    HasSubstr((second.path() / "lag_copy.so").string())));
  EXPECT_EQ(capture.registry->List().front().file, fs::absolute(first.path() / "abi_good.so"));
}

TEST(PluginRegistry, ModelOutlivesTheRegistry) {
  PdeModelPtr model;
  {
    CapturingRegistry capture;
    capture.registry->LoadFile(PluginFile("abi_good"));
    model = capture.registry->CreateModel("abi_good", {}, "pde.parameters");
  }  // registry and logger gone; the model still holds the library
  EXPECT_NEAR(std::abs(model->TransferFunction(0.0)(0, 0) - 1.0), 0.0, 1e-15);
  EXPECT_EQ(model->Info().description, "first-order lag");
  model.reset();  // unloads the library now, after the model's code ran its destructor
}

TEST(PluginRegistry, ParametersAreValidatedStrictly) {
  CapturingRegistry capture;
  capture.registry->LoadFile(PluginFile("abi_good"));
  const auto error_of = [&](const std::string& key, const std::string& value) -> std::string {
    try {
      capture.registry->CreateModel("abi_good", {{key, {value, "s.yaml:4:9"}}}, "pde.parameters");
    } catch (const InputError& error) {
      return error.what();
    }
    return "no error";
  };
  EXPECT_THAT(error_of("rat", "1"),
              AllOf(HasSubstr("s.yaml:4:9"), HasSubstr("pde.parameters.rat"),
                    HasSubstr("plugin 'abi_good'"),
                    HasSubstr("unknown parameter (did you mean 'rate'?); accepted: rate")));
  EXPECT_THAT(error_of("rate", "fast"),
              AllOf(HasSubstr("pde.parameters.rate"), HasSubstr("expected a real number, got 'fast'")));
  EXPECT_THAT(error_of("rate", "-1"),
              AllOf(HasSubstr("pde.parameters.rate"), HasSubstr("out of range; expected (0, 100]")));
  EXPECT_THAT(error_of("rate", "nan"), HasSubstr("expected a finite number"));
}

TEST(PluginRegistry, UnknownPluginNameListsWhatIsKnown) {
  CapturingRegistry capture;
  capture.registry->ScanFolder(kPluginDir);
  try {
    capture.registry->Get("difusion");
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_THAT(std::string(error.what()),
                AllOf(HasSubstr("unknown plugin 'difusion'"), HasSubstr("abi_good"),
                      HasSubstr(kPluginDir.string())));
  }
}

}  // namespace
}  // namespace pdeode
