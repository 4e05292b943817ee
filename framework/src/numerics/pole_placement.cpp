#include "pdeode/numerics/pole_placement.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/numerics/pbh.h"
#include "pdeode/numerics/schur_reorder.h"

namespace pdeode::numerics {

using Complex = std::complex<double>;

namespace {

struct Context {
  bool dual{false};  // observer design: words in messages refer to (C, A)
};

// Checks conjugate closure and orders the poles: reals first (imaginary part set to 0), then
// pairs (p, conj p) with Im p > 0, partners made exact conjugates.
std::vector<Complex> CanonicalPoles(const Eigen::VectorXcd& poles, double tol) {
  const Eigen::Index n = poles.size();
  std::vector<Complex> reals, pairs;
  std::vector<bool> used(static_cast<size_t>(n), false);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Complex p = poles(i);
    PDEODE_THROW_UNLESS(std::isfinite(p.real()) && std::isfinite(p.imag()),
                        "pole placement: pole {} is not finite", i);
    if (std::abs(p.imag()) <= tol * std::max(1.0, std::abs(p))) {
      reals.emplace_back(p.real(), 0.0);
      used[static_cast<size_t>(i)] = true;
    }
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (used[static_cast<size_t>(i)] || poles(i).imag() < 0.0) continue;
    used[static_cast<size_t>(i)] = true;
    Eigen::Index best = -1;
    double best_dist = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < n; ++j) {
      if (used[static_cast<size_t>(j)]) continue;
      const double d = std::abs(poles(j) - std::conj(poles(i)));
      if (d < best_dist) {
        best_dist = d;
        best = j;
      }
    }
    if (best < 0 || best_dist > tol * std::max(1.0, std::abs(poles(i)))) {
      throw DesignError(fmt::format(
          "pole placement: the requested pole {}{:+}i has no complex-conjugate partner; the "
          "poles of a real closed loop must be closed under conjugation",
          poles(i).real(), poles(i).imag()));
    }
    used[static_cast<size_t>(best)] = true;
    pairs.push_back(poles(i));
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!used[static_cast<size_t>(i)]) {
      throw DesignError(fmt::format(
          "pole placement: the requested pole {}{:+}i has no complex-conjugate partner; the "
          "poles of a real closed loop must be closed under conjugation",
          poles(i).real(), poles(i).imag()));
    }
  }
  std::vector<Complex> out = reals;
  for (const Complex& p : pairs) {
    out.push_back(p);
    out.push_back(std::conj(p));
  }
  return out;
}

int MaxMultiplicity(const std::vector<Complex>& poles, double tol) {
  int best = 0;
  for (const Complex& p : poles) {
    int count = 0;
    for (const Complex& q : poles) count += std::abs(p - q) <= tol * std::max(1.0, std::abs(p));
    best = std::max(best, count);
  }
  return best;
}

