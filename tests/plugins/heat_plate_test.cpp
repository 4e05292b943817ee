// Tests of the heat_plate model against closed forms that do not use its series: the insulated
// plate with whole-edge input and output is a rod (G = 1/(μ sinh μL_x)); Robin wavenumbers solve
// their transcendental equations; Dirichlet eigenvalues are π²(j² + k²); the discrete view is
// symmetric in its Gram matrix, eliminates Dirichlet nodes and converges at order 2 with the
// segment ends off the grid; and parameters the plate cannot support are refused by name.
// (The series itself is checked against an independent double eigenfunction series in
// tests/python/test_heat_plate.py.)
#include <gtest/gtest.h>

#include <Eigen/SparseLU>

#include <cmath>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/pde/contract.h"
#include "plugins/heat_plate/heat_plate_model.h"

namespace pdeode::plugins::heat_plate {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Kind = EdgeCondition::Kind;

ParameterSet Parameters(const std::map<std::string, std::string>& values) {
  std::map<std::string, RawParameter> raw;
  for (const auto& [key, text] : values) raw[key] = RawParameter{text, "test"};
  return ValidateParameters(HeatPlateSchema(), raw, "heat_plate", "pde.parameters");
}

HeatPlateModel Model(const std::map<std::string, std::string>& values) {
  return HeatPlateModel(ConfigFromParameters(Parameters(values)));
}

Complex DiscreteTransfer(const DiscreteSystem& system, Complex s) {
  using ComplexSparse = Eigen::SparseMatrix<Complex>;
  ComplexSparse shifted = -system.A.cast<Complex>();
  ComplexSparse identity(system.A.rows(), system.A.cols());
  identity.setIdentity();
  shifted += s * identity;
  Eigen::SparseLU<ComplexSparse> lu(shifted);
  EXPECT_EQ(lu.info(), Eigen::Success);
  const Eigen::VectorXcd x = lu.solve(Eigen::VectorXcd(Eigen::MatrixXd(system.B).cast<Complex>().col(0)));
  return (system.C.cast<Complex>() * x)(0) + Complex(Eigen::MatrixXd(system.D)(0, 0));
}

TEST(HeatPlateClosedForm, InsulatedPlateWithWholeEdgesIsTheRod) {
  // z does not depend on y: z_t = a z_xx + r z, z_x(0) = 0, z_x(L) = u, y = z(0), so
  // G = 1/(μ sinh μL) with μ² = (s − r)/a, whatever L_y is.
  const double length = 1.3, a = 0.8, r = -0.4;
  const HeatPlateModel plate = Model({{"length_x", "1.3"}, {"length_y", "0.7"}, {"diffusivity", "0.8"},
                                      {"reaction", "-0.4"}});
  for (const Complex s : {Complex(0, 1), Complex(0, -1), Complex(2, 0), Complex(-3, 0.5), Complex(0.5, 20),
                          Complex(-50, 1)}) {
    const Complex mu = std::sqrt((s - r) / a);
    const Complex rod = 1.0 / (mu * std::sinh(mu * length));
    EXPECT_LT(std::abs(plate.TransferFunction(s)(0, 0) - rod), 1e-13 * std::max(1.0, std::abs(rod))) << s;
  }
  // Example 5.1's rod: residue 1 of G at the eigenvalue 0, φ = 1, ψ = 1/(L_x L_y).
  const HeatPlateModel rod = Model({{"length_y", "0.5"}});
  const auto modes = rod.UnstableModes();
  ASSERT_EQ(modes.size(), 1u);
  EXPECT_EQ(modes[0].eigenvalue, 0.0);
  EXPECT_DOUBLE_EQ(modes[0].output_coupling(0), 1.0);
  EXPECT_DOUBLE_EQ(modes[0].input_coupling(0), 0.5 / 0.5);  // a |Γ_in| / (L_x L_y)
  const Complex small(1e-7, 0.0);
  EXPECT_NEAR((small * rod.TransferFunction(small)(0, 0)).real(), 1.0, 1e-6);
}

TEST(HeatPlateModes, RobinWavenumbersSolveTheirEquationsAndAreOrthonormal) {
  const double length = 1.7, b0 = 2.0, bl = 0.5;
  struct Case {
    EdgeCondition low, high;
    // The end condition for T = (the left end's solution) at κ, zero at the wavenumbers.
    double (*residual)(double kappa, double length, double b0, double bl);
  };
  const std::vector<Case> cases = {
      // Neumann–Robin: T = cos κτ, T'(L) + β T(L) = 0 ⇔ κ tan κL = β.
      {{Kind::kNeumann, 0.0}, {Kind::kRobin, bl},
       [](double k, double l, double, double b) { return -k * std::sin(k * l) + b * std::cos(k * l); }},
      // Dirichlet–Robin: T = sin κτ: κ cos κL + β sin κL = 0.
      {{Kind::kDirichlet, 0.0}, {Kind::kRobin, bl},
       [](double k, double l, double, double b) { return k * std::cos(k * l) + b * std::sin(k * l); }},
      // Robin–Robin: (κ² − β0 βL) sin κL − κ (β0 + βL) cos κL = 0.
      {{Kind::kRobin, b0}, {Kind::kRobin, bl},
       [](double k, double l, double c0, double c1) {
         return (k * k - c0 * c1) * std::sin(k * l) - k * (c0 + c1) * std::cos(k * l);
       }},
      // Robin–Dirichlet: T = cos κτ + β0 sin(κτ)/κ, T(L) = 0 ⇔ κ cos κL + β0 sin κL = 0.
      {{Kind::kRobin, b0}, {Kind::kDirichlet, 0.0},
       [](double k, double l, double c0, double) { return k * std::cos(k * l) + c0 * std::sin(k * l); }},
  };
  for (const auto& c : cases) {
    const ModeFamily family(length, c.low, c.high);
    for (int k = 0; k < 40; ++k) {
      const double kappa = family.Wavenumber(k);
      EXPECT_GT(kappa, k * kPi / length);
      EXPECT_LT(kappa, (k + 1) * kPi / length);
      EXPECT_LT(std::abs(c.residual(kappa, length, b0, bl)), 1e-12 * (1.0 + kappa * kappa)) << k;
    }
    // Orthonormality by the composite Simpson rule on 4000 intervals (error ~ 1e-12 here).
    const int intervals = 4000;
    for (int j = 0; j < 5; ++j) {
      for (int k = 0; k < 5; ++k) {
        double sum = 0.0;
        for (int i = 0; i <= intervals; ++i) {
          const double tau = length * i / intervals;
          const double weight = (i == 0 || i == intervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
          sum += weight * family.Value(j, tau) * family.Value(k, tau);
        }
        sum *= length / intervals / 3.0;
        EXPECT_NEAR(sum, j == k ? 1.0 : 0.0, 1e-10) << j << " " << k;
      }
      // Integral against the same quadrature.
      double integral = 0.0;
      for (int i = 0; i <= intervals; ++i) {
        const double tau = 0.3 + (1.1 - 0.3) * i / intervals;
        const double weight = (i == 0 || i == intervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
        integral += weight * family.Value(j, tau);
      }
      integral *= (1.1 - 0.3) / intervals / 3.0;
      EXPECT_NEAR(family.Integral(j, 0.3, 1.1), integral, 1e-11);
    }
  }
}

TEST(HeatPlateModes, ThreadsAskingAtOnceGetTheModesOneThreadGets) {
  // Modes are computed on demand inside const calls, which the plugin interface lets several
  // threads make at once (a transfer function at large |s| asks for more of them).
  const double length = 1.7;
  const EdgeCondition low{Kind::kRobin, 2.0}, high{Kind::kRobin, 0.5};
  constexpr int kModes = 20000, kThreads = 4;
  const ModeFamily alone(length, low, high);
  std::vector<double> expected(kModes);
  for (int k = 0; k < kModes; ++k) expected[static_cast<std::size_t>(k)] = alone.Wavenumber(k);
  for (int round = 0; round < 3; ++round) {
    const ModeFamily shared(length, low, high);
    std::vector<int> wrong(kThreads, 0);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        // Each thread re-reads the earliest modes while the family grows under the others.
        for (int k = t; k < kModes; k += 7) {
          if (shared.Wavenumber(k) != expected[static_cast<std::size_t>(k)]) ++wrong[static_cast<std::size_t>(t)];
          if (shared.Wavenumber(k / 3) != expected[static_cast<std::size_t>(k / 3)]) ++wrong[static_cast<std::size_t>(t)];
        }
      });
    }
    for (auto& thread : threads) thread.join();
    for (int t = 0; t < kThreads; ++t) EXPECT_EQ(wrong[static_cast<std::size_t>(t)], 0) << "thread " << t;
  }
}

