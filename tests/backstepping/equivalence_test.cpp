// Test 3 (docs/backstepping.md §6): with K_N = K e^{ED} (transport) or K Ch_E(D) (heat, Dirichlet
// interconnection) or K Sh_E(D) (Neumann interconnection), the Sylvester law
// u = K_N (w + Π_h z), Π_h from numerics::SolveDiscreteSylvesterActuator (convention
// E Π = Π A_h + F C_h, the negative of docs/backstepping.md §6's Π), coincides with the backstepping law up to
// the discretisation error. Compared: K_w exactly, K_z rows relative to their norm,
// and the action of K_z on smooth profiles (what the laws do to resolved states).
#include <cstdio>

#include "bs_test_util.h"
#include "pdeode/numerics/discrete_sylvester.h"

namespace pdeode::synthesis::bstest {
namespace {

using Law = BacksteppingLaw;

struct Diff {
  double k_w, k_z_row, k_z_smooth;
};

Diff Compare(const PdeModel& model, int n_grid) {
  const Plant p = TestPlant();
  const DiscreteSystem d = model.Discretize(n_grid);
  const BacksteppingDesign bs =
      DesignBackstepping(model, d, p.A, p.B, MatrixXd(), Role::kActuator, p.K);
  const MatrixXd k_n = EquivalentSylvesterGain(bs.law, p.A, p.K, bs.D);
  const auto sol = numerics::SolveDiscreteSylvesterActuator(p.A, d.A, p.B, d.C);
  EXPECT_LT(sol.relative_residual, 1e-10);
  const MatrixXd sylv_kz = k_n * sol.pi;
  const MatrixXd& bs_kw = bs.K_w;
  const MatrixXd& bs_kz = bs.K_z;
  Diff out{};
  out.k_w = (bs_kw - k_n).norm() / k_n.norm();
  out.k_z_row = (bs_kz - sylv_kz).norm() / sylv_kz.norm();
  // Smooth profiles through the "z" profile map (states at their nodes).
  const ProfileMap* pz = nullptr;
  for (const auto& pr : d.profiles) if (pr.name == "z") pz = &pr;
  double worst = 0.0;
  const double len = d.nodes(d.nodes.size() - 1);
  for (int k = 0; k < 4; ++k) {
    Eigen::VectorXd f(d.nodes.size());
    for (Eigen::Index j = 0; j < f.size(); ++j) f(j) = std::cos(k * 1.3 * d.nodes(j) / len) + 0.5 * k * d.nodes(j);
    // State with these node values (transposed selection map).
    const Eigen::VectorXd z = MatrixXd(pz->map).transpose() * f;
    const double a = (bs_kz * z)(0, 0), b = (sylv_kz * z)(0, 0);
    worst = std::max(worst, std::abs(a - b) / (sylv_kz.row(0).cwiseAbs().sum() * f.cwiseAbs().maxCoeff()));
  }
  out.k_z_smooth = worst;
  return out;
}

TEST(SylvesterEquivalence, Transport) {
  const auto model = Transport();
  const Diff d1 = Compare(model, 100), d2 = Compare(model, 200);
  std::printf("transport §6: K_w %.1e; K_z rows %.2e (N=100) %.2e (N=200); smooth %.2e, %.2e\n",
              d2.k_w, d1.k_z_row, d2.k_z_row, d1.k_z_smooth, d2.k_z_smooth);
  EXPECT_LT(d2.k_w, 1e-12);
  // The upwind2 scheme's discrete Π_h differs from the trapezoid kernel in a boundary layer at
  // the ends (its one-sided stencils): the rows agree only to O(√h) in the 2-norm (observed
  // 3.6e-2 -> 2.5e-2). Their action on smooth profiles agrees to O(h²) (9.5e-5 -> 2.4e-5) since
  // the input node's quadrature term is extrapolated (docs/backstepping.md §7); with the old
  // algebraic loop it was O(h) (2.4e-3 -> 1.2e-3).
  EXPECT_LT(d2.k_z_row, 0.1);
  EXPECT_LT(d2.k_z_row, 0.8 * d1.k_z_row);
  EXPECT_LT(d2.k_z_smooth, 5e-5);
  EXPECT_LT(d2.k_z_smooth, 0.3 * d1.k_z_smooth);
}

TEST(SylvesterEquivalence, HeatDirichletInterconnection) {
  const plugins::diffusion::DiffusionModel model(HeatConfig());
  const Diff d1 = Compare(model, 100), d2 = Compare(model, 300);
  std::printf("heat §6: K_w %.1e; K_z rows %.2e (N=100) %.2e (N=300); smooth %.2e, %.2e\n", d2.k_w,
              d1.k_z_row, d2.k_z_row, d1.k_z_smooth, d2.k_z_smooth);
  EXPECT_LT(d2.k_w, 1e-12);
  // Symmetric second-order scheme, Sh(0) = 0 (no loop): O(h²) (observed 2.3e-5 -> 2.6e-6).
  EXPECT_LT(d2.k_z_row, 1e-5);
  EXPECT_LT(d2.k_z_row, 0.2 * d1.k_z_row);
  EXPECT_LT(d2.k_z_smooth, 1e-5);
}

TEST(SylvesterEquivalence, HeatNeumannInterconnection) {
  const plugins::diffusion::DiffusionModel model(NeumannInterconnectionConfig());
  const Diff d1 = Compare(model, 100), d2 = Compare(model, 300);
  std::printf("heat §4/§6: K_w %.1e; K_z rows %.2e (N=100) %.2e (N=300); smooth %.2e, %.2e\n",
              d2.k_w, d1.k_z_row, d2.k_z_row, d1.k_z_smooth, d2.k_z_smooth);
  EXPECT_LT(d2.k_w, 1e-12);
  // C_h is the one-sided three-point z_x(0): Π_h has an O(1) boundary layer at x = 0 of width
  // O(h), so the rows agree to O(√h) in the 2-norm (observed 9.4e-2 -> 5.5e-2) and on smooth
  // profiles to O(h) (1.1e-2 -> 3.8e-3). The closed-loop spectrum (spectrum_test) is O(h²).
  EXPECT_LT(d2.k_z_row, 0.1);
  EXPECT_LT(d2.k_z_row, 0.8 * d1.k_z_row);
  EXPECT_LT(d2.k_z_smooth, 6e-3);
  EXPECT_LT(d2.k_z_smooth, 0.5 * d1.k_z_smooth);
}

}  // namespace
}  // namespace pdeode::synthesis::bstest
