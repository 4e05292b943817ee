// The beam plugin: a Kelvin–Voigt Euler–Bernoulli cantilever driven by a force at its tip, the
// shipped fourth-order operator (A_h grows like h⁻⁴). One file, as docs/writing-a-plugin.md
// recommends.
//
// PDE      w_tt + d w_t + EI (w + β w_t)_xxxx = 0 on (0, ℓ) (unit mass per length), EI > 0, β > 0,
//          d of either sign (d < 0: a fluttering beam whose low modes grow).
// Ends     clamped at 0 (w = w_x = 0); free at ℓ: EI (w + β w_t)_xx = 0 and the shear balances the
//          input force, EI (w + β w_t)_xxx = −u (u > 0 pushes the tip toward w > 0).
// Output   the tip displacement w(ℓ) or velocity w_t(ℓ).
// Exact    with p(s) = EI (1 + β s) and k⁴ = −(s² + d s)/p, x = kℓ (any fourth root: the result
//          is even in each),
//              G(s) = (sin x cosh x − sinh x cos x) / (p k³ (1 + cos x cosh x))   (× s for the velocity),
//          → ℓ³/(3 EI) at s = 0. Evaluated with the root of arg k ∈ [−π/4, π/4] and numerator and
//          denominator divided by cosh x · e^{|Im x|}, so nothing overflows (checked to |s| = 1e6).
//          Eigenvalues: 1 + cos κℓ cosh κℓ = 0 (κ_1 ℓ = 1.8751…, solved by Newton from the asymptote
//          (j − ½)π), then s² + (d + β EI κ⁴) s + EI κ⁴ = 0: a pair while underdamped; two real roots
//          beyond, one toward −∞ and one toward the accumulation point −1/β. KnownEigenvalues
//          returns only eigenvalues right of −1/(2β), where the list is complete; the stable part's
//          abscissa is the largest of their real parts and −1/β.
//          Residue at a root λ (D(κ) = 1 + cos cosh has dD/dk = −ℓ · numerator):
//              res_λ G = 4 / (ℓ (2λ + d + β EI κ⁴)),
//          so an unstable mode is reported with Cφ = 1, ⟨B, ψ⟩ = res (× λ for the velocity).
// Discrete nodes x_j = jh, j = 1..N (w_0 = 0), states z = [w_1..w_N; v_1..v_N], v = w_t. With
//          m = w + β v, EI m_xxxx by the five-point stencil, clamped ghost m_{−1} = m_1, free ghosts
//          from m_xx(ℓ) = 0 and m_xxx(ℓ) = −u/EI (the tip node a half cell: the input enters as
//          2u/h on v_N). W = diag(h, …, h, h/2) makes W D4 symmetric positive definite; the Gram
//          matrix is the energy inner product blockdiag(EI W D4, W), in which A_h is dissipative for
//          d ≥ 0. |G_h − G| = O(h²).
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/plugin/abi.h"

namespace {

using pdeode::Complex;
constexpr double kPi = 3.14159265358979323846;

// The roots κ_j ℓ of 1 + cos x cosh x = 0: Newton from (j − ½)π, on f = cos x + 1/cosh x (the
// same roots, bounded for large x).
double CantileverRoot(int j) {
  double x = (j - 0.5) * kPi;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double f = std::cos(x) + 1.0 / std::cosh(x);
    const double df = -std::sin(x) - std::tanh(x) / std::cosh(x);
    const double step = f / df;
    x -= step;
    if (std::abs(step) < 1e-15 * x) break;
  }
  return x;
}

// e^{−|Im z|} sin z and e^{−|Im z|} cos z (bounded for every z).
void ScaledSinCos(Complex z, Complex* sine, Complex* cosine) {
  const double a = z.real(), b = z.imag(), e = std::exp(-2.0 * std::abs(b));
  const double sign = b >= 0.0 ? 1.0 : -1.0;
  const double cosh_scaled = 0.5 * (1.0 + e), sinh_scaled = 0.5 * (1.0 - e) * sign;
  *sine = Complex(std::sin(a) * cosh_scaled, std::cos(a) * sinh_scaled);
  *cosine = Complex(std::cos(a) * cosh_scaled, -std::sin(a) * sinh_scaled);
}

enum class Output { kDisplacement, kVelocity };