TEST(HeatPlateEigenvalues, InsulatedByDirichletStripIsSumsOfSquares) {
  const HeatPlateModel dirichlet_y = Model({{"bottom", "dirichlet"}, {"top", "dirichlet"}, {"length_x", "2"}});
  // x: Neumann–Neumann on (0, 2): (jπ/2)²; y: Dirichlet–Dirichlet on (0, 1): (kπ)², k ≥ 1.
  std::vector<double> expected;
  for (int j = 0; j < 20; ++j) {
    for (int k = 1; k < 20; ++k) expected.push_back(-kPi * kPi * (0.25 * j * j + k * k));
  }
  std::sort(expected.rbegin(), expected.rend());
  const auto known = dirichlet_y.KnownEigenvalues(30);
  ASSERT_EQ(known.size(), 30u);
  for (int i = 0; i < 30; ++i) EXPECT_NEAR(known[i].real(), expected[i], 1e-10 * std::abs(expected[i])) << i;
  EXPECT_TRUE(dirichlet_y.UnstableModes().empty());
  EXPECT_NEAR(dirichlet_y.Info().stable_part_abscissa, -kPi * kPi, 1e-12);
}

TEST(HeatPlateDiscrete, GramMakesAhSymmetricAndDirichletNodesAreEliminated) {
  const HeatPlateModel plate = Model({{"left", "dirichlet"}, {"bottom", "robin"}, {"top", "dirichlet"},
                                      {"length_y", "0.6"}, {"reaction", "0.3"}, {"input_from", "0.2"},
                                      {"output_edge", "bottom"}, {"output_to", "0.45"}});
  const DiscreteSystem system = plate.Discretize(20);  // 21 x 13 nodes (N_y = round(20 · 0.6))
  EXPECT_EQ(system.node_count(), 21 * 13);
  EXPECT_EQ(system.dimension(), 2);
  // Dirichlet: the left column (13 nodes) and the top row (21), sharing one corner.
  EXPECT_EQ(system.state_size(), 21 * 13 - 13 - 21 + 1);
  EXPECT_TRUE(DiscreteViolations(plate.Info(), system, 20).empty());
  const Eigen::MatrixXd wa = Eigen::MatrixXd(system.gram) * Eigen::MatrixXd(system.A);
  EXPECT_LT((wa - wa.transpose()).cwiseAbs().maxCoeff(), 1e-12 * wa.cwiseAbs().maxCoeff());
  // The Gram matrix sums to the area of the nodes that are states: the plate minus the dual cells
  // of the Dirichlet nodes (h_x/2 wide on the left, h_y/2 high on the top).
  const double hx = 1.0 / 20, hy = 0.6 / 12;
  EXPECT_NEAR(Eigen::VectorXd(system.gram.diagonal()).sum(), (1.0 - hx / 2) * (0.6 - hy / 2), 1e-13);
  // B_h integrates the input segment [0.12, 0.6] of the right edge exactly: Σ W B_h = a |Γ_in|,
  // less the half hat (h_y/2) of the Dirichlet corner at the top.
  EXPECT_NEAR((Eigen::MatrixXd(system.gram) * Eigen::MatrixXd(system.B)).sum(), 0.48 - hy / 2, 1e-13);
  // C_h is a mean: C_h 1 = 1 (no Dirichlet node on the output segment [0, 0.45] of the bottom edge
  // except the corner x = 0, whose hat integral h_x/2 is missing).
  EXPECT_NEAR(Eigen::MatrixXd(system.C).sum(), 1.0 - (hx / 2) / 0.45, 1e-13);
}

