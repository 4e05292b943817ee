// Benchmark: the discrete Sylvester solve E1 Π = Π A_h + F1 C_h (DESIGN §4 step 5) for the
// diffusion plugin (Example 5.1's rod, with E1 of Example 5.1) at N = 10^3 ... 10^5.
// Prints the time per N and the exponent of a least-squares fit time ~ N^p (expected p ≈ 1:
// one sparse banded LU per eigenvalue of E1).
//
//   build/release/bench/bench_discrete_sylvester [max_N]

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "pdeode/numerics/discrete_sylvester.h"
#include "pdeode/plugin/registry.h"

int main(int argc, char** argv) {
  const int max_n = argc > 1 ? std::atoi(argv[1]) : 100000;
  pdeode::PluginRegistry registry(nullptr);
  registry.ScanFolder(PDEODE_BENCH_PLUGIN_DIR);
  // Krstic's rod (stable, Dirichlet input) so that A_h has no eigenvalue at σ(E1) = {±i, 0}.
  const auto model = registry.CreateModel(
      "diffusion", {{"input_type", {"value", ""}}}, "bench");
  Eigen::MatrixXd e1(3, 3);
  e1 << 0, 1, 0, -1, 0, 1, 0, 0, 0;
  Eigen::MatrixXd f1(3, 1);
  f1 << 0, 1, 0;
  std::printf("%10s %12s %12s %14s\n", "N", "seconds", "residual", "factorizations");
  std::vector<double> log_n, log_t;
  for (int n = 1000; n <= max_n; n *= 10) {
    for (int sub : {1, 3}) {
      const int resolution = n * sub;
      if (resolution > max_n) break;
      const auto system = model->Discretize(resolution);
      double best = 1e300;
      pdeode::numerics::DiscreteSylvesterSolution solution;
      for (int repeat = 0; repeat < 3; ++repeat) {
        const auto start = std::chrono::steady_clock::now();
        solution = pdeode::numerics::SolveDiscreteSylvesterActuator(e1, system.A, f1, system.C);
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      }
      std::printf("%10d %12.5f %12.2e %14d\n", resolution, best, solution.relative_residual,
                  solution.factorizations);
      log_n.push_back(std::log(resolution));
      log_t.push_back(std::log(best));
    }
  }
  const double count = static_cast<double>(log_n.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < log_n.size(); ++i) {
    sx += log_n[i];
    sy += log_t[i];
    sxx += log_n[i] * log_n[i];
    sxy += log_n[i] * log_t[i];
  }
  const double exponent = (count * sxy - sx * sy) / (count * sxx - sx * sx);
  std::printf("fitted exponent: time ~ N^%.2f\n", exponent);
  return 0;
}
