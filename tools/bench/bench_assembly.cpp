// Benchmark: the closed-loop assembly and the verification spectrum of Example 5.1 (Theorem 3.7
// output feedback through the heat rod) at N = 10³, 10⁴ and 10⁵, the reference being N = 10⁴
// measured in the same run. Prints, per N: states and nonzeros of A_cl, the assembly's wall time
// (best of 3) and the memory of the assembled matrix (values, row indices, column starts), the design (with its verification) wall time, and every figure
// as a ratio to the reference scaled by N / N_ref: ratios near 1 mean linear in N.
//
//   build/release/bench/bench_assembly

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "pdeode/core/logging.h"
#include "pdeode/plugin/registry.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/simulation/run.h"

namespace {

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct Figures {
  long n{0};
  long states{0}, nonzeros{0};
  double assembly{0}, memory{0}, design{0};
};

Figures Measure(long n, pdeode::PluginRegistry& registry) {
  using namespace pdeode;
  const Scenario scenario = LoadScenario(std::string(PDEODE_SOURCE_DIR) + "/scenarios/natarajan_ex51.yaml",
                                         {"pde.resolution=" + std::to_string(n)});
  Figures figures;
  figures.n = n;
  const auto start = std::chrono::steady_clock::now();
  const auto prepared = simulation::PrepareDesign(scenario, registry, GetLogger("pdeode.bench"));
  figures.design = Seconds(start);
  figures.assembly = 1e300;
  for (int repeat = 0; repeat < 3; ++repeat) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto loop = simulation::AssembleScenarioLoop(scenario, prepared, registry);
    figures.assembly = std::min(figures.assembly, Seconds(t0));
    figures.memory = (static_cast<double>(loop.A.nonZeros()) * (sizeof(double) + sizeof(int)) +
                      static_cast<double>(loop.A.cols() + 1) * sizeof(int)) / (1024.0 * 1024.0);
    figures.states = static_cast<long>(loop.A.rows());
    figures.nonzeros = static_cast<long>(loop.A.nonZeros());
  }
  return figures;
}

}  // namespace

int main() {
  pdeode::PluginRegistry registry(nullptr);
  registry.ScanFolder(PDEODE_BENCH_PLUGIN_DIR);
  const Figures reference = Measure(10000, registry);
  std::printf("Example 5.1 closed loop, Theorem 3.7 output feedback; ratios are to N = %ld scaled by N / %ld\n",
              reference.n, reference.n);
  std::printf("%8s %8s %9s %12s %8s %12s %8s %10s %8s\n", "N", "states", "nnz", "assembly[s]", "ratio",
              "memory[MiB]", "ratio", "design[s]", "ratio");
  for (const long n : {1000L, 10000L, 100000L}) {
    const Figures f = n == reference.n ? reference : Measure(n, registry);
    const double scale = static_cast<double>(n) / static_cast<double>(reference.n);
    std::printf("%8ld %8ld %9ld %12.4f %8.2f %12.1f %8.2f %10.3f %8.2f\n", n, f.states, f.nonzeros, f.assembly,
                f.assembly / (scale * reference.assembly), f.memory,
                reference.memory > 0 ? f.memory / (scale * reference.memory) : 0.0, f.design,
                f.design / (scale * reference.design));
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("peak resident memory of the whole benchmark: %.1f MiB\n", usage.ru_maxrss / 1024.0);
  return 0;
}