// Schur deflation for one input (see the header). Returns k (1 × n) with σ(A + b k) = poles.
Eigen::RowVectorXd SchurSingleInput(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                    const std::vector<Complex>& poles) {
  const Eigen::Index n = a.rows();
  Eigen::ComplexSchur<Eigen::MatrixXcd> schur(Eigen::MatrixXcd(a.cast<Complex>()), true);
  if (schur.info() != Eigen::Success) throw DesignError("pole placement: Schur form failed");
  Eigen::MatrixXcd t = schur.matrixT();
  Eigen::MatrixXcd u = schur.matrixU();
  const Eigen::VectorXcd bc = b.cast<Complex>();
  Eigen::RowVectorXcd k = Eigen::RowVectorXcd::Zero(n);
  std::vector<bool> assigned(static_cast<size_t>(n), false);
  const double scale = std::max(1.0, a.norm() + b.norm());
  for (const Complex& lambda : poles) {
    Eigen::Index p = n - 1;
    while (p >= 0 && assigned[static_cast<size_t>(p)]) --p;
    PDEODE_DEMAND(p >= 0);
    for (Eigen::Index j = p; j + 1 < n; ++j) {
      SwapAdjacentSchurEntries(t, u, j);
      std::vector<bool>::swap(assigned[static_cast<size_t>(j)], assigned[static_cast<size_t>(j + 1)]);
    }
    // e_nᵀ is a left eigenvector of T, so β = e_nᵀ U* b ≠ 0 by controllability (PBH).
    const Eigen::VectorXcd bt = u.adjoint() * bc;
    const Complex beta = bt(n - 1);
    const Complex mu = t(n - 1, n - 1);
    if (!(std::abs(beta) > 1e-13 * scale)) {
      throw DesignError(fmt::format(
          "pole placement: the eigenvalue {}{:+}i cannot be moved (|β| = {:.3e})", mu.real(),
          mu.imag(), std::abs(beta)));
    }
    const Complex kt = (lambda - mu) / beta;
    t.col(n - 1) += bt * kt;  // only the last column changes: T stays triangular
    t(n - 1, n - 1) = lambda;
    k += kt * u.col(n - 1).adjoint();
    assigned[static_cast<size_t>(n - 1)] = true;
  }
  // With one input the assigning gain is unique, so the complex computation returns the real K;
  // an imaginary part beyond rounding means the placement lost every digit (poles far from σ(A)
  // relative to the input's reach: K grows like the product of the distances).
  const double imaginary = k.imag().norm() / std::max(1.0, k.norm());
  if (!(imaginary <= 1e-6)) {
    std::string requested;
    for (const Complex& lambda : poles) {
      requested += requested.empty() ? "" : ", ";
      requested += lambda.imag() == 0.0 ? fmt::format("{:.6g}", lambda.real())
                                        : fmt::format("{:.6g}{:+.6g}i", lambda.real(), lambda.imag());
    }
    throw DesignError(fmt::format(
        "pole placement: the requested poles {{{}}} cannot be placed reliably: the gain (|K| = {:.3e}) "
        "lost its accuracy (relative imaginary part {:.1e} of a gain that must be real); choose poles "
        "nearer to the open-loop eigenvalues, or use lqr",
        requested, k.norm(), imaginary));
  }
  return k.real();
}

double ColumnNormalizedCondition(const Eigen::MatrixXcd& v) {
  Eigen::MatrixXcd w = v;
  for (Eigen::Index j = 0; j < w.cols(); ++j) {
    const double nj = w.col(j).norm();
    if (nj > 0.0) w.col(j) /= nj;
  }
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(w);
  const Eigen::VectorXd& s = svd.singularValues();
  if (s.size() == 0) return 1.0;
  const double smin = s(s.size() - 1);
  return smin > 0.0 ? s(0) / smin : std::numeric_limits<double>::infinity();
}

// Real eigenvector matrix of KNV0: a real pole owns one column, a pair (λ, λ̄) two: Re x, Im x.
struct Slot {
  Complex lambda;
  bool pair{false};
  Eigen::Index column{0};
  Eigen::MatrixXcd basis;  // n × r orthonormal basis of S_λ = ker U1ᵀ(A − λI)
};

double UnitColumnDet(const Eigen::MatrixXd& x) {
  Eigen::MatrixXd w = x;
  for (Eigen::Index j = 0; j < w.cols(); ++j) {
    const double nj = w.col(j).norm();
    if (nj == 0.0) return 0.0;
    w.col(j) /= nj;
  }
  return std::abs(w.partialPivLu().determinant());
}

Eigen::MatrixXd RemoveColumns(const Eigen::MatrixXd& x, Eigen::Index first, Eigen::Index count) {
  Eigen::MatrixXd out(x.rows(), x.cols() - count);
  out << x.leftCols(first), x.rightCols(x.cols() - first - count);
  return out;
}

