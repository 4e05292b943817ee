#pragma once
// Shared fixtures of the backstepping tests: the test plant of docs/backstepping.md §8, Gauss–Legendre
// quadrature, the plugin configurations the laws cover, closed-loop matrices and eigenvalue matching.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <complex>
#include <vector>

#include "pdeode/synthesis/backstepping.h"
#include "plugins/damped_wave/damped_wave_model.h"
#include "plugins/diffusion/diffusion_model.h"
#include "plugins/transport/transport_model.h"

namespace pdeode::synthesis::bstest {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// docs/backstepping.md §8: A (eigenvalues 0.955, −0.18 ± 0.96i), B, C, K (σ(A+BK) ≈ {−1,−1.5,−2}),
// L (σ(A−LC) ≈ {−2,−2.5,−3}). K, L are given to 9 digits, so the tests compare with σ(A+BK)
// and σ(A−LC) as computed, never with the rounded nominal values.
struct Plant {
  MatrixXd A, B, C, K, L;
};
inline Plant TestPlant() {
  Plant p;
  p.A.resize(3, 3);
  p.A << 0.2, 1.0, 0.0, 0.0, 0.1, 1.0, 0.8, -0.5, 0.3;
  p.B.resize(3, 1);
  p.B << 0.2, 0.5, 1.0;
  p.C.resize(1, 3);
  p.C << 1.0, 0.3, 0.0;
  p.K.resize(1, 3);
  p.K << -3.60228293, -6.43922021, -1.15993331;
  p.L.resize(3, 1);
  p.L << 3.32525101, 15.91582997, 18.97214976;
  return p;
}

// Gauss–Legendre nodes and weights on [a, b] (Golub–Welsch).
struct Quadrature {
  VectorXd x, w;
};
inline Quadrature GaussLegendre(int n, double a, double b) {
  MatrixXd j = MatrixXd::Zero(n, n);
  for (int k = 1; k < n; ++k) {
    const double beta = k / std::sqrt(4.0 * k * k - 1.0);
    j(k, k - 1) = j(k - 1, k) = beta;
  }
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(j);
  Quadrature q{VectorXd(n), VectorXd(n)};
  for (int k = 0; k < n; ++k) {
    q.x(k) = a + (b - a) / 2 * (es.eigenvalues()(k) + 1.0);
    const double v = es.eigenvectors()(0, k);
    q.w(k) = (b - a) / 2 * 2.0 * v * v;
  }
  return q;
}

inline plugins::transport::TransportModel Transport(double length = 1.0, double speed = 1.0,
                                                    double reaction = 0.0) {
  plugins::transport::TransportConfig c;
  c.length = length;
  c.speed = speed;
  c.reaction = reaction;
  return plugins::transport::TransportModel(c);
}

// Krstic's heat setting §2a: Neumann at the ODE end x = 0, Dirichlet input at x = ℓ, y = z(0).
inline plugins::diffusion::DiffusionConfig HeatConfig(double length = 1.0, const char* a = "1") {
  using namespace plugins::diffusion;
  DiffusionConfig c;
  c.length = length;
  c.a = a;
  c.input_end = End::kRight;
  c.input_type = InputType::kValue;
  c.free_end_bc = BoundaryType::kNeumann;
  c.output_type = OutputType::kValue;
  c.output_location = OutputLocation::kFreeEnd;
  return c;
}

// §4: Dirichlet at x = 0, Dirichlet input at ℓ, y = z_x(0).
inline plugins::diffusion::DiffusionConfig NeumannInterconnectionConfig(double length = 1.0) {
  using namespace plugins::diffusion;
  DiffusionConfig c = HeatConfig(length);
  c.free_end_bc = BoundaryType::kDirichlet;
  c.output_type = OutputType::kFlux;
  return c;
}

// §3a: undamped string, free end at x = 0, Dirichlet input, y = z(0).
inline plugins::damped_wave::DampedWaveModel String(double length = 1.0, double speed = 1.0) {
  using namespace plugins::damped_wave;
  DampedWaveConfig c;
  c.length = length;
  c.speed = speed;
  c.damping = 0.0;
  c.left_boundary = LeftBoundary::kFree;
  c.input = InputKind::kDirichlet;
  c.output = OutputKind::kDisplacement;
  return DampedWaveModel(c);
}

// Actuator closed loop: ẇ = E w + F C_h z, ż = A_h z + B_h u, u = K_w w + K_z z.
inline MatrixXd ActuatorClosedLoop(const MatrixXd& e, const MatrixXd& f, const DiscreteSystem& d,
                                   const MatrixXd& k_w, const MatrixXd& k_z) {
  const Eigen::Index n = e.rows(), big_n = d.state_size();
  MatrixXd a(n + big_n, n + big_n);
  const MatrixXd bh = MatrixXd(d.B);
  a << e, f * MatrixXd(d.C), bh * k_w, MatrixXd(d.A) + bh * k_z;
  return a;
}

// Observer error system of the host's observer structure (w̃ = w − ŵ, z̃ = z − ẑ):
//   w̃' = E w̃ + L_w C_h z̃,  z̃' = B_h G w̃ + (A_h + Pi2L C_h) z̃.
inline MatrixXd ObserverErrorSystem(const MatrixXd& e, const MatrixXd& g, const DiscreteSystem& d,
                                    const MatrixXd& l_w, const MatrixXd& pi2l) {
  const Eigen::Index n = e.rows(), big_n = d.state_size();
  MatrixXd a(n + big_n, n + big_n);
  const MatrixXd ch = MatrixXd(d.C);
  a << e, l_w * ch, MatrixXd(d.B) * g, MatrixXd(d.A) + pi2l * ch;
  return a;
}

inline Eigen::VectorXcd Eigs(const MatrixXd& m) {
  return Eigen::EigenSolver<MatrixXd>(m, false).eigenvalues();
}

// Largest distance from each target to the nearest computed eigenvalue.
inline double MatchError(const Eigen::VectorXcd& computed, const Eigen::VectorXcd& targets,
                         bool relative = false) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < targets.size(); ++i) {
    double best = 1e300;
    for (Eigen::Index j = 0; j < computed.size(); ++j) {
      best = std::min(best, std::abs(computed(j) - targets(i)));
    }
    worst = std::max(worst, relative ? best / std::abs(targets(i)) : best);
  }
  return worst;
}

}  // namespace pdeode::synthesis::bstest
