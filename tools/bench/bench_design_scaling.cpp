// Benchmark: how the design step (model, discretisation, Sylvester solve, verification spectrum)
// scales with the resolution for Example 5.1 (heat rod, one moved mode) and Example 5.2 (damped
// string, twice the states per node). Per N: min / median / max wall time of 3 designs, and the
// median as a ratio to N = 4000 measured in the same run, scaled by N / 4000 (1 = linear in N).
// A sparse factorization whose ordering fills in, or a matrix edited entry by entry, shows as a
// ratio growing with N.
//
//   build/release/bench/bench_design_scaling

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "pdeode/core/logging.h"
#include "pdeode/plugin/registry.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/simulation/run.h"

namespace {

struct Timing {
  double min{0}, median{0}, max{0};
};

Timing Measure(const std::string& scenario_file, long n, pdeode::PluginRegistry& registry) {
  using namespace pdeode;
  const Scenario scenario = LoadScenario(scenario_file, {"pde.resolution=" + std::to_string(n)});
  std::vector<double> seconds;
  for (int repeat = 0; repeat < 3; ++repeat) {
    const auto start = std::chrono::steady_clock::now();
    const auto prepared = simulation::PrepareDesign(scenario, registry, GetLogger("pdeode.bench"));
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(seconds.begin(), seconds.end());
  return {seconds.front(), seconds[1], seconds.back()};
}

}  // namespace

int main() {
  pdeode::PluginRegistry registry(nullptr);
  registry.ScanFolder(PDEODE_BENCH_PLUGIN_DIR);
  pdeode::SetLogLevel("warn");
  const long reference_n = 4000;
  for (const char* name : {"natarajan_ex51.yaml", "natarajan_ex52.yaml"}) {
    const std::string file = std::string(PDEODE_SOURCE_DIR) + "/scenarios/" + name;
    const Timing reference = Measure(file, reference_n, registry);
    std::printf("%s: design wall time [s], ratios to N = %ld scaled by N / %ld\n", name, reference_n, reference_n);
    std::printf("%8s %10s %10s %10s %8s\n", "N", "min", "median", "max", "ratio");
    for (const long n : {1000L, 4000L, 16000L, 64000L}) {
      const Timing t = n == reference_n ? reference : Measure(file, n, registry);
      const double scale = static_cast<double>(n) / static_cast<double>(reference_n);
      std::printf("%8ld %10.4f %10.4f %10.4f %8.2f\n", n, t.min, t.median, t.max, t.median / (scale * reference.median));
    }
  }
  return 0;
}