class BeamModel final : public pdeode::PdeModel {
 public:
  BeamModel(double length, double stiffness, double beta, double damping, Output output)
      : length_(length), ei_(stiffness), beta_(beta), d_(damping), output_(output) {
    // The schema's ranges, again for a model built from a configuration directly.
    PDEODE_THROW_UNLESS(std::isfinite(length_) && length_ >= 1e-2 && length_ <= 1e2,
                        "beam: length must be in [0.01, 100] m, got {}", length_);
    PDEODE_THROW_UNLESS(std::isfinite(ei_) && ei_ >= 1e-3 && ei_ <= 1e3, "beam: stiffness EI must be in [1e-3, 1e3], got {}",
                        ei_);
    PDEODE_THROW_UNLESS(std::isfinite(beta_) && beta_ > 0.0 && beta_ <= 1.0,
                        "beam: kelvin_voigt beta must be in (0, 1], got {} (beta = 0 leaves a d < 0 beam with every mode "
                        "growing)", beta_);
    PDEODE_THROW_UNLESS(std::isfinite(d_) && std::abs(d_) <= 20.0, "beam: damping d must be in [-20, 20], got {}", d_);
    BuildSpectrum();
  }

  pdeode::ModelInfo Info() const override {
    pdeode::ModelInfo info;
    info.roles = {pdeode::Role::kActuator, pdeode::Role::kSensor};
    info.input_names = {fmt::format("tip force at {:g}", length_)};
    info.output_names = {fmt::format(output_ == Output::kDisplacement ? "w({:g})" : "w_t({:g})", length_)};
    info.stiffness = pdeode::StiffnessClass::kParabolic;  // β > 0: an analytic semigroup
    info.default_resolution = 100;
    info.declared_order = 2.0;
    info.stable_part_abscissa = abscissa_;
    info.description = fmt::format(
        "Kelvin-Voigt cantilever w_tt + {:g} w_t + {:g} (w + {:g} w_t)_xxxx = 0 on (0, {:g}), clamped at 0, tip force u, "
        "output {}", d_, ei_, beta_, length_, info.output_names.front());
    return info;
  }

  Eigen::MatrixXcd TransferFunction(Complex s) const override {
    const Complex p = ei_ * (1.0 + beta_ * s);
    const Complex q = -(s * s + d_ * s) / p;  // k⁴
    Complex g;
    if (std::abs(q) * std::pow(length_, 4) < 1e-6) {
      // x⁴ small: the series of the ratio, G = ℓ³/(3p) (1 − (11/420)... ) to first order in k⁴.
      g = std::pow(length_, 3) / (3.0 * p) * (1.0 + 11.0 / 420.0 * q * std::pow(length_, 4));
    } else {
      // The fourth root with arg in [−π/4, π/4]: Re k ≥ |Im k|.
      Complex k = std::pow(q, 0.25);
      for (int turn = 0; turn < 4 && !(k.real() >= std::abs(k.imag()) - 1e-15 * std::abs(k)); ++turn) k *= Complex(0, 1);
      const Complex x = k * length_;
      Complex sine, cosine;
      ScaledSinCos(x, &sine, &cosine);
      const Complex ex = std::exp(-2.0 * x);
      const Complex tanh_x = (1.0 - ex) / (1.0 + ex);
      // 1/cosh x · e^{−|Im x|} = 2 e^{−x − |Im x|} / (1 + e^{−2x})
      const Complex sech_scaled = 2.0 * std::exp(-x - std::abs(x.imag())) / (1.0 + ex);
      const Complex numerator = sine - tanh_x * cosine;
      const Complex denominator = sech_scaled + cosine;
      g = numerator / (p * k * k * k * denominator);
    }
    if (output_ == Output::kVelocity) g *= s;
    return Eigen::MatrixXcd::Constant(1, 1, g);
  }

  std::vector<Complex> KnownEigenvalues(int count) const override {
    std::vector<Complex> result;
    for (const auto& lambda : known_) {
      if (static_cast<int>(result.size()) >= count) break;
      result.push_back(lambda);
    }
    return result;
  }

  std::vector<pdeode::UnstableMode> UnstableModes() const override { return unstable_; }

