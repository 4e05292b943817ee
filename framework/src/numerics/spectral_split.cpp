#include "pdeode/numerics/spectral_split.h"

#include <algorithm>
#include <complex>

#include "pdeode/core/error.h"
#include "pdeode/numerics/dense_sylvester.h"
#include "pdeode/numerics/schur_reorder.h"

namespace pdeode::numerics {

namespace {

double Cond2(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return 1.0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const Eigen::VectorXd& s = svd.singularValues();
  return s(0) / s(s.size() - 1);
}

}  // namespace

SpectralSplit SplitSpectrum(const Eigen::Ref<const Eigen::MatrixXd>& e, double threshold,
                            const SplitSpectrumOptions& options) {
  PDEODE_THROW_UNLESS(e.rows() == e.cols(), "SplitSpectrum: E is {}x{}, not square", e.rows(),
                      e.cols());
  PDEODE_THROW_UNLESS(e.allFinite(), "SplitSpectrum: E has non-finite entries");
  const Eigen::Index n = e.rows();
  const double tol =
      options.tolerance >= 0.0 ? options.tolerance : 1e-8 * std::max(1.0, e.norm());
  const RealInvariantSubspace sub = ComputeRealInvariantSubspace(
      e, [&](std::complex<double> lambda) { return lambda.real() >= threshold - tol; });

  SpectralSplit out;
  out.n1 = sub.basis.cols();
  out.n2 = n - out.n1;
  out.eigenvalues1 = sub.selected_eigenvalues;
  out.eigenvalues2 = sub.other_eigenvalues;
  if (out.n1 == 0 || out.n2 == 0) {
    out.t = Eigen::MatrixXd::Identity(n, n);
    out.t_inv = out.t;
    out.e1 = out.n2 == 0 ? Eigen::MatrixXd(e) : Eigen::MatrixXd(0, 0);
    out.e2 = out.n1 == 0 ? Eigen::MatrixXd(e) : Eigen::MatrixXd(0, 0);
    return out;
  }
  const Eigen::MatrixXd& q1 = sub.basis;
  const Eigen::MatrixXd& q2 = sub.complement;
  const Eigen::MatrixXd e11 = q1.transpose() * e * q1;
  const Eigen::MatrixXd e12 = q1.transpose() * e * q2;
  const Eigen::MatrixXd e22 = q2.transpose() * e * q2;
  // E11 X + X (−E22) = −E12  removes the coupling block.
  const Eigen::MatrixXd x = SolveDenseSylvester(e11, Eigen::MatrixXd(-e22), Eigen::MatrixXd(-e12));
  out.t.resize(n, n);
  out.t << q1, q1 * x + q2;
  out.t_inv.resize(n, n);
  out.t_inv << q1.transpose() - x * q2.transpose(), q2.transpose();
  out.e1 = e11;
  out.e2 = e22;
  out.condition_t = Cond2(out.t);
  return out;
}

}  // namespace pdeode::numerics
