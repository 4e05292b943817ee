// Tests of the beam model (plugins/beam/beam_model.h) against closed forms and against its own
// modes by a different route:
//  - statics (s = 0, the Krylov basis): a clamped cantilever under a tip force deflects
//    F x²(3ℓ − x)/(6 EI) at x, under a tip moment M x²/(2 EI);
//  - the cantilever's closed form G = (sin x cosh x − sinh x cos x)/(p k³ (1 + cos x cosh x)),
//    x = kℓ, in plain cosh/sinh (no overflow for |x| < 700), at |s| up to 1e6 (the exponential basis);
//  - the modal expansion G(s) = Σ_j b_j c_j / (s² + (d + β EI κ_j⁴) s + EI κ_j⁴) over 400 modes,
//    the shapes from the null vector of the homogeneous boundary system and quadrature, G from the
//    forced system: two computations that share only the basis functions;
//  - the frequency roots (clamped 1.8751…, 4.6941…; pinned 3.9266…, 7.0686…), the cantilever's
//    tip value Y(ℓ)² = 4/ℓ, and the pinned beam's pole at 0 with residue Y₀(ℓ) Y₀(x₀)/d.
// An independent computation in extended precision (mpmath) checks every configuration in
// tests/python/test_beam.py.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "pdeode/core/error.h"
#include "plugins/beam/beam_model.h"

