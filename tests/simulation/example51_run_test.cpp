// Example 5.1 end to end (`pdeode run` on scenarios/natarajan_ex51.yaml): the plant state decays
// under the output-feedback controller Σ_c of Theorem 3.7 / Remark 3.10, and the run agrees with an
// independent modal computation of the same closed loop, integrated with a dense matrix
// exponential. Also: the open loop does not decay; the perturb section (Theorem 3.7's robustness:
// the nominal Σ_c on a perturbed rod).

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "sim_test_util.h"

namespace pdeode::simulation::testing {
namespace {

constexpr double kDt51 = 0.05;  // simulation.dt_output of the scenario file

/// How the rod differs from the designed-for one: generator rate · A, input operator gain · B.
struct Rod {
  double rate{1.0};
  double gain{1.0};
};

/// The paper's closed loop of Example 5.1 in the eigenbasis of the rod (φ0 = 1, φn = √2 cos nπx,
/// λn = −n²π²), truncated after M modes, built from the paper only (no pdeode code):
///   plant (augmented, φ0 moved in)  p = [w1, w2, ζ]:  ṗ = E p + F Σ φn(0) a_n + J u,
///   stable rod modes                ȧ_n = λn a_n + φn(1) u,
///   controller Σ_c (Remark 3.10)     w̃' = (E + LG + JK1) w̃ + (F C + J K2) b − L y,  y = G p,
///                                   ḃ_n = λn b_n + φn(1) (K1 w̃ + K2 b),
///   u = K1 w̃ + K2 b,  K1 = K,  K2 = KΠ with Π φn = −√2 [1, λn, 0]ᵀ / (1 + λn²) (ex1:Piseries).
/// φn(0) = √2 and φn(1) = √2 (−1)ⁿ: B = δ1 minus its φ0 part has ⟨B, φn⟩ = φn(1).
/// State order: p (3), a (M), w̃ (3), b (M).
/// The plant's rod may be perturbed (`plant`), and so may, for diagnosis only, the controller's
/// copy of it (`copy`; Theorem 3.7's Σ_c keeps the nominal model, copy = {1, 1}):
///   rate: the generator is rate · A (perturb.generator_scale = rate − 1, Theorem 3.7's A + δA);
///   gain: the input operator is gain · B. The diffusion plugin's flux input z_x(1) = u has
///   B = a δ1, so perturb.parameters.a = 1.1 is rate = gain = 1.1 (ż = 1.1 (A z + B u)), which
///   also scales the moved mode's input: ζ' = 1.1 u.
Eigen::MatrixXd ModalClosedLoop(int modes, const Eigen::RowVector3d& k, const Eigen::Vector3d& l,
                                Rod plant = {}, Rod copy = {}) {
  const int m = modes;
  const int ip = 0, ia = 3, iw = 3 + m, ib = 6 + m, size = 6 + 2 * m;
  Eigen::Matrix3d e;
  e << 0, 1, 0, -1, 0, 1, 0, 0, 0;
  const Eigen::Vector3d f(0, 1, 0), j(0, 0, 1);
  const Eigen::RowVector3d g(1, 0, 0);
  Eigen::VectorXd lambda(m), phi1(m), phi0(m);
  Eigen::RowVectorXd k2(m);
  const double pi = std::acos(-1.0), sqrt2 = std::sqrt(2.0);
  for (int i = 0; i < m; ++i) {
    const double nn = i + 1;
    lambda(i) = -nn * nn * pi * pi;
    phi0(i) = sqrt2;
    phi1(i) = sqrt2 * ((i + 1) % 2 == 0 ? 1.0 : -1.0);
    k2(i) = -sqrt2 / (1.0 + lambda(i) * lambda(i)) * (k(0) + k(1) * lambda(i));  // K Π φn
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(size, size);
  a.block(ip, ip, 3, 3) = e;
  a.block(ip, ia, 3, m) = f * phi0.transpose();
  a.block(ia, ia, m, m) = plant.rate * lambda.asDiagonal();
  a.block(iw, iw, 3, 3) = e + l * g;
  a.block(iw, ib, 3, m) = f * phi0.transpose();
  a.block(iw, ip, 3, 3) = -l * g;  // − L y, y = G p = w1
  a.block(ib, ib, m, m) = copy.rate * lambda.asDiagonal();
  // u = K1 w̃ + K2 b enters p through J, the rod through φn(1), and the controller's copies alike.
  Eigen::RowVectorXd u = Eigen::RowVectorXd::Zero(size);
  u.segment(iw, 3) = k;
  u.segment(ib, m) = k2;
  Eigen::VectorXd input = Eigen::VectorXd::Zero(size);
  input.segment(ip, 3) = plant.gain * j;
  input.segment(ia, m) = plant.gain * phi1;
  input.segment(iw, 3) = j;  // the controller's ODE part is the design's (E, F, J): never perturbed
  input.segment(ib, m) = copy.gain * phi1;
  a += input * u;
  return a;
}

/// w(t) of the modal model at the given times, w(0) = [1, 1], all else zero, x(t + 1) = e^{A} x(t).
std::vector<Eigen::Vector2d> ModalW(const Eigen::MatrixXd& a, const std::vector<int>& times) {
  const Eigen::MatrixXd step = a.exp();  // Δ = 1: Padé scaling and squaring
  Eigen::VectorXd x = Eigen::VectorXd::Zero(a.rows());
  x(0) = 1.0;
  x(1) = 1.0;
  std::vector<Eigen::Vector2d> result;
  int now = 0;
  for (int t : times) {
    for (; now < t; ++now) x = step * x;
    result.emplace_back(x(0), x(1));
  }
  return result;
}

/// The design's K and L from the run file, checked against the seed values (6 decimals: 1e-5
/// allows their rounding and the design's ΠB error of ~1e-8), with T = I (σ(E) = {±i, 0} lies in
/// the closed right half plane, n1 = 3), so that K and L act on [w1, w2, ζ] directly.
void ReadGains(const fs::path& file, Eigen::RowVector3d* k, Eigen::Vector3d* l) {
  const H5File h5(file, H5File::Mode::kReadOnly);
  const Eigen::MatrixXd k_file = h5.ReadMatrix("/design/K"), l_file = h5.ReadMatrix("/design/L");
  const Eigen::MatrixXd t_file = h5.ReadMatrix("/design/T");
  ASSERT_EQ(k_file.rows(), 1);
  ASSERT_EQ(k_file.cols(), 3);
  ASSERT_EQ(l_file.rows(), 3);
  ASSERT_EQ(l_file.cols(), 1);
  EXPECT_LT((t_file - Eigen::MatrixXd::Identity(3, 3)).norm(), 1e-12) << t_file;
  *k = k_file.row(0);
  *l = l_file.col(0);
  EXPECT_LT((*k - Eigen::RowVector3d(2.522576, -1.360868, -3.272576)).cwiseAbs().maxCoeff(), 1e-5) << *k;
  EXPECT_LT((*l - Eigen::Vector3d(-3, -1.75, -0.75)).cwiseAbs().maxCoeff(), 1e-5) << l->transpose();
}

/// The largest real part of the modal closed loop's eigenvalues.
double SpectralAbscissa(const Eigen::MatrixXd& a) { return a.eigenvalues().real().maxCoeff(); }

const std::vector<int> kTimes = {1, 2, 5, 10, 20};

/// max over t = 1, 2, 5, 10, 20 of |w_run(t) − w_modal(t)| / |w(0)|, printing each.
/// M = 160 modes. Dropping the modes n > M changes the rod's output z(0) by the alternating tail
/// Σ_{n>M} φn(0) φn(1) u/|λn| = Σ_{n>M} 2(−1)ⁿ u/(n²π²) ≈ u/(π²M²) quasi-statically, and ΠB and
/// K2 = KΠ alike: O(M⁻²). That is measured against M = 80 (4× the error of M = 160) and checked.
double ModalDeviation(const RunFile& run, const fs::path& file, Rod plant, Rod copy, const char* label) {
  Eigen::RowVector3d k;
  Eigen::Vector3d l;
  ReadGains(file, &k, &l);
  const double w0 = run.w.row(0).norm();
  const Eigen::MatrixXd a = ModalClosedLoop(160, k, l, plant, copy);
  const auto reference = ModalW(a, kTimes);
  const auto coarse = ModalW(ModalClosedLoop(80, k, l, plant, copy), kTimes);
  std::printf("ex51 %s: modal spectral abscissa %.6f\n", label, SpectralAbscissa(a));
  double worst = 0.0;
  for (std::size_t i = 0; i < kTimes.size(); ++i) {
    const Eigen::Vector2d w = run.w.row(RowAt(run, kTimes[i], kDt51)).transpose();
    const double error = (w - reference[i]).norm() / w0;
    const double truncation = (coarse[i] - reference[i]).norm() / w0;
    std::printf("ex51 %s t=%2d: |w| = %.6e  modal %.6e  |w - w_modal| = %.2e |w(0)|, "
                "|w_modal(M=80) - w_modal(M=160)| = %.2e |w(0)|\n",
                label, kTimes[i], w.norm(), reference[i].norm(), error, truncation);
    // M = 80 is within 2e-5 |w(0)| of M = 160 (measured ≤ 6e-6), so the M = 160 reference is good
    // to ~2e-6 |w(0)| (the O(M⁻²) difference over 3): well below the tolerances used below.
    EXPECT_LT(truncation, 2e-5) << label << ", t = " << kTimes[i];
    worst = std::max(worst, error);
  }
  return worst;
}

TEST(Example51Run, DecaysAndMatchesAnIndependentModalComputation) {
  const ScratchDir scratch;
  const auto file = scratch / "ex51.h5";
  // N = 100 instead of the file's 200 for speed; the tolerance below is for N = 100.
  RunOk(Ex51(), file, {"pde.resolution=100"});
  const RunFile run = ReadRun(file);
  ASSERT_EQ(run.status, "complete");
  ASSERT_EQ(run.t.size(), 401);  // t_end / dt_output + 1
  ASSERT_EQ(run.w.cols(), 2);

  // The claim of the paper (the paper's values, recomputed): |w(20)| below 1% of |w(0)|.
  const double w0 = run.w.row(0).norm(), w20 = run.w.row(RowAt(run, 20.0, kDt51)).norm();
  std::printf("ex51 N=100: |w(0)| = %.6g, |w(20)| = %.6g (ratio %.3g)\n", w0, w20, w20 / w0);
  EXPECT_NEAR(w0, std::sqrt(2.0), 1e-15);
  EXPECT_LT(w20, 0.01 * w0);

  // The run is the finite-difference model at h = 1/N (second order): the rod's low eigenvalues
  // are off by λn (nπh)²/12 (8e-5 relative for n = 1 at N = 100), z(0) and Π_h similarly, and the
  // controller's copy of the stable part (A_h, K Π_h) carries the same error. Measured
  // max_t |w − w_modal| / |w(0)|: 5.7e-5 (N = 25), 1.6e-5 (50), 5.4e-6 (100), 2.8e-6 (200, at the
  // reference's own ~3e-6 floor): second order until the floor. 5e-5 at N = 100 is ~10× the
  // measured value and the h² extrapolation from N = 25 (3.6e-6); CVODE's rtol 1e-8 is far below.
  // A wrong sign or a missing term in Σ_c changes w by the order of |w| itself (0.01 to 1).
  const double error100 = ModalDeviation(run, file, {}, {}, "nominal N=100");
  EXPECT_LT(error100, 5e-5);

  // The same at N = 50: the error must be larger (the O(h²) of the FD model, measured ratio 2.9;
  // > 1.5 leaves room for the reference's floor), i.e. the agreement is not a coincidence of one N.
  const auto file50 = scratch / "ex51-50.h5";
  RunOk(Ex51(), file50, {"pde.resolution=50"});
  const double error50 = ModalDeviation(ReadRun(file50), file50, {}, {}, "nominal N=50");
  EXPECT_LT(error50, 2e-4);  // 4× the N = 100 tolerance
  EXPECT_GT(error50, 1.5 * error100);
}

// The README, docs/compare.md and docs/metrics.md quote Example 5.1's verified spectral abscissa
// (the file's N = 200); they must quote what the build prints.
TEST(Example51Run, TheDocsQuoteTheAbscissaTheBuildPrints) {
  const ScratchDir scratch;
  const CliResult result = RunCli({"run", Ex51(), "-o", (scratch / "ex51.h5").string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string marker = "spectral abscissa -";
  const auto at = result.out.find(marker);
  ASSERT_NE(at, std::string::npos) << result.out;
  const std::string digits = result.out.substr(at + marker.size(), result.out.find(' ', at + marker.size()) - at - marker.size());
  ASSERT_GE(digits.size(), 7u) << digits;  // 0.49995: the summary's six significant digits, a trailing zero dropped
  const std::string source = PDEODE_SOURCE_DIR;
  EXPECT_NE(ReadText(source + "/README.md").find("spectral abscissa -" + digits + " (promised -0.5)"), std::string::npos)
      << "README.md does not quote " << digits;
  EXPECT_NE(ReadText(source + "/docs/compare.md").find("abscissa \u2212" + digits), std::string::npos)
      << "docs/compare.md does not quote " << digits;
  EXPECT_NE(ReadText(source + "/docs/metrics.md").find("the spectrum gives " + digits), std::string::npos)
      << "docs/metrics.md does not quote " << digits;
}

TEST(Example51Run, OpenLoopDoesNotDecay) {
  // u = 0: the rod stays at rest (z = 0 initially) and the plant oscillates with poles ±i, so
  // |w| = |w(0)|; the rod's mode 0 is marginal as well. Any decay would be a wrong open loop.
  const ScratchDir scratch;
  const auto file = scratch / "open.h5";
  RunOk(Ex51(), file, {"simulation.loop=open", "pde.resolution=50"});
  const RunFile run = ReadRun(file);
  ASSERT_EQ(run.status, "complete");
  const double w0 = run.w.row(0).norm(), w20 = run.w.row(RowAt(run, 20.0, kDt51)).norm();
  std::printf("ex51 open loop: |w(0)| = %.9g, |w(20)| = %.9g\n", w0, w20);
  EXPECT_GT(w20, 0.5 * w0);
  // The oscillator conserves |w|; 1e-5 is CVODE's rtol 1e-8 accumulated over ~3 periods, generously.
  EXPECT_NEAR(w20, w0, 1e-5 * w0);
  EXPECT_EQ(run.u.cwiseAbs().maxCoeff(), 0.0);  // no control at all
}

/// Example 5.1 with a perturbed rod (N = 100). Returns the run file.
RunFile PerturbedRun(const ScratchDir& scratch, const std::string& set, const char* label) {
  const auto file = scratch / "perturbed.h5";
  RunOk(Ex51(), file, {"pde.resolution=100", set});
  RunFile run = ReadRun(file);
  EXPECT_EQ(run.status, "complete");
  const double w0 = run.w.row(0).norm();
  const double ratio10 = run.w.row(RowAt(run, 10.0, kDt51)).norm() / w0;
  const double ratio20 = run.w.row(RowAt(run, 20.0, kDt51)).norm() / w0;
  std::printf("ex51 %s: |w(10)|/|w(0)| = %.4g, |w(20)|/|w(0)| = %.4g\n", label, ratio10, ratio20);
  // Decay, not only boundedness: the second half of the horizon shrinks |w| by more than 2 (the
  // Theorem's loops below have spectral abscissae −0.17 and −0.34: factors 5 and 30 over 10 s).
  EXPECT_LT(ratio20, 0.5 * ratio10) << label;
  EXPECT_LT(ratio20, 0.1) << label;
  return run;
}

TEST(Example51Run, PerturbedDiffusivityStillDecays) {
  // Diffusivity ×1.1: ż = 1.1 (A z + B u) for the plugin's flux input (B = a δ1), i.e. the
  // generator perturbation δ = 0.1 of Theorem 3.7 plus a 10% input gain (also on the moved mode,
  // ζ' = 1.1 u), so slower than nominal: |w(20)|/|w(0)| ≈ 0.06 against 0.003.
  const ScratchDir scratch;
  PerturbedRun(scratch, "perturb.parameters.a=1.1", "perturb a=1.1");
  // The nominal Σ_c on this rod is exponentially stable (modal loop, margin 0.05 below −0.17).
  Eigen::RowVector3d k;
  Eigen::Vector3d l;
  ReadGains(scratch / "perturbed.h5", &k, &l);
  EXPECT_LT(SpectralAbscissa(ModalClosedLoop(160, k, l, {1.1, 1.1})), -0.1);
}

TEST(Example51Run, ScaledGeneratorStillDecays) {
  // Theorem 3.7's perturbation exactly: A_h ← (1 + δ) A_h, B and C kept, δ = 0.1.
  const ScratchDir scratch;
  PerturbedRun(scratch, "perturb.generator_scale=0.1", "perturb generator_scale=0.1");
  Eigen::RowVector3d k;
  Eigen::Vector3d l;
  ReadGains(scratch / "perturbed.h5", &k, &l);
  EXPECT_LT(SpectralAbscissa(ModalClosedLoop(160, k, l, {1.1, 1.0})), -0.2);
}

TEST(Example51Run, PerturbedPlantKeepsTheNominalController) {
  // Theorem 3.7's robustness claim is about the nominal Σ_c (built from A, B, C as designed)
  // closing the loop around the perturbed rod A + δA; only the plant changes. Against the modal
  // computation of exactly that loop, the run must agree as well as the nominal run does (5e-5
  // |w(0)| at N = 100). For diagnosis, also the deviation from a loop whose controller copies
  // the perturbed rod (which is not Σ_c).
  const ScratchDir scratch;
  for (const auto& [set, rod, label] :
       {std::tuple<std::string, Rod, const char*>{"perturb.generator_scale=0.1", {1.1, 1.0}, "δ=0.1"},
        std::tuple<std::string, Rod, const char*>{"perturb.parameters.a=1.1", {1.1, 1.1}, "a=1.1"}}) {
    const RunFile run = PerturbedRun(scratch, set, label);
    const double nominal_copy = ModalDeviation(run, scratch / "perturbed.h5", rod, {}, label);
    const double perturbed_copy =
        ModalDeviation(run, scratch / "perturbed.h5", rod, rod, "(controller copying the perturbed rod)");
    std::printf("ex51 %s: max |w - w_modal|/|w(0)| = %.2e (Σ_c nominal, Theorem 3.7), %.2e (controller "
                "copying the perturbed rod)\n", label, nominal_copy, perturbed_copy);
    EXPECT_LT(nominal_copy, 5e-5) << set << ": the run's controller is not the nominal Σ_c";
  }
}

}  // namespace
}  // namespace pdeode::simulation::testing
