#pragma once
// Shared helpers of the synthesis tests: plugin loading, running a design from scenario text,
// independent dense references (Kronecker-form Sylvester solves), eigenvalue comparison.

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "pdeode/core/logging.h"
#include "pdeode/plugin/registry.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/synthesis/sylvester_design.h"
#include "tests/numerics/test_util.h"

namespace pdeode::synthesis::testing {

/// The built-in plugins (diffusion, damped_wave, transport) and the test plugin synth_linear.
inline PluginRegistry& Registry() {
  static PluginRegistry* registry = [] {
    auto* r = new PluginRegistry(nullptr);
    r->ScanFolder(PDEODE_TEST_PLUGIN_DIR);
    r->ScanFolder(SYNTH_PLUGIN_DIR);
    return r;
  }();
  return *registry;
}

/// A scenario, its model and its DesignPde, kept alive together.
struct Cascade {
  Scenario scenario;
  PdeModelPtr model;
  std::unique_ptr<DesignPde> pde;
};

/// Loads `yaml` (a complete scenario), creates the model and the DesignPde. `resolution` > 0
/// overrides pde.resolution.
inline Cascade Prepare(const std::string& yaml, int resolution = 0) {
  Cascade setup{LoadScenarioText(yaml, "synthesis_test.yaml"), PdeModelPtr{}, nullptr};
  setup.model = Registry().CreateModel(setup.scenario.pde.plugin, setup.scenario.pde.parameters,
                                       "pde.parameters");
  setup.pde = std::make_unique<DesignPde>(
      *setup.model, setup.scenario.pde.role,
      resolution > 0 ? resolution : setup.scenario.pde.resolution);
  return setup;
}

inline SylvesterDesign Design(const Cascade& setup) {
  const CascadeProblem problem = BindProblem(setup.scenario.plant, setup.scenario.design, setup.pde->inputs(),
                                             setup.pde->outputs(), setup.scenario.pde.role);
  return DesignSylvester(problem, *setup.pde, GetLogger("pdeode.synthesis_test"));
}

inline SylvesterDesign RunDesign(const std::string& yaml, int resolution = 0) {
  return Design(Prepare(yaml, resolution));
}

// The dense Kronecker-form Sylvester references are shared with the numerics tests:
//   E Π = Π A + Q (Π: n × N) and Π E = A Π + Q (Π: N × n).
using numerics::testing::Kron;
inline Eigen::MatrixXd DenseActuatorSylvester(const Eigen::MatrixXd& e, const Eigen::MatrixXd& a,
                                              const Eigen::MatrixXd& q) {
  return numerics::testing::KroneckerActuator(e, a, q);
}
inline Eigen::MatrixXd DenseSensorSylvester(const Eigen::MatrixXd& e, const Eigen::MatrixXd& a,
                                            const Eigen::MatrixXd& q) {
  return numerics::testing::KroneckerSensor(e, a, q);
}

inline Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXd& m) {
  Eigen::EigenSolver<Eigen::MatrixXd> solver(m, false);
  return solver.eigenvalues();
}

inline std::vector<std::complex<double>> Sorted(const Eigen::VectorXcd& v) {
  std::vector<std::complex<double>> out(v.data(), v.data() + v.size());
  std::sort(out.begin(), out.end(), [](auto a, auto b) {
    if (std::abs(a.real() - b.real()) > 1e-9) return a.real() < b.real();
    return a.imag() < b.imag();
  });
  return out;
}