  pdeode::DiscreteSystem Discretize(int resolution) const override {
    PDEODE_THROW_UNLESS(resolution >= 4 && resolution <= 2'000'000, "beam: resolution N = {} is out of range; expected 4 <= N <= 2e6",
                        resolution);
    const int n = resolution;
    const double h = length_ / n;
    const double h4 = std::pow(h, 4);
    // D4 on m_1 … m_N (index j − 1), with the ghosts eliminated (rows 1, N − 1, N special).
    std::vector<Eigen::Triplet<double>> d4;
    const auto add = [&](int row, int col, double value) {
      if (col >= 1 && col <= n) d4.emplace_back(row - 1, col - 1, value / h4);
    };
    for (int j = 1; j <= n; ++j) {
      if (j == n) {  // half cell: 2 (m_{N−2} − 2 m_{N−1} + m_N)/h⁴ (+ 2 h³ m_xxx / h⁴)
        add(j, j - 2, 2.0), add(j, j - 1, -4.0), add(j, j, 2.0);
      } else if (j == n - 1) {  // m_{N+1} = 2 m_N − m_{N−1}
        add(j, j - 2, 1.0), add(j, j - 1, -4.0), add(j, j, 5.0), add(j, j + 1, -2.0);
      } else if (j == 1) {  // m_0 = 0, m_{−1} = m_1
        add(j, j, 7.0), add(j, j + 1, -4.0), add(j, j + 2, 1.0);
      } else {
        add(j, j - 2, 1.0), add(j, j - 1, -4.0), add(j, j, 6.0), add(j, j + 1, -4.0), add(j, j + 2, 1.0);
      }
    }
    std::vector<Eigen::Triplet<double>> a, gram;
    for (int j = 0; j < n; ++j) a.emplace_back(j, n + j, 1.0);  // w' = v
    for (const auto& entry : d4) {
      a.emplace_back(n + entry.row(), entry.col(), -ei_ * entry.value());               // −EI D4 w
      a.emplace_back(n + entry.row(), n + entry.col(), -ei_ * beta_ * entry.value());   // −EI β D4 v
    }
    for (int j = 0; j < n; ++j) a.emplace_back(n + j, n + j, -d_);
    // Gram: blockdiag(EI W D4, W).
    const auto weight = [&](int index) { return index == n - 1 ? 0.5 * h : h; };
    for (const auto& entry : d4) gram.emplace_back(entry.row(), entry.col(), ei_ * weight(static_cast<int>(entry.row())) * entry.value());
    for (int j = 0; j < n; ++j) gram.emplace_back(n + j, n + j, weight(j));
    pdeode::DiscreteSystem system;
    system.A.resize(2 * n, 2 * n);
    system.A.setFromTriplets(a.begin(), a.end());
    system.B.resize(2 * n, 1);
    system.B.insert(2 * n - 1, 0) = 2.0 / h;  // the tip force on the half cell h/2
    system.C.resize(1, 2 * n);
    system.C.insert(0, output_ == Output::kDisplacement ? n - 1 : 2 * n - 1) = 1.0;
    system.D.resize(1, 1);
    system.gram.resize(2 * n, 2 * n);
    system.gram.setFromTriplets(gram.begin(), gram.end());
    Eigen::VectorXd nodes(n + 1);
    for (int j = 0; j <= n; ++j) nodes(j) = j * h;
    system.nodes = nodes;
    for (const char* name : {"displacement", "velocity"}) {
      pdeode::ProfileMap profile;
      profile.name = name;
      profile.map.resize(n + 1, 2 * n);
      const int offset = std::string(name) == "displacement" ? 0 : n;
      for (int j = 1; j <= n; ++j) profile.map.insert(j, offset + j - 1) = 1.0;
      system.profiles.push_back(std::move(profile));
    }
    return system;
  }

