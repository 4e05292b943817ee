#include "pdeode/analysis/verification.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>
#include <system_error>
#include <thread>

#include "pdeode/analysis/spectrum.h"
#include "pdeode/core/error.h"
#include "pdeode/synthesis/gain.h"

namespace pdeode::analysis {

namespace {

using synthesis::FormatComplex;

/// The scale a relative tolerance applies to: |x|, floored at 1e-3 (a promise of decay slower
/// than that is held to an absolute 1e-3 · tolerance).
double Scale(double value) { return std::max(1e-3, std::abs(value)); }

/// Max Re of the discretised PDE's stable part: A_h's rightmost eigenvalues with the moved
/// modes (nearest to their discrete eigenvalues) taken out.
double DiscretePdeAbscissa(const synthesis::DesignPde& pde, const VerificationOptions& options) {
  const SparseMatrix& a = pde.discrete().A;
  const Eigen::VectorXcd& moved = pde.discrete_mode_eigenvalues();
  double shift = 1.0;
  for (Eigen::Index j = 0; j < moved.size(); ++j) shift = std::max(shift, moved(j).real() + 1.0);
  const bool parabolic = pde.info().stiffness == StiffnessClass::kParabolic;
  const Eigen::Index dense_limit =
      parabolic ? std::min(options.dense_limit, options.parabolic_pde_dense_limit) : options.dense_limit;
  // A plate's stencil: by its block, a Cholesky factorization (KLU fills a 2-D grid's factors).
  const bool by_blocks = pde.discrete().dimension() >= 2;
  Eigen::VectorXcd values =
      DecisiveEigenvalues(a, moved.size() + 6, shift, dense_limit, nullptr, "the discretised PDE", by_blocks);
  std::vector<bool> removed(static_cast<std::size_t>(values.size()), false);
  for (Eigen::Index j = 0; j < moved.size(); ++j) {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Index at = -1;
    for (Eigen::Index i = 0; i < values.size(); ++i) {
      const double d = std::abs(values(i) - moved(j));
      if (!removed[static_cast<std::size_t>(i)] && d < best) best = d, at = i;
    }
    if (at >= 0) removed[static_cast<std::size_t>(at)] = true;
  }
  double abscissa = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!removed[static_cast<std::size_t>(i)]) abscissa = std::max(abscissa, values(i).real());
  }
  return abscissa;
}

}  // namespace

double DecisiveShift(double promised_abscissa) {
  const double promised = std::isfinite(promised_abscissa) ? promised_abscissa : 0.0;
  return promised + std::max(1.0, 0.5 * std::abs(promised));
}

double LoopAbscissaLike(const simulation::ClosedLoop& loop, const Verification& nominal) {
  const VerificationOptions options;
  const auto count = static_cast<Eigen::Index>(nominal.targets.size()) + 12;
  return SpectralAbscissa(DecisiveEigenvalues(DecisiveMatrix(loop), count, DecisiveShift(nominal.promised_abscissa),
                                              options.dense_limit));
}

namespace {

/// What the data say about a miss: the moved modes' exact couplings against the discrete ones.
std::vector<std::string> LikelyCauses(const synthesis::DesignPde& pde, const synthesis::DesignPromise& promise,
                                      double tolerance) {
  std::vector<std::string> causes;
  for (const auto& agreement : promise.agreements) {
    if (agreement.exact.size() == 0 || agreement.exact.rows() != agreement.discrete.rows() ||
        agreement.exact.cols() != agreement.discrete.cols()) {
      continue;
    }
    const double scale = std::max(agreement.exact.norm(), agreement.discrete.norm());
    const double mismatch = (agreement.exact - agreement.discrete).norm() / std::max(scale, 1e-300);
    if (mismatch > tolerance) {
      const auto text = [](const Eigen::MatrixXd& m) {
        return fmt::format("[{:.6g}]", fmt::join(m.data(), m.data() + m.size(), ", "));
      };
      causes.push_back(fmt::format("{} disagree: {} against {} (relative difference {:.2g}): {}", agreement.what,
                                   text(agreement.exact), text(agreement.discrete), mismatch, agreement.hint));
    }
  }
  const auto& modes = pde.moved_modes();
  const auto& discrete = pde.discrete();
  for (std::size_t j = 0; j < modes.size(); ++j) {
    const auto& mode = modes[j];
    const Eigen::Index at = pde.mode_offset(j), size = mode.states();
    // A pair is compared in the real form of UnstableMode: [2 Re<B, psi>; -2 Im<B, psi>].
    const Eigen::MatrixXd expected = pde.moved_input_coupling().middleRows(at, size);
    const Eigen::MatrixXd projected = pde.mode_left().middleCols(at, size).transpose() * discrete.B;
    const double scale = std::max(expected.norm(), projected.norm());
    const double mismatch = (projected - expected).norm() / std::max(scale, 1e-300);
    const auto values = [](const Eigen::MatrixXd& m) {
      const Eigen::MatrixXd rows = m.transpose();  // row by row
      return fmt::format("{:.6g}", fmt::join(rows.data(), rows.data() + rows.size(), ", "));
    };
    const std::string lambda = mode.pair() ? fmt::format("{:g} +- {:g}i", mode.eigenvalue, mode.frequency)
                                           : fmt::format("{:g}", mode.eigenvalue);
    if (mismatch > tolerance) {
      causes.push_back(fmt::format(
          "the plugin's unstable-mode input coupling <B, psi> = {}{} of the mode at {} disagrees with "
          "the discrete eigenvector projection U^T B_h = {} (relative difference {:.2g}): check "
          "UnstableModes() (psi must be normalised by <phi, psi> = 1 in the plugin's inner product)",
          values(expected), mode.pair() ? " (real form)" : "", lambda, values(projected), mismatch));
    }
    const Complex lambda_h = pde.discrete_mode_eigenvalues()(at);
    if (std::abs(lambda_h - mode.lambda()) > tolerance * Scale(std::abs(mode.lambda()))) {
      causes.push_back(fmt::format("the plugin's unstable eigenvalue {} differs from the discrete one "
                                   "{:g}{:+g}i: check UnstableModes() against Discretize()",
                                   lambda, lambda_h.real(), lambda_h.imag()));
    }
  }
  return causes;
}

}  // namespace