TEST(HeatPlateDiscrete, TransferFunctionConvergesAtOrderTwoWithSegmentEndsOffTheGrid) {
  // Robin and Dirichlet edges, segment ends inside cells: the error is O(h²) with a constant
  // that depends a little on where the ends fall; the least-squares order over three doublings
  // and the spread of e·N² say so.
  const HeatPlateModel plate = Model({{"length_x", "1.5"}, {"diffusivity", "0.7"}, {"reaction", "0.2"},
                                      {"left", "robin"}, {"left_robin", "2"}, {"bottom", "dirichlet"},
                                      {"top", "robin"}, {"top_robin", "0.5"}, {"input_from", "0.2"},
                                      {"input_to", "0.9"}, {"output_edge", "top"}, {"output_from", "0.1"},
                                      {"output_to", "0.6"}});
  const std::vector<int> resolutions = {24, 48, 96};
  for (const Complex s : {Complex(0, 1), Complex(0.5, 2), Complex(2, 0)}) {
    const Complex exact = plate.TransferFunction(s)(0, 0);
    std::vector<double> scaled;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int n : resolutions) {
      const double error = std::abs(DiscreteTransfer(plate.Discretize(n), s) - exact);
      scaled.push_back(error * n * n);
      const double x = std::log(static_cast<double>(n)), y = -std::log(error);
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double order = (3 * sxy - sx * sy) / (3 * sxx - sx * sx);
    EXPECT_GT(order, 1.9) << s;
    EXPECT_LT(order, 2.1) << s;
    const auto [low, high] = std::minmax_element(scaled.begin(), scaled.end());
    EXPECT_LT(*high / *low, 1.3) << s;
  }
}