 private:
  // Both roots of s² + (d + β EI κ⁴) s + EI κ⁴ = 0 per mode, until every further root lies left
  // of −1/(2β) (the underdamped pairs' real parts and the far roots decrease with κ, the near
  // real roots tend to −1/β).
  void BuildSpectrum() {
    const double cut = -0.5 / beta_;
    std::vector<Complex> all;
    for (int j = 1; j <= 100000; ++j) {
      const double kappa = CantileverRoot(j) / length_;
      const double c = ei_ * std::pow(kappa, 4), b = d_ + beta_ * c;
      const double discriminant = b * b - 4.0 * c;
      std::vector<Complex> roots;
      if (discriminant < 0.0) {
        roots = {Complex(-0.5 * b, 0.5 * std::sqrt(-discriminant)), Complex(-0.5 * b, -0.5 * std::sqrt(-discriminant))};
      } else {
        const double root = std::sqrt(discriminant);
        // The small root without cancellation: c / (far root).
        const double far = -0.5 * (b + (b >= 0.0 ? root : -root));
        roots = {Complex(far, 0.0), Complex(c / far, 0.0)};
      }
      bool any_right = false;
      for (const Complex lambda : roots) {
        if (lambda.real() > cut) {
          all.push_back(lambda);
          any_right = true;
          if (lambda.real() >= 0.0 && lambda.imag() >= 0.0) {
            pdeode::UnstableMode mode;
            mode.eigenvalue = lambda.real();
            mode.frequency = lambda.imag();
            const Complex residue = 4.0 / (length_ * (2.0 * lambda + b)) * (output_ == Output::kVelocity ? lambda : 1.0);
            mode.output_coupling = Eigen::VectorXd::Ones(1);
            mode.input_coupling = Eigen::RowVectorXd::Constant(1, residue.real());
            if (mode.pair()) {
              mode.output_coupling_imag = Eigen::VectorXd::Zero(1);
              mode.input_coupling_imag = Eigen::RowVectorXd::Constant(1, residue.imag());
            }
            mode.description = fmt::format("mode {} of the cantilever (kappa l = {:.6f})", j, kappa * length_);
            unstable_.push_back(mode);
          }
        }
      }
      if (!any_right && b > 0.0 && discriminant >= 0.0) break;  // overdamped from here on
    }
    PDEODE_THROW_UNLESS(unstable_.size() <= 8, "beam: {} unstable modes (damping d = {:g}); at most 8 are supported",
                        unstable_.size(), d_);
    std::sort(all.begin(), all.end(), [](Complex x, Complex y) {
      return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag();
    });
    known_ = all;
    abscissa_ = -1.0 / beta_;
    for (const Complex lambda : all) {
      if (lambda.real() < 0.0) abscissa_ = std::max(abscissa_, lambda.real());
    }
  }

  double length_, ei_, beta_, d_;
  Output output_;
  std::vector<Complex> known_;
  std::vector<pdeode::UnstableMode> unstable_;
  double abscissa_{0.0};
};

class BeamPlugin final : public pdeode::PdePlugin {
 public:
  BeamPlugin() {
    // Ranges where the exact view and the h⁻⁴ discrete view stay within double precision at the
    // resolutions plugin-check uses (a beam of 1e-6 m has ‖A_h‖ ≈ 1e40; d = −100 makes eigenvector
    // couplings that stop converging at their rounding, 1e-6).
    schema_.AddReal("length", 1.0, "m", "beam length l", pdeode::Range::Between(1e-2, 1e2));
    schema_.AddReal("stiffness", 1.0, "N m^2", "bending stiffness EI per unit mass", pdeode::Range::Between(1e-3, 1e3));
    schema_.AddReal("kelvin_voigt", 0.01, "s", "beta in EI (w + beta w_t)_xxxx (> 0)", pdeode::Range::AboveUpTo(0.0, 1.0));
    schema_.AddReal("damping", 0.1, "1/s", "d in w_tt + d w_t: either sign (d < 0: flutter)", pdeode::Range::Between(-20.0, 20.0));
    schema_.AddChoice("output", "displacement", {"displacement", "velocity"}, "the tip displacement w(l) or velocity w_t(l)");
  }
  std::string Description() const override {
    return "Kelvin-Voigt Euler-Bernoulli cantilever w_tt + d w_t + EI (w + beta w_t)_xxxx = 0 on (0, l), clamped "
           "at 0, tip force u (EI (w + beta w_t)_xxx(l) = -u), output the tip displacement or velocity. Exact G "
           "through cos/cosh of k l, k^4 = -(s^2 + d s)/(EI (1 + beta s)), overflow-free; eigenvalues from "
           "1 + cos(kl) cosh(kl) = 0, accumulating at -1/beta. Five-point finite differences with ghost nodes "
           "(the tip a half cell), energy Gram matrix, O(h^2).";
  }
  const pdeode::ParameterSchema& Schema() const override { return schema_; }
  std::unique_ptr<pdeode::PdeModel> CreateModel(const pdeode::ParameterSet& parameters,
                                                const pdeode::HostServices& /*services*/) const override {
    return std::make_unique<BeamModel>(parameters.GetReal("length"), parameters.GetReal("stiffness"),
                                       parameters.GetReal("kelvin_voigt"), parameters.GetReal("damping"),
                                       parameters.GetString("output") == "velocity" ? Output::kVelocity : Output::kDisplacement);
  }

 private:
  pdeode::ParameterSchema schema_;
};

}  // namespace

PDEODE_REGISTER_PLUGIN(BeamPlugin, "beam", "1.0.0")