std::string Verification::Summary() const {
  double worst = 0.0;
  for (const auto& target : targets) worst = std::max(worst, target.distance / Scale(std::abs(target.target)));
  std::string regulated;
  if (!regulation.empty()) {
    double largest = 0.0;
    for (const auto& transfer : regulation) largest = std::max(largest, transfer.relative);
    regulated = fmt::format("; regulation at {} frequenc{}: |T(i omega)| <= {:.1e} (relative)", regulation.size(),
                            regulation.size() == 1 ? "y" : "ies", largest);
  }
  return fmt::format("{}: spectral abscissa {:.6g} (promised {:.6g}); {} promised eigenvalue(s), worst "
                     "relative distance {:.1e} (tolerance {:.0e}); {}{}",
                     verdict, spectral_abscissa, promised_abscissa, targets.size(), worst, tolerance,
                     spectrum_method, regulated);
}

namespace {
bool DecidedByTheWholeLoop(const simulation::ClosedLoop& loop) {
  return loop.role == Role::kActuator || !loop.has_observer;
}
}  // namespace

numerics::SparsePlusLowRank DecisiveMatrix(const simulation::ClosedLoop& loop) {
  if (DecidedByTheWholeLoop(loop)) return loop.A;
  const auto& c = loop.controller;
  return loop.A.DiagonalBlock(c.offset, c.size);
}

Eigen::Index DecisiveSize(const simulation::ClosedLoop& loop) {
  return DecidedByTheWholeLoop(loop) ? loop.A.rows() : loop.controller.size;
}

