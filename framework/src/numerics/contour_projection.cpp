#include "pdeode/numerics/contour_projection.h"

#include <fmt/format.h>

#include <vector>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "pdeode/core/error.h"

namespace pdeode::numerics {

using Complex = std::complex<double>;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLinkFactor = 0.25;    // eigenvalues closer than this × distance to a are merged
constexpr double kMaxInnerRatio = 0.8;  // a cluster needs ρ_in ≤ 0.8 ρ_out

struct Cluster {
  std::vector<Eigen::Index> members;
};

// Center, ρ_in and ρ_out of a cluster given all eigenvalues.
struct Geometry {
  Complex center;
  double rho_in{0.0};
  double rho_out{0.0};
};

Geometry Measure(const Eigen::VectorXcd& lambda, const std::vector<Eigen::Index>& members,
                 double a) {
  Geometry g;
  Complex sum = 0.0;
  for (Eigen::Index i : members) sum += lambda(i);
  g.center = sum / static_cast<double>(members.size());
  for (Eigen::Index i : members) g.rho_in = std::max(g.rho_in, std::abs(lambda(i) - g.center));
  g.rho_out = g.center.real() - a;
  std::vector<bool> inside(static_cast<size_t>(lambda.size()), false);
  for (Eigen::Index i : members) inside[static_cast<size_t>(i)] = true;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    if (!inside[static_cast<size_t>(i)]) g.rho_out = std::min(g.rho_out, std::abs(lambda(i) - g.center));
  }
  return g;
}

ContourCircle MakeCircle(const Geometry& g, size_t count) {
  ContourCircle c;
  c.center = g.center;
  c.radius = std::sqrt(std::max(g.rho_in, 0.25 * g.rho_out) * g.rho_out);
  c.eigenvalue_count = static_cast<int>(count);
  return c;
}

Eigen::VectorXcd EigenvaluesOf(const Eigen::MatrixXd& e1) {
  if (e1.rows() == 0) return Eigen::VectorXcd(0);
  Eigen::ComplexSchur<Eigen::MatrixXcd> schur(Eigen::MatrixXcd(e1.cast<Complex>()), false);
  if (schur.info() != Eigen::Success) throw DesignError("Schur decomposition of E1 failed");
  return schur.matrixT().diagonal();
}

