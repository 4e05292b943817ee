#include "pdeode/synthesis/gain.h"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <algorithm>

#include <cmath>

#include "pdeode/core/error.h"
#include "pdeode/numerics/pole_placement.h"
#include "pdeode/numerics/riccati.h"

namespace pdeode::synthesis {

std::string FormatComplex(Complex z, int digits) {
  if (std::abs(z.imag()) < 1e-14 * std::max(1.0, std::abs(z))) return fmt::format("{:.{}g}", z.real(), digits);
  return fmt::format("{:.{}g}{:+.{}g}i", z.real(), digits, z.imag(), digits);
}

std::string FormatList(const Eigen::VectorXcd& values, int digits) {
  std::string text;
  for (Eigen::Index i = 0; i < values.size(); ++i) text += (i ? ", " : "") + FormatComplex(values(i), digits);
  return "{" + text + "}";
}

std::string FormatMatrix(const Eigen::MatrixXd& m, int digits) {
  if (m.size() == 0) return "[]";
  std::string text;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    text += i ? "; " : "";
    for (Eigen::Index j = 0; j < m.cols(); ++j) text += fmt::format("{}{:.{}g}", j ? ", " : "", m(i, j), digits);
  }
  return "[" + text + "]";
}

Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return {};
  Eigen::EigenSolver<Eigen::MatrixXd> solver(m, false);
  return solver.eigenvalues();
}

void DemandHurwitz(const Eigen::VectorXcd& eigenvalues, const std::string& what) {
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) {
    if (!(eigenvalues(i).real() < 0)) {
      throw DesignError(fmt::format("{} is not Hurwitz: eigenvalues {} (eigenvalue {} has Re >= 0)",
                                    what, FormatList(eigenvalues), FormatComplex(eigenvalues(i))));
    }
  }
}

namespace {

/// Runs `compute`, naming the gain section's key in a refusal it raises (the poles or weights
/// asked for are what cannot be met, or are not valid weights).
template <typename Compute>
auto AtKey(const InputLocation& at, Compute compute) -> decltype(compute()) {
  try {
    return compute();
  } catch (const DesignError& error) {
    if (at.where.empty()) throw;
    throw DesignError(at.where + ": " + error.what());
  } catch (const InputError& error) {
    if (at.where.empty()) throw;
    throw InputError(at.where + ": " + error.what());
  }
}

}  // namespace

Eigen::MatrixXd ChooseGain(const GainSection& section, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                           bool observer, std::string* method, double* condition, Eigen::MatrixXd* riccati) {
  if (riccati != nullptr) riccati->resize(0, 0);
  // Observer gains L (a + L c) are placed on the dual pair (aᵀ, cᵀ); `b` is c then.
  const Eigen::Index n = a.rows();
  const Eigen::Index m = observer ? b.rows() : b.cols();
  switch (section.kind) {
    case GainSection::Kind::kPoles: {
      if (section.poles.size() != n) {
        section.value_at.Fail(
            fmt::format("has {} poles, expected {} (the size of E1)", section.poles.size(), n));
      }
      const auto placed = AtKey(section.value_at, [&] {
        return observer ? numerics::PlaceObserverPoles(a, b, section.poles) : numerics::PlacePoles(a, b, section.poles);
      });
      // A placement that lands elsewhere (a pair with many repeated eigenvalues, e.g. an internal
      // model's, and few inputs) must not be promised as the poles asked for.
      double largest = 1.0;
      for (const auto& pole : section.poles) largest = std::max(largest, std::abs(pole));
      if (!(placed.max_pole_error <= 1e-3 * largest)) {
        section.value_at.Fail(fmt::format(
            "pole placement reached {} instead of the requested poles (distance up to {:.3g}, eigenvector "
            "condition {:.3g}): this pair cannot be placed reliably there; choose other poles, or lqr gains",
            FormatList(placed.achieved), placed.max_pole_error, placed.eigenvector_condition));
      }
      *method = "poles (" + placed.method + ")";
      *condition = placed.eigenvector_condition;
      return placed.gain;
    }
    case GainSection::Kind::kLqr: {
      // A weight given as a number c is c I of the size needed here.
      const Eigen::MatrixXd q =
          section.q_scaled_identity ? Eigen::MatrixXd(section.q(0, 0) * Eigen::MatrixXd::Identity(n, n)) : section.q;
      const Eigen::MatrixXd r =
          section.r_scaled_identity ? Eigen::MatrixXd(section.r(0, 0) * Eigen::MatrixXd::Identity(m, m)) : section.r;
      if (q.rows() != n || q.cols() != n) {
        section.value_at.Fail(fmt::format("Q must be {} x {}", n, n));
      }
      if (r.rows() != m || r.cols() != m) {
        section.r_at.Fail(fmt::format("R must be {} x {}", m, m));
      }
      *method = "lqr";
      return AtKey(section.at, [&]() -> Eigen::MatrixXd {
        const numerics::LqrSolution lqr =
            observer ? numerics::Lqr(a.transpose(), b.transpose(), q, r) : numerics::Lqr(a, b, q, r);
        if (riccati != nullptr) *riccati = lqr.x;
        return observer ? Eigen::MatrixXd(lqr.k.transpose()) : lqr.k;
      });
    }
    case GainSection::Kind::kExplicit: {
      const Eigen::Index rows = observer ? n : m;
      const Eigen::Index cols = observer ? m : n;
      if (section.gain.rows() != rows || section.gain.cols() != cols) {
        section.value_at.Fail(fmt::format(
            "{} must be {} x {}{}, got {} x {}", observer ? "L" : "K", rows, cols,
            observer ? " (n1 x outputs)" : " (inputs x n1)", section.gain.rows(), section.gain.cols()));
      }
      *method = "explicit";
      return section.gain;
    }
    case GainSection::Kind::kNone: break;
  }
  PDEODE_DEMAND(false);
}

}  // namespace pdeode::synthesis