/// Largest distance between `actual` and `expected` after matching each expected value to its
/// nearest unused actual value (greedy; fine for well separated sets).
inline double SetDistance(const Eigen::VectorXcd& actual, const Eigen::VectorXcd& expected) {
  if (actual.size() != expected.size()) return INFINITY;
  std::vector<bool> used(static_cast<std::size_t>(actual.size()), false);
  double worst = 0;
  for (Eigen::Index i = 0; i < expected.size(); ++i) {
    double best = INFINITY;
    Eigen::Index best_j = -1;
    for (Eigen::Index j = 0; j < actual.size(); ++j) {
      if (used[static_cast<std::size_t>(j)]) continue;
      const double d = std::abs(actual(j) - expected(i));
      if (d < best) {
        best = d;
        best_j = j;
      }
    }
    used[static_cast<std::size_t>(best_j)] = true;
    worst = std::max(worst, best);
  }
  return worst;
}

inline Eigen::VectorXcd Values(std::initializer_list<std::complex<double>> list) {
  Eigen::VectorXcd v(static_cast<Eigen::Index>(list.size()));
  Eigen::Index i = 0;
  for (auto z : list) v(i++) = z;
  return v;
}

inline Eigen::VectorXcd Concat(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  Eigen::VectorXcd out(a.size() + b.size());
  out << a, b;
  return out;
}

/// K_z recomputed with the discrete moved modes scaled like the exact ones: V s with
/// C_h V s = Cφ (least squares over the outputs), U / s, so that ζ = (U/s)ᵀ z is the coordinate
/// the augmented plant (built from the exact Cφ, ⟨B, ψ⟩) expects. Actuator designs only.
inline Eigen::MatrixXd CorrectedModeShare(const DesignPde& pde, const SylvesterDesign& design) {
  Eigen::MatrixXd k_z = design.K * design.Pi_h;
  const Eigen::Index k = pde.mode_right().cols();
  if (k == 0) return k_z;
  const Eigen::MatrixXd c_h = Eigen::MatrixXd(pde.discrete().C);
  Eigen::MatrixXd left = pde.mode_left();
  for (Eigen::Index j = 0; j < k; ++j) {
    const Eigen::VectorXd c_v = c_h * pde.mode_right().col(j);
    const Eigen::VectorXd c_phi = pde.moved_modes()[static_cast<std::size_t>(j)].output_coupling;
    const double s = c_v.dot(c_phi) / c_v.squaredNorm();
    left.col(j) /= s;
  }
  const Eigen::MatrixXd t1 = design.split.t_inv.topRows(design.split.n1);
  return k_z + design.K * t1.rightCols(k) * left.transpose();
}

/// Observed order from errors at resolutions doubling each step: log2(e_k / e_{k+1}).
inline std::vector<double> Orders(const std::vector<double>& errors) {
  std::vector<double> orders;
  for (std::size_t k = 0; k + 1 < errors.size(); ++k) orders.push_back(std::log2(errors[k] / errors[k + 1]));
  return orders;
}

/// Least-squares slope of −log e against log N.
inline double FittedOrder(const std::vector<int>& resolutions, const std::vector<double>& errors) {
  const std::size_t n = errors.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = std::log(static_cast<double>(resolutions[k])), y = -std::log(errors[k]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/// Expects `call` to throw `Exception` with every one of `fragments` in its message; returns it.
template <typename Exception, typename Call>
std::string ExpectThrowWith(Call&& call, const std::vector<std::string>& fragments) {
  try {
    call();
  } catch (const Exception& error) {
    const std::string message = error.what();
    for (const auto& fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "message lacks '" << fragment << "': " << message;
    }
    return message;
  } catch (const std::exception& other) {
    ADD_FAILURE() << "threw the wrong type: " << other.what();
    return other.what();
  }
  ADD_FAILURE() << "did not throw";
  return {};
}

/// A scenario of the synth_linear test plugin (variant `variant`) with `plant` and `design` sections.
inline std::string Linear(const std::string& variant, const std::string& role, const std::string& plant,
                          const std::string& design) {
  return "plant:\n" + plant + "pde:\n  plugin: synth_linear\n  role: " + role +
         "\n  parameters:\n    variant: " + variant + "\ndesign:\n  method: sylvester\n" + design;
}

}  // namespace pdeode::synthesis::testing