// The common quadrature: integrand(s, z) returns f(s) for the node s; Q = Σ circles (1/M) Σ_j
// f(s_j)(s_j − c).
ContourProjection Integrate(const std::vector<ContourCircle>& circles,
                            const std::function<Eigen::MatrixXcd(Complex)>& integrand,
                            const ContourOptions& options, const char* what) {
  PDEODE_THROW_UNLESS(options.initial_nodes >= 2 && options.max_nodes >= options.initial_nodes,
                      "{}: contour options need 2 ≤ initial_nodes ≤ max_nodes", what);
  ContourProjection out;
  out.circles = circles;
  Eigen::MatrixXcd sum;       // Σ over circles and nodes of f(s_j)(s_j − c), per current M
  double abs_sum = 0.0;       // Σ ‖f(s_j)‖_F r: the rounding scale
  auto add_nodes = [&](int m_total, int first, int step) {
    for (const ContourCircle& c : circles) {
      for (int j = first; j < m_total; j += step) {
        const double theta = 2.0 * kPi * j / m_total;
        const Complex w = c.radius * Complex(std::cos(theta), std::sin(theta));
        const Eigen::MatrixXcd f = integrand(c.center + w);
        ++out.evaluations;
        if (sum.size() == 0) {
          sum = Eigen::MatrixXcd::Zero(f.rows(), f.cols());
        }
        PDEODE_THROW_UNLESS(f.rows() == sum.rows() && f.cols() == sum.cols(),
                            "{}: G(s) changed size between evaluations", what);
        PDEODE_THROW_UNLESS(f.allFinite(), "{}: G(s) is not finite at s = {}{:+}i", what,
                            (c.center + w).real(), (c.center + w).imag());
        sum += f * w;
        abs_sum += f.norm() * c.radius;
      }
    }
  };
  int m = options.initial_nodes;
  add_nodes(m, 0, 1);
  Eigen::MatrixXcd q_prev = sum / static_cast<double>(m);
  const double eps = std::numeric_limits<double>::epsilon();
  // The trapezoidal rule on a circle converges geometrically, and its estimate falls with every
  // doubling; once it rises again (from 256 nodes on) what is left is the noise of f's own
  // evaluation, which more nodes do not remove. At most kNoiseFloor of the result, that is the
  // answer; more is refused at once rather than after 16,384 nodes.
  constexpr double kNoiseFloor = 1e-8;
  std::vector<double> estimates;
  while (true) {
    if (2 * m > options.max_nodes) {
      const double size = (sum / static_cast<double>(m)).norm();
      throw DesignError(fmt::format(
          "{}: contour quadrature not converged with {} nodes per circle (error estimate {:.3e} against a "
          "result of size {:.3e}, relative tolerance {:.0e}){}",
          what, m, out.error_estimate, size, options.relative_tolerance,
          size < 1e-8 ? ": the PDE's transfer function is nearly zero around the plant's unstable "
                        "eigenvalues, so the PDE barely passes the input at those frequencies"
                      : ""));
    }
    add_nodes(2 * m, 1, 2);  // the odd nodes of the 2M rule; the even ones are the M rule
    m *= 2;
    const Eigen::MatrixXcd q = sum / static_cast<double>(m);
    out.error_estimate = (q - q_prev).norm();
    const double rounding = 100.0 * eps * abs_sum / m;
    q_prev = q;
    estimates.push_back(out.error_estimate);
    const std::size_t k = estimates.size();
    const bool stalled = m >= 256 && k >= 2 && estimates[k - 1] >= estimates[k - 2];
    if (stalled && out.error_estimate > kNoiseFloor * q.norm()) {
      throw DesignError(fmt::format(
          "{}: the contour quadrature stalls at a relative error of {:.1e} with {} nodes per circle: the PDE's "
          "transfer function is evaluated there with about that much noise, so the design would be no more "
          "accurate (a PDE whose time scale differs from the plant's by many orders of magnitude: rescale "
          "pde.parameters, or model the fast part as static)",
          what, out.error_estimate / q.norm(), m));
    }
    if (out.error_estimate <= std::max(options.relative_tolerance * q.norm(), rounding) || stalled) {
      out.nodes_per_circle = m;
      out.value = q.real();
      out.imaginary_part = q.imag().norm();
      if (out.imaginary_part > 1e-6 * std::max(q.norm(), abs_sum / m) + 10.0 * out.error_estimate) {
        throw DesignError(fmt::format(
            "{}: the contour integral is not real (‖Im‖ = {:.3e}); G must satisfy "
            "G(conj s) = conj G(s)",
            what, out.imaginary_part));
      }
      return out;
    }
  }
}

}  // namespace

std::vector<ContourCircle> DesignContour(const Eigen::Ref<const Eigen::VectorXcd>& eigenvalues,
                                         double stable_abscissa) {
  const Eigen::VectorXcd lambda = eigenvalues;
  const double a = stable_abscissa;
  const Eigen::Index n = lambda.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    PDEODE_THROW_UNLESS(lambda(i).real() > a,
                        "the eigenvalue {}{:+}i of E1 is not to the right of the stable abscissa "
                        "{} (σ(E1) must be separated from σ(A))",
                        lambda(i).real(), lambda(i).imag(), a);
  }
  // Single-link clustering by union–find.
  std::vector<Eigen::Index> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](Eigen::Index i) {
    while (parent[static_cast<size_t>(i)] != i) i = parent[static_cast<size_t>(i)];
    return i;
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double reach =
          kLinkFactor * std::min(lambda(i).real() - a, lambda(j).real() - a);
      if (std::abs(lambda(i) - lambda(j)) < reach) parent[static_cast<size_t>(find(i))] = find(j);
    }
  }
  std::vector<std::vector<Eigen::Index>> clusters;
  std::vector<Eigen::Index> root_index(static_cast<size_t>(n), -1);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index r = find(i);
    if (root_index[static_cast<size_t>(r)] < 0) {
      root_index[static_cast<size_t>(r)] = static_cast<Eigen::Index>(clusters.size());
      clusters.emplace_back();
    }
    clusters[static_cast<size_t>(root_index[static_cast<size_t>(r)])].push_back(i);
  }
  std::vector<ContourCircle> circles;
  for (const auto& members : clusters) {
    const Geometry g = Measure(lambda, members, a);
    if (g.rho_in <= kMaxInnerRatio * g.rho_out) {
      circles.push_back(MakeCircle(g, members.size()));
      continue;
    }
    // A long chain of close eigenvalues: fall back to one small circle per eigenvalue.
    for (Eigen::Index i : members) {
      const Geometry gi = Measure(lambda, {i}, a);
      if (!(gi.rho_out > 0.0)) {
        throw DesignError(fmt::format(
            "cannot separate the eigenvalue {}{:+}i of E1 by a contour from the rest of the "
            "spectrum and the stable abscissa {}",
            lambda(i).real(), lambda(i).imag(), a));
      }
      circles.push_back(MakeCircle(gi, 1));
    }
  }
  return circles;
}