// KNV method 0 on B (n × r, full column rank). Returns Ks (r × n) with σ(A + B Ks) = poles.
Eigen::MatrixXd Knv0(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                     const std::vector<Complex>& poles, int max_iterations, int& iterations,
                     double& condition) {
  const Eigen::Index n = a.rows();
  const Eigen::Index r = b.cols();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr_b(b);
  const Eigen::MatrixXd q_b = qr_b.householderQ();
  const Eigen::MatrixXd u0 = q_b.leftCols(r);
  const Eigen::MatrixXd u1 = q_b.rightCols(n - r);
  const Eigen::MatrixXd z = qr_b.matrixQR().topRows(r).triangularView<Eigen::Upper>();

  std::vector<Slot> slots;
  Eigen::Index col = 0;
  for (size_t i = 0; i < poles.size(); ++i) {
    Slot s;
    s.lambda = poles[i];
    s.pair = poles[i].imag() != 0.0;
    s.column = col;
    if (n == r) {
      s.basis = Eigen::MatrixXcd::Identity(n, n);
    } else {
      // ker M = (range Mᴴ)⊥ with M = U1ᵀ(A − λI), of full row rank n − r by controllability.
      if (s.pair) {
        Eigen::MatrixXcd m = (u1.transpose() * a).cast<Complex>();
        m -= s.lambda * u1.transpose().cast<Complex>();
        Eigen::HouseholderQR<Eigen::MatrixXcd> qr_m(m.adjoint());
        const Eigen::MatrixXcd q_m = qr_m.householderQ();
        s.basis = q_m.rightCols(r);
      } else {  // real λ: a real basis, so that the eigenvector stays real
        const Eigen::MatrixXd m = u1.transpose() * a - s.lambda.real() * u1.transpose();
        Eigen::HouseholderQR<Eigen::MatrixXd> qr_m(m.transpose());
        const Eigen::MatrixXd q_m = qr_m.householderQ();
        s.basis = q_m.rightCols(r).cast<Complex>();
      }
    }
    col += s.pair ? 2 : 1;
    slots.push_back(std::move(s));
    if (poles[i].imag() != 0.0) ++i;  // skip the conjugate partner
  }
  PDEODE_DEMAND(col == n);

  // Deterministic pseudo-random start: distinct vectors for repeated poles.
  std::mt19937 rng(20240607u);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto random_vec = [&]() {
    Eigen::VectorXcd y(r);
    for (Eigen::Index i = 0; i < r; ++i) y(i) = Complex(normal(rng), normal(rng));
    return y;
  };
  Eigen::MatrixXd x(n, n);
  auto set_slot = [&](const Slot& s, const Eigen::VectorXcd& v) {
    if (s.pair) {
      const Eigen::VectorXcd w = v / v.norm();
      x.col(s.column) = w.real();
      x.col(s.column + 1) = w.imag();
    } else {
      x.col(s.column) = v.real() / v.real().norm();
    }
  };
  for (const Slot& s : slots) {
    Eigen::VectorXcd y = random_vec();
    if (!s.pair) y = y.real().cast<Complex>();
    set_slot(s, s.basis * y);
  }

  double measure = UnitColumnDet(x);
  iterations = 0;
  for (int sweep = 0; sweep < max_iterations; ++sweep) {
    ++iterations;
    const double before = measure;
    for (const Slot& s : slots) {
      const Eigen::Index width = s.pair ? 2 : 1;
      const Eigen::MatrixXd rest = RemoveColumns(x, s.column, width);
      Eigen::HouseholderQR<Eigen::MatrixXd> qr_x(rest);
      const Eigen::MatrixXd q_x = qr_x.householderQ();
      const Eigen::MatrixXd perp = q_x.rightCols(width);  // ⟂ the other columns
      const Eigen::MatrixXd saved = x.middleCols(s.column, width);
      if (!s.pair) {
        // det is linear in this column: the projection of perp onto S_λ maximises it.
        const Eigen::VectorXd v = (s.basis.real() * (s.basis.real().transpose() * perp.col(0)));
        if (v.norm() <= 1e-14) continue;
        x.col(s.column) = v / v.norm();
        measure = UnitColumnDet(x);
        continue;
      }
      double best = UnitColumnDet(x);
      Eigen::MatrixXd best_cols = saved;
      for (double sign : {1.0, -1.0}) {
        const Eigen::VectorXcd target =
            perp.col(0).cast<Complex>() + Complex(0.0, sign) * perp.col(1).cast<Complex>();
        const Eigen::VectorXcd v = s.basis * (s.basis.adjoint() * target);
        if (v.norm() <= 1e-14) continue;
        set_slot(s, v);
        const double m = UnitColumnDet(x);
        if (m > best) {
          best = m;
          best_cols = x.middleCols(s.column, 2);
        }
      }
      x.middleCols(s.column, 2) = best_cols;
      measure = best;
    }
    if (measure - before <= 1e-10 * std::max(measure, 1e-300)) break;
  }

  // Λ in the real block form matching x: A_cl [Re v, Im v] = [Re v, Im v] [[α, β], [−β, α]].
  Eigen::MatrixXd lambda = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXcd v_complex(n, n);
  for (const Slot& s : slots) {
    const Eigen::Index c = s.column;
    if (!s.pair) {
      lambda(c, c) = s.lambda.real();
      v_complex.col(c) = x.col(c).cast<Complex>();
    } else {
      lambda(c, c) = lambda(c + 1, c + 1) = s.lambda.real();
      lambda(c, c + 1) = s.lambda.imag();
      lambda(c + 1, c) = -s.lambda.imag();
      const Eigen::VectorXcd w =
          x.col(c).cast<Complex>() + Complex(0.0, 1.0) * x.col(c + 1).cast<Complex>();
      v_complex.col(c) = w;
      v_complex.col(c + 1) = w.conjugate();
    }
  }
  condition = ColumnNormalizedCondition(v_complex);
  if (!std::isfinite(condition) || condition > 1e12) return {};
  // M = X Λ X⁻¹ = ((Xᵀ)⁻¹ (X Λ)ᵀ)ᵀ;  B Ks = M − A  ⇒  Ks = Z⁻¹ U0ᵀ (M − A).
  const Eigen::MatrixXd m = x.transpose().partialPivLu().solve((x * lambda).transpose()).transpose();
  return z.triangularView<Eigen::Upper>().solve(u0.transpose() * (m - a));
}