namespace pdeode::plugins::beam {
namespace {

BeamConfig Config(Root root, Load load, Output output, double sensor, double damping = 0.1) {
  BeamConfig c;
  c.root = root;
  c.load = load;
  c.output = output;
  c.sensor_position = sensor;
  c.damping = damping;
  return c;
}

Complex G(const BeamModel& model, Complex s) { return model.TransferFunction(s)(0, 0); }

TEST(BeamStatics, ClampedForceAndMomentMatchTheElasticaAtEverySensor) {
  for (const double xi : {0.25, 0.6, 1.0}) {
    for (const double length : {0.5, 2.0}) {
      BeamConfig force = Config(Root::kClamped, Load::kForce, Output::kDisplacement, xi);
      force.length = length;
      force.stiffness = 3.0;
      const double x = xi * length;
      EXPECT_NEAR(G(BeamModel(force), 0.0).real(), x * x * (3.0 * length - x) / (6.0 * 3.0), 1e-14) << xi << " " << length;
      BeamConfig moment = force;
      moment.load = Load::kMoment;
      EXPECT_NEAR(G(BeamModel(moment), 0.0).real(), x * x / (2.0 * 3.0), 1e-14) << xi << " " << length;
    }
  }
}

// The cantilever's closed form in plain functions (|kℓ| < 700).
Complex CantileverTip(const BeamConfig& c, Complex s) {
  const Complex p = c.stiffness * (1.0 + c.kelvin_voigt * s);
  const Complex k = std::pow(-(s * s + c.damping * s) / p, 0.25);
  const Complex x = k * c.length;
  return (std::sin(x) * std::cosh(x) - std::sinh(x) * std::cos(x)) / (p * k * k * k * (1.0 + std::cos(x) * std::cosh(x)));
}

TEST(BeamTransfer, TheCantileverMatchesItsClosedFormFromSmallToHugeFrequencies) {
  const BeamConfig c = Config(Root::kClamped, Load::kForce, Output::kDisplacement, 1.0);
  const BeamModel model(c);
  // Both bases: |κ| ≤ 1.5 near s = 0, the exponentials beyond (|s| = 1e6 gives |κ| ≈ 100).
  for (const Complex s : {Complex(0.01, 0.02), Complex(0.3, 2.0), Complex(-0.05, 0.5), Complex(0, 10), Complex(2, 300),
                          Complex(0, 1e4), Complex(0, 1e6), Complex(1e5, 1e6)}) {
    const Complex want = CantileverTip(c, s);
    EXPECT_LE(std::abs(G(model, s) - want), 1e-12 * std::abs(want)) << s;
  }
}

TEST(BeamTransfer, IsFiniteAndDecaysAtLargeFrequencies) {
  for (const Root root : {Root::kClamped, Root::kPinned}) {
    for (const Load load : {Load::kForce, Load::kMoment}) {
      const BeamModel model(Config(root, load, Output::kVelocity, 0.7));
      double previous = std::abs(G(model, Complex(0, 1e3)));
      for (const double omega : {1e4, 1e5, 1e6}) {
        const double now = std::abs(G(model, Complex(0, omega)));
        EXPECT_TRUE(std::isfinite(now));
        EXPECT_LT(now, previous) << omega;
        previous = now;
      }
    }
  }
}

TEST(BeamSpectrum, FrequencyRootsAreTheTabulatedOnes) {
  EXPECT_NEAR(FrequencyRoot(Root::kClamped, 1), 1.87510406871196, 1e-13);
  EXPECT_NEAR(FrequencyRoot(Root::kClamped, 2), 4.69409113297418, 1e-13);
  EXPECT_NEAR(FrequencyRoot(Root::kPinned, 1), 3.92660231204792, 1e-13);
  EXPECT_NEAR(FrequencyRoot(Root::kPinned, 2), 7.06858274562873, 1e-13);
  // Toward their asymptotes: cos x = −1/cosh x moves the clamped root by about 2e^{−x}, tan x = tanh x
  // the pinned one by about e^{−2x}.
  for (int j = 3; j < 50; ++j) {
    const double clamped = (j - 0.5) * std::acos(-1.0), pinned = (j + 0.25) * std::acos(-1.0);
    EXPECT_NEAR(FrequencyRoot(Root::kClamped, j), clamped, 2.2 * std::exp(-clamped) + 1e-13) << j;
    EXPECT_NEAR(FrequencyRoot(Root::kPinned, j), pinned, 1.1 * std::exp(-2.0 * pinned) + 1e-13) << j;
  }
}

TEST(BeamSpectrum, TheCantileverTipValueIsTwoOverRootLength) {
  BeamConfig c = Config(Root::kClamped, Load::kForce, Output::kDisplacement, 1.0);
  c.length = 2.5;
  const BeamModel model(c);
  for (int j = 1; j <= 8; ++j) {
    const auto shape = model.Shape(FrequencyRoot(Root::kClamped, j));
    EXPECT_NEAR(shape.at_tip * shape.at_tip, 4.0 / c.length, 1e-12) << j;
  }
}

// Σ_j b_j c_j / (s² + (d + β EI κ⁴) s + EI κ⁴), j from the rigid rotation (pinned) to 400.
struct ModalTerms {
  std::vector<double> residue_numerators, stiffnesses;  // b_j c_j and EI κ_j⁴
};

ModalTerms Modes(const BeamModel& model) {
  const BeamConfig& c = model.config();
  ModalTerms terms;
  for (int j = c.root == Root::kPinned ? 0 : 1; j <= 400; ++j) {
    const double kappa_l = j == 0 ? 0.0 : FrequencyRoot(c.root, j);
    const auto shape = model.Shape(kappa_l);
    terms.residue_numerators.push_back((c.load == Load::kForce ? shape.at_tip : shape.slope_at_tip) * shape.at_sensor);
    terms.stiffnesses.push_back(c.stiffness * std::pow(kappa_l / c.length, 4));
  }
  return terms;
}

Complex ModalSum(const BeamConfig& c, const ModalTerms& terms, Complex s) {
  Complex sum = 0.0;
  for (std::size_t j = 0; j < terms.stiffnesses.size(); ++j) {
    const double k = terms.stiffnesses[j];
    sum += terms.residue_numerators[j] / (s * s + (c.damping + c.kelvin_voigt * k) * s + k);
  }
  return c.output == Output::kVelocity ? s * sum : sum;
}

TEST(BeamTransfer, MatchesTheModalExpansionOfItsOwnShapes) {
  // The truncation after J = 400 modes bounds the difference (absolutely, whatever |G|): the terms
  // |b_j c_j| / (EI κ_j⁴) with |b_j c_j| ≤ 4/ℓ sum to 4ℓ³/(3π⁴ EI J³) ≈ 4e-10 for a force (ℓ = 1.5,
  // EI = 2); the moment's b_j = Y_j'(ℓ) grows like κ_j, so its tail is ~4ℓ²/(2π² EI J²) ≈ 1.4e-6.
  struct Case {
    Root root;
    Load load;
    Output output;
    double sensor, damping, tail;
  };
  for (const Case& k : {Case{Root::kClamped, Load::kForce, Output::kDisplacement, 1.0, 0.1, 1e-9},
                        Case{Root::kClamped, Load::kMoment, Output::kDisplacement, 0.5, 0.1, 2e-6},
                        Case{Root::kPinned, Load::kForce, Output::kDisplacement, 1.0, 0.1, 1e-9},
                        Case{Root::kPinned, Load::kMoment, Output::kVelocity, 0.3, 0.5, 2e-6},
                        Case{Root::kPinned, Load::kForce, Output::kVelocity, 0.8, -0.2, 1e-9}}) {
    BeamConfig c = Config(k.root, k.load, k.output, k.sensor, k.damping);
    c.stiffness = 2.0;
    c.length = 1.5;
    const BeamModel model(c);
    const ModalTerms terms = Modes(model);
    for (const Complex s : {Complex(0.3, 2.0), Complex(0, 5), Complex(-0.05, 0.5), Complex(1, 40)}) {
      const Complex want = ModalSum(c, terms, s);
      EXPECT_LE(std::abs(G(model, s) - want), k.tail + 1e-12 * std::abs(want))
          << static_cast<int>(k.root) << static_cast<int>(k.load) << " s = " << s;
    }
  }
}

TEST(BeamSpectrum, ThePinnedBeamHasItsRotationAtZeroWithTheRigidResidue) {
  const BeamConfig c = Config(Root::kPinned, Load::kForce, Output::kDisplacement, 0.5, 0.4);
  const BeamModel model(c);
  const auto known = model.KnownEigenvalues(3);
  ASSERT_FALSE(known.empty());
  EXPECT_EQ(known.front(), Complex(0.0));
  // G ≈ Y₀(ℓ) Y₀(x₀) / (s (s + d)), Y₀ = √(3/ℓ³) x: s G(s) → 3 ξ₀ / (ℓ d) as s → 0.
  const double s = 1e-9;
  EXPECT_NEAR((s * G(model, s)).real(), 3.0 * 0.5 / (1.0 * 0.4), 1e-7);
  const auto modes = model.UnstableModes();
  ASSERT_EQ(modes.size(), 1u);
  EXPECT_EQ(modes.front().lambda(), Complex(0.0));
  EXPECT_NEAR(modes.front().output_coupling(0) * modes.front().input_coupling(0), 3.0 * 0.5 / 0.4, 1e-13);
}

TEST(BeamSpectrum, AVelocitySensorCannotSeeTheRotationButTheInputStillDrivesIt) {
  const BeamModel model(Config(Root::kPinned, Load::kMoment, Output::kVelocity, 1.0, 0.2));
  const auto modes = model.UnstableModes();
  ASSERT_EQ(modes.size(), 1u);
  EXPECT_EQ(modes.front().output_coupling(0), 0.0);
  EXPECT_NEAR(modes.front().input_coupling(0), std::sqrt(3.0) / 0.2, 1e-13);  // Y₀'(ℓ)/(2·0 + d)
}

TEST(BeamModel, RefusesAPinnedBeamWithoutDampingAndOutOfRangeValues) {
  EXPECT_THROW(BeamModel(Config(Root::kPinned, Load::kForce, Output::kDisplacement, 1.0, 0.0)), InputError);
  EXPECT_THROW(BeamModel(Config(Root::kPinned, Load::kForce, Output::kDisplacement, 1.0, 5e-4)), InputError);
  EXPECT_NO_THROW(BeamModel(Config(Root::kClamped, Load::kForce, Output::kDisplacement, 1.0, 0.0)));
  EXPECT_THROW(BeamModel(Config(Root::kClamped, Load::kForce, Output::kDisplacement, 0.0)), InputError);
  EXPECT_THROW(BeamModel(Config(Root::kClamped, Load::kForce, Output::kDisplacement, 1.5)), InputError);
  EXPECT_THROW(BeamModel(Config(Root::kClamped, Load::kForce, Output::kDisplacement, std::nan(""))), InputError);
}

}  // namespace
}  // namespace pdeode::plugins::beam
