#pragma once
// Shared helpers of the numerics tests: independent reference computations (Kronecker-form
// Sylvester solves), deterministic random matrices, eigenvalue comparison.

#include <Eigen/Dense>

#include <algorithm>
#include <complex>
#include <random>
#include <vector>

namespace pdeode::numerics::testing {

using Complex = std::complex<double>;

inline Eigen::MatrixXd Kron(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  Eigen::MatrixXd out(a.rows() * b.rows(), a.cols() * b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      out.block(i * b.rows(), j * b.cols(), b.rows(), b.cols()) = a(i, j) * b;
    }
  }
  return out;
}

// Π (n1 × N) with E1 Π = Π A + Q, by the dense Kronecker form
// (I_N ⊗ E1 − Aᵀ ⊗ I_n1) vec Π = vec Q  (column-major vec).
inline Eigen::MatrixXd KroneckerActuator(const Eigen::MatrixXd& e1, const Eigen::MatrixXd& a,
                                         const Eigen::MatrixXd& q) {
  const Eigen::Index n1 = e1.rows(), n = a.rows();
  const Eigen::MatrixXd m = Kron(Eigen::MatrixXd::Identity(n, n), e1) -
                            Kron(a.transpose(), Eigen::MatrixXd::Identity(n1, n1));
  const Eigen::VectorXd vq = Eigen::Map<const Eigen::VectorXd>(q.data(), q.size());
  const Eigen::VectorXd v = m.fullPivLu().solve(vq);
  return Eigen::Map<const Eigen::MatrixXd>(v.data(), n1, n);
}

// Π (N × n1) with Π E1 = A Π + Q, by (E1ᵀ ⊗ I_N − I_n1 ⊗ A) vec Π = vec Q.
inline Eigen::MatrixXd KroneckerSensor(const Eigen::MatrixXd& e1, const Eigen::MatrixXd& a,
                                       const Eigen::MatrixXd& q) {
  const Eigen::Index n1 = e1.rows(), n = a.rows();
  const Eigen::MatrixXd m = Kron(e1.transpose(), Eigen::MatrixXd::Identity(n, n)) -
                            Kron(Eigen::MatrixXd::Identity(n1, n1), a);
  const Eigen::VectorXd vq = Eigen::Map<const Eigen::VectorXd>(q.data(), q.size());
  const Eigen::VectorXd v = m.fullPivLu().solve(vq);
  return Eigen::Map<const Eigen::MatrixXd>(v.data(), n, n1);
}

inline Eigen::MatrixXd RandomMatrix(Eigen::Index rows, Eigen::Index cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

inline Eigen::MatrixXd RandomOrthogonal(Eigen::Index n, unsigned seed) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(RandomMatrix(n, n, seed));
  return qr.householderQ();
}

// Largest distance from an element of `a` to its nearest unused element of `b` (greedy match).
inline double SpectrumDistance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  if (a.size() != b.size()) return 1e300;
  std::vector<bool> used(static_cast<size_t>(b.size()), false);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    double best = 1e300;
    Eigen::Index arg = -1;
    for (Eigen::Index j = 0; j < b.size(); ++j) {
      if (used[static_cast<size_t>(j)]) continue;
      const double d = std::abs(a(i) - b(j));
      if (d < best) {
        best = d;
        arg = j;
      }
    }
    used[static_cast<size_t>(arg)] = true;
    worst = std::max(worst, best);
  }
  return worst;
}

inline Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXd& m) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(m, false).eigenvalues();
}

inline Eigen::VectorXcd Poles(std::initializer_list<Complex> p) {
  Eigen::VectorXcd v(static_cast<Eigen::Index>(p.size()));
  Eigen::Index i = 0;
  for (const Complex& z : p) v(i++) = z;
  return v;
}

}  // namespace pdeode::numerics::testing