// Matches achieved eigenvalues to requested ones greedily (nearest first).
Eigen::VectorXcd MatchEigenvalues(const Eigen::VectorXcd& achieved,
                                  const std::vector<Complex>& requested, double& max_error) {
  const Eigen::Index n = achieved.size();
  std::vector<bool> used(static_cast<size_t>(n), false);
  Eigen::VectorXcd out(n);
  max_error = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Index best = -1;
    double best_dist = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < n; ++j) {
      if (used[static_cast<size_t>(j)]) continue;
      const double d = std::abs(achieved(j) - requested[static_cast<size_t>(i)]);
      if (d < best_dist) {
        best_dist = d;
        best = j;
      }
    }
    if (best < 0) {  // every distance inf or NaN (a pole of 1e155 overflows |λ − p|): no match
      max_error = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < n; ++j) {
        if (!used[static_cast<size_t>(j)]) best = j;
      }
    } else {
      max_error = std::max(max_error, best_dist);
    }
    used[static_cast<size_t>(best)] = true;
    out(i) = achieved(best);
  }
  return out;
}

PolePlacement Place(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                    const Eigen::VectorXcd& poles_in, const PolePlacementOptions& options,
                    const Context& ctx) {
  const Eigen::Index n = a.rows();
  const char* pair_name = ctx.dual ? "(C, A)" : "(A, B)";
  PDEODE_THROW_UNLESS(a.cols() == n && b.rows() == n,
                      "pole placement: A is {}x{} and {} is {}x{}", a.rows(), a.cols(),
                      ctx.dual ? "Cᵀ" : "B", b.rows(), b.cols());
  PDEODE_THROW_UNLESS(poles_in.size() == n, "pole placement: {} poles requested for order {}",
                      poles_in.size(), n);
  PDEODE_THROW_UNLESS(a.allFinite() && b.allFinite(), "pole placement: non-finite input");
  const std::vector<Complex> poles = CanonicalPoles(poles_in, options.pole_tolerance);
  PolePlacement out;
  out.requested = Eigen::Map<const Eigen::VectorXcd>(poles.data(), n);
  out.gain = Eigen::MatrixXd::Zero(b.cols(), n);
  if (n == 0) {
    out.method = "none";
    return out;
  }

  // PBH test at every eigenvalue of A.
  const PbhMarginResult pbh = PbhMargins(a, b);
  const double pbh_tol = options.controllability_tolerance * pbh.scale;
  if (pbh.min_margin <= pbh_tol) {
    const Complex mu = pbh.eigenvalues(pbh.weakest);
    throw DesignError(fmt::format(
        "pole placement: {} is {} at the eigenvalue {:.6g}{:+.6g}i (PBH margin {:.3e} ≤ {:.3e}); "
        "that eigenvalue cannot be moved",
        pair_name, ctx.dual ? "unobservable" : "uncontrollable", mu.real(), mu.imag(),
        pbh.min_margin, pbh_tol));
  }

  // Independent input directions: B P = [B_r, …], rank r.
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> rank_qr(b);
  rank_qr.setThreshold(1e-12);
  const Eigen::Index r = rank_qr.rank();
  PDEODE_DEMAND(r >= 1);  // else PBH would have failed
  const Eigen::MatrixXd select =
      Eigen::MatrixXd(rank_qr.colsPermutation()).leftCols(r);  // m × r
  const Eigen::MatrixXd br = b * select;

  Eigen::MatrixXd ks;  // r × n
  const int multiplicity = MaxMultiplicity(poles, options.pole_tolerance);
  if (r >= 2 && multiplicity <= r) {
    double cond = 0.0;
    ks = Knv0(a, br, poles, options.max_iterations, out.iterations, cond);
    if (ks.size() != 0) out.method = "KNV0";
  }
  if (ks.size() == 0) {
    // Single input, or reduce to one: K = K0 + g k with (A + B K0, B g) controllable.
    std::mt19937 rng(7u);
    std::normal_distribution<double> normal(0.0, 1.0);
    const double gain_scale = (a.norm() + 1.0) / std::max(br.norm(), 1e-300);
    for (int attempt = 0; attempt < static_cast<int>(r) + 20 && ks.size() == 0; ++attempt) {
      Eigen::VectorXd g = Eigen::VectorXd::Zero(r);
      Eigen::MatrixXd k0 = Eigen::MatrixXd::Zero(r, n);
      if (attempt < r) {
        g(attempt) = 1.0;
      } else {
        for (Eigen::Index i = 0; i < r; ++i) g(i) = normal(rng);
        if (attempt >= r + 5) {
          for (Eigen::Index i = 0; i < k0.size(); ++i) k0.data()[i] = gain_scale * normal(rng);
        }
      }
      const Eigen::MatrixXd a0 = a + br * k0;
      const Eigen::VectorXd b0 = br * g;
      const PbhMarginResult m = PbhMargins(a0, b0);
      if (m.min_margin <= options.controllability_tolerance * m.scale * 10.0) continue;
      ks = k0 + g * SchurSingleInput(a0, b0, poles);
    }
    if (ks.size() == 0) {
      throw DesignError(fmt::format(
          "pole placement: found no single-input reduction of {} for poles of multiplicity {} > "
          "rank {} of the input matrix",
          pair_name, multiplicity, r));
    }
    out.method = "Schur";
  }
  out.gain = select * ks;
  const Eigen::MatrixXd closed = a + b * out.gain;
  Eigen::EigenSolver<Eigen::MatrixXd> eig(closed, true);
  out.achieved = MatchEigenvalues(eig.eigenvalues(), poles, out.max_pole_error);
  out.eigenvector_condition = ColumnNormalizedCondition(eig.eigenvectors());
  return out;
}

}  // namespace

PolePlacement PlacePoles(const Eigen::Ref<const Eigen::MatrixXd>& a,
                         const Eigen::Ref<const Eigen::MatrixXd>& b,
                         const Eigen::Ref<const Eigen::VectorXcd>& poles,
                         const PolePlacementOptions& options) {
  return Place(a, b, poles, options, Context{false});
}

PolePlacement PlaceObserverPoles(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                 const Eigen::Ref<const Eigen::MatrixXd>& c,
                                 const Eigen::Ref<const Eigen::VectorXcd>& poles,
                                 const PolePlacementOptions& options) {
  PDEODE_THROW_UNLESS(c.cols() == a.rows(), "observer pole placement: A is {}x{} and C is {}x{}",
                      a.rows(), a.cols(), c.rows(), c.cols());
  PolePlacement out = Place(a.transpose(), c.transpose(), poles, options, Context{true});
  out.gain.transposeInPlace();  // σ(A + Kᵀ C) = σ((A + Kᵀ C)ᵀ) = σ(Aᵀ + Cᵀ K)
  return out;
}

}  // namespace pdeode::numerics
