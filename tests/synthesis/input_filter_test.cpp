// The Remark 3.8 input filter as a choice (design.input_filter): the filtered ΠB1 against the
// PDE's own, through an identity the contour integral does not use. For E1 = V Λ V⁻¹ and
// ΠB1 = Σ_λ (residue at λ) of (sI − E1)⁻¹ F1 G(s) (Lemma 3.3), the rows of V⁻¹ ΠB1 are
// (V⁻¹ F1)_i G(λ_i); with the filter G(s) p/(s + p) they are multiplied by p / (λ_i + p).
#include <gtest/gtest.h>

#include <complex>
#include <string>

#include "synthesis_test_util.h"
#include "tests/simulation/sim_test_util.h"

namespace pdeode::synthesis::testing {
namespace {

std::string HeatDirichlet() { return std::string(PDEODE_SOURCE_DIR) + "/scenarios/compare_heat_dirichlet.yaml"; }

struct Filtered {
  Scenario scenario;
  PdeModelPtr model;
  std::unique_ptr<DesignPde> pde;
  SylvesterDesign design;
};

Filtered DesignWith(const std::string& filter) {
  Filtered f{LoadScenario(HeatDirichlet(), {"design.input_filter=" + filter}), nullptr, nullptr, {}};
  f.model = Registry().CreateModel(f.scenario.pde.plugin, f.scenario.pde.parameters, "pde.parameters");
  f.pde = std::make_unique<DesignPde>(*f.model, f.scenario.pde.role, f.scenario.pde.resolution, PdeRequirements{},
                                      f.scenario.design.input_filter);
  f.design = DesignSylvester(BindProblem(f.scenario.plant, f.scenario.design, f.pde->inputs(), f.pde->outputs(),
                                         f.scenario.pde.role),
                             *f.pde, GetLogger("pdeode.synthesis_test"));
  return f;
}

TEST(InputFilter, FilteredProjectionIsThePdesOwnTimesTheFilterAtEachEigenvalue) {
  const Filtered off = DesignWith("off");
  ASSERT_FALSE(off.pde->filtered());
  EXPECT_EQ(off.design.PiB_unfiltered.size(), 0);
  EXPECT_FALSE(off.pde->notes().empty());  // a Dirichlet input without the filter: outside the theorems
  for (const double p : {1.0, 4.0, 0.25}) {
    SCOPED_TRACE(p);
    const Filtered f = DesignWith(std::to_string(p));
    ASSERT_TRUE(f.pde->filtered());
    EXPECT_EQ(f.pde->filter_pole(), p);
    // The PDE's own ΠB1 is what the unfiltered design computes.
    ASSERT_EQ(f.design.PiB_unfiltered.rows(), off.design.PiB.rows());
    EXPECT_LT((f.design.PiB_unfiltered - off.design.PiB).norm(), 1e-13 * off.design.PiB.norm());
    const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> eig(f.design.split.e1.cast<std::complex<double>>());
    const Eigen::MatrixXcd v_inv = eig.eigenvectors().inverse();
    const Eigen::MatrixXcd own = v_inv * f.design.PiB_unfiltered.cast<std::complex<double>>();
    const Eigen::MatrixXcd filtered = v_inv * f.design.PiB.cast<std::complex<double>>();
    for (Eigen::Index i = 0; i < own.rows(); ++i) {
      const std::complex<double> factor = p / (eig.eigenvalues()(i) + p);
      // Both sides come from contours with error estimates ~1e-15 (the design summary's).
      EXPECT_LT(std::abs(filtered(i, 0) - factor * own(i, 0)), 1e-12 * own.norm()) << "row " << i;
    }
    // The discrete filter block x_u' = p (v − x_u): its own eigenvalue −p, DC gain 1.
    const auto& a = f.pde->discrete().A;
    const Eigen::Index last = a.rows() - 1;
    EXPECT_EQ(a.coeff(last, last), -p);
    EXPECT_EQ(f.pde->discrete().B.coeff(last, 0), p);
  }
}

TEST(InputFilter, AutoIsThePapersFilterWithPoleOne) {
  const Filtered automatic = DesignWith("auto");
  const Filtered one = DesignWith("1");
  ASSERT_TRUE(automatic.pde->filtered());
  EXPECT_EQ(automatic.pde->filter_pole(), 1.0);
  EXPECT_EQ(automatic.design.PiB, one.design.PiB);
  EXPECT_EQ(automatic.design.K, one.design.K);
}

TEST(InputFilter, TheRunFileLabelsTheFilteredQuantitiesAndTheLoopHasThePole) {
  const simulation::testing::ScratchDir scratch;
  const auto file = (scratch / "filtered.h5").string();
  const auto result = simulation::testing::RunCli(
      {"run", HeatDirichlet(), "-o", file, "--strict", "--set", "design.input_filter=4", "--set", "simulation.t_end=2"});
  ASSERT_EQ(result.exit_code, 0) << result.out << result.err;
  EXPECT_NE(result.out.find("input filter p/(s + p), p = 4"), std::string::npos) << result.out;
  const H5File h5(file, H5File::Mode::kReadOnly);
  EXPECT_EQ(h5.GetRealAttribute("/design", "input_filter_pole"), 4.0);
  EXPECT_EQ(h5.ReadMatrix("/design/PiB_unfiltered").rows(), 2);
  // The promise includes −p and the verification (--strict) found it: poles {−1.5, −2}, the
  // filter −4, and the rod's stable part (−π²/4 ≈ −2.47) give the abscissa −1.5.
  EXPECT_NEAR(h5.GetRealAttribute("/verification", "spectral_abscissa"), -1.5, 1e-4);
}

}  // namespace
}  // namespace pdeode::synthesis::testing
