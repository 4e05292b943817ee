// Test 4: configurations no law covers are refused with a DesignError that says why; plus the
// identification of D and the gains' shapes.
#include <gmock/gmock.h>

#include "bs_test_util.h"
#include "pdeode/core/error.h"
#include "pdeode/synthesis/sylvester_design.h"

namespace pdeode::synthesis::bstest {
namespace {

using Law = BacksteppingLaw;
using ::testing::HasSubstr;

template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const DesignError& e) {
    return e.what();
  }
  return "(no DesignError)";
}

TEST(Refusal, Example51NeumannInputRod) {
  // The paper's Example 5.1: Neumann–Neumann rod, flux input: zero eigenvalue, not §2a.
  const plugins::diffusion::DiffusionModel model(plugins::diffusion::DiffusionConfig{});
  const Plant p = TestPlant();
  const DiscreteSystem d = model.Discretize(50);
  const std::string msg = ErrorOf([&] {
    DesignBackstepping(model, d, p.A, p.B, MatrixXd(), Role::kActuator, p.K);
  });
  EXPECT_THAT(msg, HasSubstr("Re >= 0"));
}

TEST(Refusal, HeatWithFluxInputIsNotCovered) {
  // Neumann free end, flux input: G = 1/(√s sinh(√s ℓ))·... matches no law.
  auto cfg = HeatConfig();
  cfg.input_type = plugins::diffusion::InputType::kFlux;
  cfg.r = "-1";  // no zero eigenvalue, so the refusal comes from the identification
  const plugins::diffusion::DiffusionModel model(cfg);
  const std::string msg = ErrorOf([&] { IdentifyConfiguration(model, Law::kAuto); });
  EXPECT_THAT(msg, HasSubstr("not one a backstepping law"));
  EXPECT_THAT(msg, HasSubstr("Example 5.1"));
}

TEST(Refusal, SameTransferFunctionOtherBoundaryConditions) {
  // z(0) = 0, flux input z_x(ℓ) = u, flux output z_x(0): G(s) = 1/cosh(√s ℓ) exactly as in
  // §2a, but the boundary conditions are not §2a's; the discrete structure gives it away.
  auto cfg = HeatConfig();
  cfg.input_type = plugins::diffusion::InputType::kFlux;
  cfg.free_end_bc = plugins::diffusion::BoundaryType::kDirichlet;
  cfg.output_type = plugins::diffusion::OutputType::kFlux;
  const plugins::diffusion::DiffusionModel model(cfg);
  EXPECT_EQ(IdentifyConfiguration(model, Law::kAuto).law, Law::kHeat);
  const Plant p = TestPlant();
  EXPECT_THAT(ErrorOf([&] {
                DesignBackstepping(model, model.Discretize(40), p.A, p.B, MatrixXd(),
                                   Role::kActuator, p.K);
              }),
              HasSubstr("not a Dirichlet (value) input"));
}

TEST(Refusal, TransportWithReaction) {
  const auto model = Transport(1.0, 1.0, 0.4);
  EXPECT_THAT(ErrorOf([&] { IdentifyConfiguration(model, Law::kAuto); }),
              HasSubstr("not one a backstepping law"));
}

TEST(Refusal, AbsorbingStringOfExample52IsNotTheDelayLine) {
  // Example 5.2's string has G(s) = e^{−s}, a pure delay, but its state is a wave state.
  plugins::damped_wave::DampedWaveConfig cfg;  // defaults: damped end k = 1, Dirichlet input
  const plugins::damped_wave::DampedWaveModel model(cfg);
  EXPECT_EQ(IdentifyConfiguration(model, Law::kAuto).law, Law::kTransport);
  const Plant p = TestPlant();
  const DiscreteSystem d = model.Discretize(40);
  EXPECT_THAT(ErrorOf([&] {
                DesignBackstepping(model, d, p.A, p.B, p.C, Role::kSensor, p.L);
              }),
              HasSubstr("no profile 'z'"));
}

TEST(Refusal, ExplicitLawMustMatch) {
  const auto model = Transport();
  EXPECT_THAT(ErrorOf([&] { IdentifyConfiguration(model, Law::kHeat); }),
              HasSubstr("heat G(s) = 1/cosh(sqrt(s) D)"));
}

TEST(Refusal, RolesWithoutObserver) {
  const Plant p = TestPlant();
  const plugins::diffusion::DiffusionModel neumann(NeumannInterconnectionConfig());
  EXPECT_THAT(ErrorOf([&] {
                DesignBackstepping(neumann, neumann.Discretize(40), p.A, p.B, p.C, Role::kSensor, p.L);
              }),
              HasSubstr("Neumann interconnection"));
  const auto string = String();
  EXPECT_THAT(ErrorOf([&] {
                DesignBackstepping(string, string.Discretize(40), p.A, p.B, p.C, Role::kSensor, p.L);
              }),
              HasSubstr("dY/dt"));
}

TEST(Refusal, NonHurwitzGainsAndSignConvention) {
  const Plant p = TestPlant();
  const auto model = Transport();
  const DiscreteSystem d = model.Discretize(40);
  EXPECT_THAT(ErrorOf([&] {
                DesignBackstepping(model, d, p.A, p.B, MatrixXd(), Role::kActuator, -p.K);
              }),
              HasSubstr("not Hurwitz"));
  // The Sylvester code's sign (E + L G Hurwitz) is refused with a hint.
  EXPECT_THAT(ErrorOf([&] { DesignBackstepping(model, d, p.A, p.B, p.C, Role::kSensor, -p.L); }),
              HasSubstr("pass -L"));
}

TEST(Identification, LengthsFromTheTransferFunction) {
  EXPECT_NEAR(IdentifyConfiguration(Transport(3.0, 2.0), Law::kAuto).D, 1.5, 1e-12);
  const auto heat = IdentifyConfiguration(plugins::diffusion::DiffusionModel(HeatConfig(2.0, "4")), Law::kAuto);
  EXPECT_EQ(heat.law, Law::kHeat);
  EXPECT_NEAR(heat.D, 1.0, 1e-9);
  const auto neu = IdentifyConfiguration(plugins::diffusion::DiffusionModel(NeumannInterconnectionConfig(1.5)), Law::kAuto);
  EXPECT_EQ(neu.law, Law::kHeatNeumannInterconnection);
  EXPECT_NEAR(neu.D, 1.5, 1e-9);
  const auto str = IdentifyConfiguration(String(2.0, 0.5), Law::kAuto);
  EXPECT_EQ(str.law, Law::kString);
  EXPECT_NEAR(str.D, 4.0, 1e-9);
}

TEST(Laws, HandTheHostGainsOnItsDiscreteState) {
  const Plant p = TestPlant();
  const auto model = Transport();
  const DiscreteSystem d = model.Discretize(60);
  const auto act = DesignBackstepping(model, d, p.A, p.B, MatrixXd(), Role::kActuator, p.K);
  EXPECT_EQ(act.K_w.rows(), 1);
  EXPECT_EQ(act.K_w.cols(), p.A.rows());
  EXPECT_EQ(act.K_z.cols(), d.state_size());
  const auto obs = DesignBackstepping(model, d, p.A, p.B, p.C, Role::kSensor, p.L);
  EXPECT_EQ(obs.Pi2L.rows(), d.state_size());
  EXPECT_EQ(obs.L_w.rows(), 3);
}

}  // namespace
}  // namespace pdeode::synthesis::bstest
