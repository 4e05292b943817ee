// Benchmark: Example 5.1's closed loop (output feedback through the heat rod) at N = 400,
// t ∈ [0, t_end], rtol 1e-8: wall time of the integration alone and of the whole run (design +
// HDF5), CVODE steps, RHS and Jacobian evaluations, factorizations, and the peak resident memory.
// Memory must not grow with the horizon (the trajectory is streamed): compare
//
//   build/release/bench/bench_closed_loop 20
//   build/release/bench/bench_closed_loop 200
//
// (tools/bench/run_benchmarks.sh runs both).

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "pdeode/core/logging.h"
#include "pdeode/plugin/registry.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/simulation/integrator.h"
#include "pdeode/simulation/run.h"

namespace {
double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

int main(int argc, char** argv) {
  using namespace pdeode;
  const std::string t_end = argc > 1 ? argv[1] : "20";
  const std::vector<std::string> overrides = {"pde.resolution=400", "simulation.t_end=" + t_end,
                                              "simulation.rtol=1e-8"};
  const Scenario scenario =
      LoadScenario(std::string(PDEODE_SOURCE_DIR) + "/scenarios/natarajan_ex51.yaml", overrides);
  PluginRegistry registry(nullptr);
  registry.ScanFolder(PDEODE_BENCH_PLUGIN_DIR);

  // Integration alone: assemble once, integrate to t_end without output.
  const auto prepared = simulation::PrepareDesign(scenario, registry, GetLogger("pdeode.bench"));
  const auto loop = simulation::AssembleScenarioLoop(scenario, prepared, registry);
  simulation::IntegratorOptions options;
  options.rtol = scenario.simulation.rtol;
  options.atol = scenario.simulation.atol;
  double best = 1e300;
  simulation::IntegratorStats stats;
  for (int repeat = 0; repeat < 5; ++repeat) {
    const auto start = std::chrono::steady_clock::now();
    simulation::LinearOdeIntegrator integrator(loop.A, loop.B_ex, {}, loop.x0, 0.0, options);
    integrator.AdvanceTo(std::stod(t_end));
    best = std::min(best, Seconds(start));
    stats = integrator.Stats();
  }
  std::printf("Example 5.1 closed loop: %ld states, %ld nonzeros, t_end = %s, rtol = %g\n",
              static_cast<long>(loop.A.rows()), static_cast<long>(loop.A.nonZeros()), t_end.c_str(),
              options.rtol);
  std::printf("  integration only (best of 5): %.4f s\n", best);
  std::printf("  steps %ld, RHS %ld, Jacobian evaluations %ld, factorizations %ld, error-test failures %ld\n",
              stats.steps, stats.rhs_evaluations, stats.jacobian_evaluations, stats.linear_setups,
              stats.error_test_failures);

  // The whole run, with the HDF5 stream (dt_output from the scenario).
  const auto file = std::filesystem::temp_directory_path() / ("pdeode-bench-" + t_end + ".h5");
  simulation::RunOptions run;
  run.output = file;
  run.force = true;
  const auto start = std::chrono::steady_clock::now();
  const auto result = simulation::RunScenario(scenario, registry, run, GetLogger("pdeode.bench"));
  std::printf("  full run (design + simulation + HDF5, %ld output rows): %.4f s\n", result.output_rows,
              Seconds(start));
  std::filesystem::remove(file);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("  peak resident memory: %.1f MiB\n", usage.ru_maxrss / 1024.0);
  return 0;
}