TEST(HeatPlateDiscrete, PointOutputConvergesAtACleanOrderTwoToTheSeries) {
  // z at a point off the grid, next to a Dirichlet and a Robin edge: the discrete output (cubic
  // interpolation of the nodes) converges with e·N² constant, and the Richardson extrapolation
  // of G_h from N = 48 and 96, computed without the series, meets the series' G.
  const HeatPlateModel plate = Model({{"left", "dirichlet"}, {"top", "robin"}, {"top_robin", "0.5"},
                                      {"input_from", "0.1"}, {"input_to", "0.6"}, {"output", "point"},
                                      {"output_x", "0.21"}, {"output_y", "0.93"}});
  EXPECT_EQ(plate.Info().output_names.front(), "z(0.21, 0.93)");
  for (const Complex s : {Complex(0, 1), Complex(2, 0), Complex(-1, 3)}) {
    const Complex exact = plate.TransferFunction(s)(0, 0);
    std::vector<double> scaled;
    std::vector<Complex> discrete;
    for (int n : {24, 48, 96}) {
      discrete.push_back(DiscreteTransfer(plate.Discretize(n), s));
      scaled.push_back(std::abs(discrete.back() - exact) * n * n);
    }
    const auto [low, high] = std::minmax_element(scaled.begin(), scaled.end());
    EXPECT_LT(*high / *low, 1.05) << s;
    const Complex richardson = (4.0 * discrete[2] - discrete[1]) / 3.0;
    // The next term is O(h⁴): the extrapolation removes all but a fraction O(h²) of the error.
    EXPECT_LT(std::abs(richardson - exact), 1e-2 * std::abs(discrete[2] - exact)) << s;
  }
}

TEST(HeatPlateRefusals, NamesTheKey) {
  const auto refused = [](const std::map<std::string, std::string>& values, const std::string& words) {
    try {
      Model(values);
      ADD_FAILURE() << "accepted; expected: " << words;
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
    }
  };
  refused({{"right", "dirichlet"}}, "pde.parameters.input_edge = right is a dirichlet edge");
  refused({{"left", "dirichlet"}}, "pde.parameters.output_edge = left is a dirichlet edge");
  refused({{"input_from", "0.5"}, {"input_to", "0.5"}}, "the input segment is empty");
  refused({{"output_from", "0.7"}, {"output_to", "0.2"}}, "the output segment is empty");
  // L_x = L_y: λ_10 = λ_01 = r − π² > 0 is a double unstable eigenvalue.
  refused({{"reaction", "12"}}, "is double or nearly so");
  refused({{"reaction", "50"}, {"length_y", "1.0000001"}}, "is double or nearly so");
  refused({{"reaction", "1000"}}, "more than 16 unstable modes");
  refused({{"output", "point"}, {"output_x", "1"}}, "within 0.1 % of the input edge");
  refused({{"output", "point"}, {"output_x", "0.5"}, {"output_y", "0"}, {"bottom", "dirichlet"}},
          "lies on the dirichlet bottom edge");
  const HeatPlateModel plate = Model({});
  EXPECT_THROW(plate.Discretize(1), InputError);
  EXPECT_THROW(plate.Discretize(1100), InputError);  // 1101 x 1101 nodes > 1.1e6
}

}  // namespace
}  // namespace pdeode::plugins::heat_plate