ContourProjection ProjectedInputFromTransfer(const Eigen::Ref<const Eigen::MatrixXd>& e1,
                                             const Eigen::Ref<const Eigen::MatrixXd>& f1,
                                             const TransferFunctionCallback& g,
                                             double stable_abscissa,
                                             const ContourOptions& options) {
  const Eigen::Index n1 = e1.rows();
  PDEODE_THROW_UNLESS(e1.cols() == n1 && f1.rows() == n1,
                      "ProjectedInputFromTransfer: E1 is {}x{} and F1 is {}x{}", e1.rows(),
                      e1.cols(), f1.rows(), f1.cols());
  PDEODE_THROW_UNLESS(e1.allFinite() && f1.allFinite(),
                      "ProjectedInputFromTransfer: non-finite E1 or F1");
  PDEODE_THROW_UNLESS(static_cast<bool>(g), "ProjectedInputFromTransfer: no transfer function");
  const Eigen::MatrixXcd e1c = e1.cast<Complex>();
  const Eigen::MatrixXcd f1c = f1.cast<Complex>();
  const Eigen::Index q = f1.cols();
  auto integrand = [&](Complex s) -> Eigen::MatrixXcd {
    const Eigen::MatrixXcd gs = g(s);
    PDEODE_THROW_UNLESS(gs.rows() == q, "ProjectedInputFromTransfer: G(s) has {} rows, F1 has {} "
                        "columns", gs.rows(), q);
    Eigen::MatrixXcd shifted = -e1c;
    shifted.diagonal().array() += s;
    return shifted.partialPivLu().solve(f1c * gs);  // (sI − E1)⁻¹ F1 G(s)
  };
  if (n1 == 0) {
    ContourProjection out;
    out.value = Eigen::MatrixXd::Zero(0, g(Complex(1.0, 0.0)).cols());
    return out;
  }
  return Integrate(DesignContour(EigenvaluesOf(e1), stable_abscissa), integrand, options,
                   "ProjectedInputFromTransfer");
}

ContourProjection ProjectedOutputFromTransfer(const Eigen::Ref<const Eigen::MatrixXd>& e1,
                                              const Eigen::Ref<const Eigen::MatrixXd>& g1,
                                              const TransferFunctionCallback& g,
                                              double stable_abscissa,
                                              const ContourOptions& options) {
  const Eigen::Index n1 = e1.rows();
  PDEODE_THROW_UNLESS(e1.cols() == n1 && g1.cols() == n1,
                      "ProjectedOutputFromTransfer: E1 is {}x{} and G1 is {}x{}", e1.rows(),
                      e1.cols(), g1.rows(), g1.cols());
  PDEODE_THROW_UNLESS(e1.allFinite() && g1.allFinite(),
                      "ProjectedOutputFromTransfer: non-finite E1 or G1");
  PDEODE_THROW_UNLESS(static_cast<bool>(g), "ProjectedOutputFromTransfer: no transfer function");
  const Eigen::MatrixXcd e1c = e1.cast<Complex>();
  const Eigen::MatrixXcd g1c = g1.cast<Complex>();
  const Eigen::Index q = g1.rows();
  auto integrand = [&](Complex s) -> Eigen::MatrixXcd {
    const Eigen::MatrixXcd gs = g(s);
    PDEODE_THROW_UNLESS(gs.cols() == q, "ProjectedOutputFromTransfer: G(s) has {} columns, G1 "
                        "has {} rows", gs.cols(), q);
    Eigen::MatrixXcd shifted = -e1c;
    shifted.diagonal().array() += s;
    // G(s) G1 (sI − E1)⁻¹ = ((sI − E1)ᵀ⁻¹ (G(s) G1)ᵀ)ᵀ
    const Eigen::MatrixXcd left = gs * g1c;
    return shifted.transpose().partialPivLu().solve(left.transpose()).transpose();
  };
  if (n1 == 0) {
    ContourProjection out;
    out.value = Eigen::MatrixXd::Zero(g(Complex(1.0, 0.0)).rows(), 0);
    return out;
  }
  return Integrate(DesignContour(EigenvaluesOf(e1), stable_abscissa), integrand, options,
                   "ProjectedOutputFromTransfer");
}

}  // namespace pdeode::numerics