Verification VerifyLoop(const simulation::ClosedLoop& loop, const synthesis::DesignPromise& promise,
                        const synthesis::DesignPde& pde, const VerificationOptions& options) {
  Verification result;
  result.tolerance = options.tolerance;
  result.pde_what = promise.pde_what;
  const numerics::SparsePlusLowRank decisive = DecisiveMatrix(loop);
  const Eigen::Index count = static_cast<Eigen::Index>(promise.targets.size()) + 12;
  // The PDE's blocks (its own and the controller's copy) in the decisive matrix's coordinates.
  const Eigen::Index first = decisive.rows() == loop.A.rows() ? 0 : loop.controller.offset;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> pde_blocks;
  for (const auto& block : loop.blocks) {
    const bool pde_states = block.name == "z" || block.name == "controller_z" || block.name == "z_hat";
    if (pde_states && block.offset >= first && block.offset + block.size <= first + decisive.rows()) {
      pde_blocks.emplace_back(block.offset - first, block.size);
    }
  }
  const GramSimilarity similarity =
      decisive.rows() <= 4 * options.dense_limit ? GramSimilarity::For(pde.discrete().gram, pde_blocks) : GramSimilarity{};
  // Two spectra, the discrete PDE's and the loop's: when the loop's is dense (all eigenvalues,
  // so the shift, which needs the PDE's abscissa, is not used) the two run at once.
  std::future<Eigen::VectorXcd> dense_loop;
  const bool pde_spectrum = std::isnan(promise.pde_abscissa);
  if (pde_spectrum && decisive.rows() <= options.dense_limit && std::thread::hardware_concurrency() > 1) {
    try {
      dense_loop = std::async(std::launch::async, [&] {
        return DecisiveEigenvalues(decisive, count, 0.0, options.dense_limit, &result.spectrum_method,
                                   "the closed loop", similarity);
      });
    } catch (const std::system_error&) {  // no thread: one after the other
    }
  }
  result.pde_abscissa = pde_spectrum ? DiscretePdeAbscissa(pde, options) : promise.pde_abscissa;
  double promised = result.pde_abscissa;
  for (const auto& target : promise.targets) promised = std::max(promised, target.value.real());
  result.promised_abscissa = promised;
  const double slack = options.tolerance * Scale(promised);

  result.eigenvalues = dense_loop.valid() ? dense_loop.get()
                                          : DecisiveEigenvalues(decisive, count, DecisiveShift(promised),
                                                                options.dense_limit, &result.spectrum_method,
                                                                "the closed loop", similarity);
  result.spectral_abscissa = SpectralAbscissa(result.eigenvalues);

  // One computed eigenvalue per promised one (a double pole needs two), nearest first.
  const auto match = [&](std::vector<TargetCheck>* checks) {
    checks->clear();
    std::vector<bool> used(static_cast<std::size_t>(result.eigenvalues.size()), false);
    for (const auto& target : promise.targets) {
      TargetCheck check{target.value, target.what, Complex(std::numeric_limits<double>::quiet_NaN(), 0.0),
                        std::numeric_limits<double>::infinity(), false};
      Eigen::Index at = -1;
      for (Eigen::Index i = 0; i < result.eigenvalues.size(); ++i) {
        const double d = std::abs(result.eigenvalues(i) - target.value);
        if (!used[static_cast<std::size_t>(i)] && d < check.distance) check.distance = d, at = i;
      }
      check.met = check.distance <= options.tolerance * Scale(std::abs(target.value));
      if (at >= 0) {
        check.nearest = result.eigenvalues(at);
        if (check.met) used[static_cast<std::size_t>(at)] = true;
      }
      checks->push_back(check);
    }
  };
  match(&result.targets);
  // A partial (Arnoldi) spectrum holds the eigenvalues nearest the shift; a promised eigenvalue
  // far from it is looked for with a shift of its own before it counts as missed.
  if (result.eigenvalues.size() < decisive.rows()) {
    std::vector<Complex> extra;
    for (const auto& check : result.targets) {
      if (check.met) continue;
      const double own = check.target.real() + 1e-3 * Scale(std::abs(check.target));
      const Eigen::VectorXcd near = DecisiveEigenvalues(decisive, 6, own, options.dense_limit);
      for (Eigen::Index i = 0; i < near.size(); ++i) extra.push_back(near(i));
    }
    if (!extra.empty()) {
      std::vector<Complex> merged(result.eigenvalues.data(), result.eigenvalues.data() + result.eigenvalues.size());
      for (const Complex value : extra) {
        bool known = false;
        for (const Complex seen : merged) known = known || std::abs(seen - value) <= 1e-9 * Scale(std::abs(value));
        if (!known) merged.push_back(value);
      }
      result.eigenvalues = Eigen::Map<const Eigen::VectorXcd>(merged.data(), static_cast<Eigen::Index>(merged.size()));
      result.spectral_abscissa = SpectralAbscissa(result.eigenvalues);
      result.spectrum_method += fmt::format(", and near {} promised eigenvalue(s) not found there", extra.size() / 6);
      match(&result.targets);
    }
  }
  bool ok = true;
  for (const auto& check : result.targets) {
    if (check.met) continue;
    ok = false;
    result.findings.push_back(fmt::format(
        "no closed-loop eigenvalue near the promised {} of {}: the nearest free one is {} (distance {:.3g})",
        FormatComplex(check.target), check.what, FormatComplex(check.nearest), check.distance));
  }
  // Nothing may lie right of the promise, matched or not: a match allows |λ − t| ≤ tol |t|, which
  // for a target far up the imaginary axis would otherwise admit an unstable λ.
  for (Eigen::Index i = 0; i < result.eigenvalues.size(); ++i) {
    const Complex lambda = result.eigenvalues(i);
    if (lambda.real() <= promised + slack) continue;
    ok = false;
    result.findings.push_back(fmt::format(
        "the closed-loop eigenvalue {} lies right of the promised spectral abscissa {:.6g} (the "
        "design's eigenvalues and {} at {:.6g})",
        FormatComplex(lambda), promised, promise.pde_what.empty() ? "the PDE part" : promise.pde_what,
        result.pde_abscissa));
  }
  if (loop.regulation) {
    result.regulation = RegulationTransfers(loop);
    for (const auto& transfer : result.regulation) {
      if (transfer.relative <= kRegulationTolerance) continue;
      ok = false;
      result.findings.push_back(fmt::format(
          "the transfer from the exosystem to the regulated output at omega = {:g} is {:.3e} (relative {:.1e}, "
          "tolerance {:.0e}), not zero: the loop does not regulate at that frequency",
          transfer.omega, transfer.norm, transfer.relative, kRegulationTolerance));
    }
  }
  result.verdict = ok ? "ok" : "missed";
  if (!ok) {
    for (const auto& cause : LikelyCauses(pde, promise, options.tolerance)) result.findings.push_back("likely cause: " + cause);
  }
  return result;
}

}  // namespace pdeode::analysis
