#include "pdeode/batch/run_executor.h"

#include <fmt/format.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>
#include <sstream>

#include "pdeode/storage/run_file.h"
#include "pdeode/core/error.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/simulation/run.h"

namespace pdeode::batch {

namespace {

std::string ReadText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string ScenarioTextOf(const RunTask& task) {
  return task.scenario_text.empty() ? ReadText(task.scenario_file) : task.scenario_text;
}

Scenario ScenarioOf(const RunTask& task) {
  if (task.scenario_text.empty()) return LoadScenario(task.scenario_file, task.overrides);
  return LoadScenarioText(task.scenario_text, task.scenario_file.string(), task.overrides);
}

/// The run's messages go to its own log file, not to the terminal the batch reports progress on.
std::shared_ptr<spdlog::logger> RunLogger(const RunTask& task) {
  auto sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(task.log.string(), /*truncate=*/true);
  // Not registered: runs in one process follow each other, and names would collide.
  auto logger = std::make_shared<spdlog::logger>("pdeode.run", std::move(sink));
  logger->set_pattern("[%n] %l: %v");
  logger->set_level(spdlog::get_level());
  return logger;
}

void RemoveIfEmpty(const std::filesystem::path& file) {
  std::error_code ignored;
  if (std::filesystem::file_size(file, ignored) == 0) std::filesystem::remove(file, ignored);
}

}  // namespace

std::string FinishFailedRun(const RunTask& task, const std::string& message) {
  const RunRecord record = ReadRunRecord(task.output);
  switch (record.state) {
    case RunRecord::State::kComplete:
      return "";
    case RunRecord::State::kFailed:
      return record.message;  // RunScenario's own, more precise
    case RunRecord::State::kRunning:
      MarkFailed(task.output, message);
      return message;
    case RunRecord::State::kMissing:
    case RunRecord::State::kUnreadable:
      break;
  }
  WriteFailureRecord(task.output, ScenarioTextOf(task), task.scenario_file.string(), task.overrides, message);
  return message;
}

RunOutcome ExecuteRun(const RunTask& task, PluginRegistry& registry) {
  const auto start = std::chrono::steady_clock::now();
  RunOutcome outcome;
  std::error_code ignored;
  // An old file of this run (failed, stale) must not stand in for this attempt's result.
  std::filesystem::remove(task.output, ignored);
  std::string message;
  {
    std::shared_ptr<spdlog::logger> logger;
    try {
      logger = RunLogger(task);
    } catch (const std::exception& error) {  // spdlog's: the log's folder is not writable, say
      message = fmt::format("{}: the run's log cannot be written ({})", task.log.string(), error.what());
    }
    if (logger) {
      try {
        const Scenario scenario = ScenarioOf(task);
        simulation::RunOptions options;
        options.output = task.output;
        options.force = true;
        options.strict = task.strict;
        options.overrides = task.overrides;
        simulation::RunScenario(scenario, registry, options, logger);
        outcome.complete = true;
      } catch (const Error& error) {
        message = error.what();
      } catch (const std::exception& error) {
        // Not a user error, but one run's bug must not end the other runs of the batch.
        message = fmt::format("unexpected failure: {}", error.what());
      }
      if (!outcome.complete) logger->error("{}", message);
      logger->flush();
    }
  }
  if (!outcome.complete) {
    try {
      outcome.message = FinishFailedRun(task, message);
    } catch (const Error& error) {
      outcome.message = fmt::format("{} (and the failure could not be recorded: {})", message, error.what());
    }
  }
  RemoveIfEmpty(task.log);
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace pdeode::batch
