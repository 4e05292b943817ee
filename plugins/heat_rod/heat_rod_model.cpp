#include "plugins/heat_rod/heat_rod_model.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "pdeode/core/error.h"

namespace pdeode::plugins::heat_rod {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kBasePoints = 24;        // collocation points per piece for |s| ℓ_piece² / a ≲ 1
constexpr int kMaxPoints = 160;
constexpr int kModePoints[2] = {24, 32};  // the eigenvalues at two n, kept where they agree
constexpr double kMaxPieceFraction = 0.2;  // pieces of at most ℓ/5

std::string Text(const Interval& interval) { return fmt::format("[{:g}, {:g}]", interval.from, interval.to); }

// The first and second differentiation matrices on the Chebyshev–Lobatto points t_k = −cos(πk/n)
// (ascending) by the barycentric formulas (Berrut & Trefethen 2004; Schneider & Werner 1986 for the
// second), with t_i − t_j = 2 sin((θ_i + θ_j)/2) sin((θ_i − θ_j)/2) so that close points near ±1
// keep their digits, and each diagonal as minus its row sum (exact for constants): the rounding
// of D² is then about n⁴ ε instead of the n⁴ ε·n of the product D·D.
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> ChebyshevDifferentiation(int n) {
  const auto theta = [n](int k) { return kPi * k / n; };
  Eigen::MatrixXd d1 = Eigen::MatrixXd::Zero(n + 1, n + 1), d2 = Eigen::MatrixXd::Zero(n + 1, n + 1);
  const auto weight = [n](int k) { return ((k % 2 == 0) ? 1.0 : -1.0) * ((k == 0 || k == n) ? 0.5 : 1.0); };
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      if (i == j) continue;
      const double difference = 2.0 * std::sin(0.5 * (theta(i) + theta(j))) * std::sin(0.5 * (theta(i) - theta(j)));
      d1(i, j) = (weight(j) / weight(i)) / difference;
    }
    d1(i, i) = -d1.row(i).sum();
  }
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      if (i == j) continue;
      const double difference = 2.0 * std::sin(0.5 * (theta(i) + theta(j))) * std::sin(0.5 * (theta(i) - theta(j)));
      d2(i, j) = 2.0 * d1(i, j) * (d1(i, i) - 1.0 / difference);
    }
    d2(i, i) = -d2.row(i).sum();
  }
  return {d1, d2};
}

// Clenshaw–Curtis weights for the n + 1 Chebyshev–Lobatto points on [−1, 1] (Trefethen,
// Spectral Methods in MATLAB, clencurt), symmetric, so the order of the points does not matter.
Eigen::VectorXd ClenshawCurtis(int n) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n + 1);
  Eigen::VectorXd v = Eigen::VectorXd::Ones(n - 1);
  const auto theta = [n](int k) { return kPi * k / n; };
  if (n % 2 == 0) {
    w(0) = w(n) = 1.0 / (n * n - 1.0);
    for (int j = 1; j < n / 2; ++j) {
      for (int k = 1; k < n; ++k) v(k - 1) -= 2.0 * std::cos(2.0 * j * theta(k)) / (4.0 * j * j - 1.0);
    }
    for (int k = 1; k < n; ++k) v(k - 1) -= std::cos(n * theta(k)) / (n * n - 1.0);
  } else {
    w(0) = w(n) = 1.0 / (n * n);
    for (int j = 1; j <= (n - 1) / 2; ++j) {
      for (int k = 1; k < n; ++k) v(k - 1) -= 2.0 * std::cos(2.0 * j * theta(k)) / (4.0 * j * j - 1.0);
    }
  }
  for (int k = 1; k < n; ++k) w(k) = 2.0 * v(k - 1) / n;
  return w;
}

// ∫ over [from, to] ∩ support of the hat function of node x_j (spacing h, clipped to [0, ℓ]).
double HatOverlap(double xj, double h, double from, double to) {
  double total = 0.0;
  // Rising half on [x_j − h, x_j]: φ = (x − x_j + h)/h.
  double lo = std::max(from, xj - h), hi = std::min(to, xj);
  if (hi > lo) total += ((hi - xj + h) * (hi - xj + h) - (lo - xj + h) * (lo - xj + h)) / (2.0 * h);
  // Falling half on [x_j, x_j + h]: φ = (x_j + h − x)/h.
  lo = std::max(from, xj);
  hi = std::min(to, xj + h);
  if (hi > lo) total += ((xj + h - lo) * (xj + h - lo) - (xj + h - hi) * (xj + h - hi)) / (2.0 * h);
  return total;
}

EndCondition ReadEnd(const ParameterSet& parameters, const std::string& name) {
  return parameters.GetString(name) == "dirichlet" ? EndCondition::kDirichlet : EndCondition::kNeumann;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Schema and configuration
// ---------------------------------------------------------------------------------------------

const ParameterSchema& HeatRodSchema() {
  static const ParameterSchema schema = [] {
    ParameterSchema s;
    s.AddReal("length", 1.0, "m", "rod length ℓ; the domain is (0, ℓ)", Range::Above(0.0));
    s.AddExpression("a", "1", "m^2/s", "diffusivity a(x) in z_t = (a z_x)_x + r z + Σ b_j u_j; > 0 on [0, ℓ]");
    s.AddExpression("r", "0", "1/s", "reaction coefficient r(x)");
    s.AddChoice("left", "neumann", {"dirichlet", "neumann"}, "condition at x = 0: z = 0 or z_x = 0");
    s.AddChoice("right", "dirichlet", {"dirichlet", "neumann"}, "condition at x = ℓ: z = 0 or z_x = 0");
    s.AddInteger("inputs", 2, "number of distributed inputs u_j, each spread evenly over its interval",
                 Range::Between(1, 2));
    s.AddReal("input1_from", 0.3, "m", "the first input acts on [input1_from, input1_to]", Range::AtLeast(0.0));
    s.AddReal("input1_to", 0.4, "m", "end of the first input's interval", Range::Above(0.0));
    s.AddReal("input2_from", 0.6, "m", "the second input acts on [input2_from, input2_to] (inputs: 2)",
              Range::AtLeast(0.0));
    s.AddReal("input2_to", 0.7, "m", "end of the second input's interval", Range::Above(0.0));
    s.AddInteger("outputs", 2, "number of outputs, each the average of z over its interval", Range::Between(1, 2));
    s.AddReal("output1_from", 0.1, "m", "the first output averages z over [output1_from, output1_to]",
              Range::AtLeast(0.0));
    s.AddReal("output1_to", 0.2, "m", "end of the first output's interval", Range::Above(0.0));
    s.AddReal("output2_from", 0.8, "m", "the second output averages z over [output2_from, output2_to] (outputs: 2)",
              Range::AtLeast(0.0));
    s.AddReal("output2_to", 0.9, "m", "end of the second output's interval", Range::Above(0.0));
    s.AddChoice("flux_input", "none", {"none", "left", "right"},
                "a last input z_x(end) = u at that end (which must be neumann), e.g. for a boundary "
                "disturbance the controller does not drive");
    return s;
  }();
  return schema;
}

HeatRodConfig HeatRodConfig::FromParameters(const ParameterSet& parameters) {
  HeatRodConfig config;
  config.key_path = parameters.Key("");
  config.key_path.pop_back();  // Key("") ends in '.'
  config.length = parameters.GetReal("length");
  config.a = parameters.GetString("a");
  config.r = parameters.GetString("r");
  config.left = ReadEnd(parameters, "left");
  config.right = ReadEnd(parameters, "right");
  const std::string& flux = parameters.GetString("flux_input");
  config.flux_input = flux == "left" ? FluxInput::kLeft : flux == "right" ? FluxInput::kRight : FluxInput::kNone;
  PDEODE_THROW_UNLESS(!(config.flux_input == FluxInput::kLeft && config.left == EndCondition::kDirichlet) &&
                          !(config.flux_input == FluxInput::kRight && config.right == EndCondition::kDirichlet),
                      "heat_rod: {} is '{}' but that end is dirichlet; a flux input needs a neumann end",
                      parameters.Key("flux_input"), flux);

  const auto intervals = [&](const std::string& kind, long long count) {
    std::vector<Interval> result;
    for (int k = 1; k <= 2; ++k) {
      const std::string from = fmt::format("{}{}_from", kind, k), to = fmt::format("{}{}_to", kind, k);
      if (k > count) {
        PDEODE_THROW_UNLESS(!parameters.IsSet(from) && !parameters.IsSet(to),
                            "heat_rod: {} is set but {} is {}; it is used only with {}: 2",
                            parameters.Key(parameters.IsSet(from) ? from : to), parameters.Key(kind + "s"), count,
                            kind + "s");
        continue;
      }
      const Interval interval{parameters.GetReal(from), parameters.GetReal(to)};
      PDEODE_THROW_UNLESS(interval.from < interval.to && interval.to <= config.length,
                          "heat_rod: {} = {:g} and {} = {:g}: expected {} < {} within the rod [0, {:g}]",
                          parameters.Key(from), interval.from, parameters.Key(to), interval.to, from, to,
                          config.length);
      PDEODE_THROW_UNLESS(interval.length() >= 1e-6 * config.length,
                          "heat_rod: the interval {} of {} is shorter than 1e-6 of the rod", Text(interval),
                          parameters.Key(from));
      result.push_back(interval);
    }
    return result;
  };
  config.inputs = intervals("input", parameters.GetInteger("inputs"));
  config.outputs = intervals("output", parameters.GetInteger("outputs"));
  return config;
}

// ---------------------------------------------------------------------------------------------
// Construction
// ---------------------------------------------------------------------------------------------

HeatRodModel::HeatRodModel(HeatRodConfig config)
    : config_(std::move(config)),
      a_expr_(config_.a, "x", config_.key_path + ".a (plugin 'heat_rod')"),
      r_expr_(config_.r, "x", config_.key_path + ".r (plugin 'heat_rod')") {
  const double length = config_.length;
  PDEODE_THROW_UNLESS(std::isfinite(length) && length > 0.0 && length < 1e6,
                      "heat_rod: {}.length = {:g}; expected a length in (0, 1e6) m", config_.key_path, length);
  constexpr int kCheckCells = 1024;
  a_min_ = A(0.0);
  for (int i = 0; i <= kCheckCells; ++i) {
    const double x = length * i / kCheckCells;
    const double a = A(x);
    PDEODE_THROW_UNLESS(a > 0.0 && a < 1e12,
                        "heat_rod: {}.a = '{}' is {:g} at x = {:g}; the diffusivity must be in (0, 1e12) on [0, {:g}]",
                        config_.key_path, config_.a, a, x, length);
    PDEODE_THROW_UNLESS(a >= kMinParameterMagnitude,
                        "heat_rod: {}.a = '{}' is {:g} at x = {:g}, below the magnitudes pdeode computes with, {:g} "
                        "(rescale the units of length or time)",
                        config_.key_path, config_.a, a, x, kMinParameterMagnitude);
    PDEODE_THROW_UNLESS(std::abs(R(x)) < 1e12, "heat_rod: {}.r = '{}' is {:g} at x = {:g}; expected |r| < 1e12",
                        config_.key_path, config_.r, R(x), x);
    a_min_ = std::min(a_min_, a);
  }

  // The cuts: both ends, every interval end, and more so that no piece exceeds ℓ/5.
  std::vector<double> ends{0.0, length};
  for (const auto* list : {&config_.inputs, &config_.outputs}) {
    for (const auto& interval : *list) {
      ends.push_back(interval.from);
      ends.push_back(interval.to);
    }
  }
  std::sort(ends.begin(), ends.end());
  cuts_.push_back(0.0);
  for (double end : ends) {
    if (end - cuts_.back() <= 1e-12 * length) continue;
    const int parts = static_cast<int>(std::ceil((end - cuts_.back()) / (kMaxPieceFraction * length) - 1e-9));
    const double start = cuts_.back();
    for (int k = 1; k <= parts; ++k) cuts_.push_back(start + (end - start) * k / parts);
  }
  cuts_.back() = length;

  // The leading eigenvalues at two resolutions; the prefix on which they agree is resolved.
  const auto coarse = Modes(kModePoints[0]);
  modes_ = Modes(kModePoints[1]);
  mode_points_ = kModePoints[1];
  const double scale = a_min_ / (length * length);
  std::size_t resolved = 0;
  while (resolved < std::min(coarse.size(), modes_.size()) &&
         std::abs(coarse[resolved].eigenvalue - modes_[resolved].eigenvalue) <=
             1e-9 * std::max(scale, std::abs(modes_[resolved].eigenvalue))) {
    ++resolved;
  }
  modes_.resize(resolved);
  double shortest = length;
  for (std::size_t k = 0; k + 1 < cuts_.size(); ++k) shortest = std::min(shortest, cuts_[k + 1] - cuts_[k]);
  PDEODE_THROW_UNLESS(!modes_.empty() && modes_.back().eigenvalue < 0.0,
                      "heat_rod: {}: the leading eigenvalues do not converge under collocation: the interval ends cut "
                      "the rod into pieces down to {:.3g} m (at least 1e-4 of the rod works), or a = '{}' or r = '{}' "
                      "varies too fast on a piece",
                      config_.key_path, shortest, config_.a, config_.r);
}

double HeatRodModel::A(double x) const {
  const std::lock_guard lock(expression_mutex_);
  return a_expr_(x);
}

double HeatRodModel::R(double x) const {
  const std::lock_guard lock(expression_mutex_);
  return r_expr_(x);
}

std::vector<HeatRodModel::Piece> HeatRodModel::Sample(int points) const {
  const int n = points;
  Eigen::VectorXd t(n + 1);
  for (int k = 0; k <= n; ++k) t(k) = std::sin(kPi * (2 * k - n) / (2.0 * n));  // −cos(πk/n), symmetric
  const auto [d_reference, d2_reference] = ChebyshevDifferentiation(n);
  const Eigen::VectorXd cc = ClenshawCurtis(n);
  std::vector<Piece> pieces;
  for (std::size_t k = 0; k + 1 < cuts_.size(); ++k) {
    Piece piece;
    piece.left = cuts_[k];
    piece.right = cuts_[k + 1];
    const double half = 0.5 * (piece.right - piece.left);
    piece.x = piece.left + half * (t.array() + 1.0);
    piece.x(0) = piece.left;
    piece.x(n) = piece.right;
    piece.D = d_reference / half;
    piece.D2 = d2_reference / (half * half);
    piece.weights = cc * half;
    piece.a.resize(n + 1);
    piece.r.resize(n + 1);
    {
      const std::lock_guard lock(expression_mutex_);
      for (int i = 0; i <= n; ++i) {
        piece.a(i) = a_expr_(piece.x(i));
        piece.r(i) = r_expr_(piece.x(i));
      }
    }
    piece.da = piece.D * piece.a;
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

double HeatRodModel::Integrate(const std::vector<Piece>& pieces, const std::vector<Eigen::VectorXd>& v,
                               const Interval& interval) const {
  double total = 0.0;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const double middle = 0.5 * (pieces[k].left + pieces[k].right);
    if (middle > interval.from && middle < interval.to) total += pieces[k].weights.dot(v[k]);
  }
  return total;
}

// ---------------------------------------------------------------------------------------------
// Exact view
// ---------------------------------------------------------------------------------------------

int HeatRodModel::PointsFor(Complex s) const {
  double longest = 0.0;
  for (std::size_t k = 0; k + 1 < cuts_.size(); ++k) longest = std::max(longest, cuts_[k + 1] - cuts_[k]);
  // A boundary layer of width δ = √(a/|s|) on a piece of length L needs about 2√(L/δ)… points on
  // the Chebyshev grid's clustered ends; 2 √(|s| L² / a) more than the base keeps G to ~1e-13.
  const double layers = std::sqrt(std::abs(s) * longest * longest / a_min_);
  return static_cast<int>(std::clamp(kBasePoints + std::ceil(2.0 * layers), double{kBasePoints}, double{kMaxPoints}));
}

Eigen::MatrixXcd HeatRodModel::Solve(const std::vector<Piece>& pieces, Complex s) const {
  const auto pieces_count = static_cast<Eigen::Index>(pieces.size());
  const Eigen::Index n = pieces.front().x.size() - 1;
  const Eigen::Index size = pieces_count * (n + 1);
  const Eigen::Index distributed = static_cast<Eigen::Index>(config_.inputs.size());
  const Eigen::Index m = distributed + (config_.flux_input == FluxInput::kNone ? 0 : 1);
  std::vector<Eigen::Triplet<Complex>> entries;
  Eigen::MatrixXcd rhs = Eigen::MatrixXcd::Zero(size, m);
  const auto end_row = [&](Eigen::Index row, const Piece& piece, Eigen::Index base, Eigen::Index at,
                           EndCondition condition) {
    if (condition == EndCondition::kDirichlet) {
      entries.emplace_back(row, base + at, 1.0);
    } else {
      for (Eigen::Index j = 0; j <= n; ++j) entries.emplace_back(row, base + j, piece.D(at, j));
    }
  };
  for (Eigen::Index k = 0; k < pieces_count; ++k) {
    const Piece& piece = pieces[static_cast<std::size_t>(k)];
    const Eigen::Index base = k * (n + 1);
    const Eigen::MatrixXd& d2 = piece.D2;
    // Inner points: s z − a z_xx − a_x z_x − r z = f.
    for (Eigen::Index i = 1; i < n; ++i) {
      for (Eigen::Index j = 0; j <= n; ++j) {
        Complex value = -piece.a(i) * d2(i, j) - piece.da(i) * piece.D(i, j);
        if (i == j) value += s - piece.r(i);
        entries.emplace_back(base + i, base + j, value);
      }
    }
    // First point: the left end condition, or z_x continuous with the previous piece.
    if (k == 0) {
      end_row(base, piece, base, 0, config_.left);
    } else {
      const Piece& previous = pieces[static_cast<std::size_t>(k - 1)];
      const Eigen::Index previous_base = base - (n + 1);
      for (Eigen::Index j = 0; j <= n; ++j) {
        entries.emplace_back(base, previous_base + j, previous.D(n, j));
        entries.emplace_back(base, base + j, -piece.D(0, j));
      }
    }
    // Last point: the right end condition, or z continuous with the next piece.
    if (k == pieces_count - 1) {
      end_row(base + n, piece, base, n, config_.right);
    } else {
      entries.emplace_back(base + n, base + n, 1.0);
      entries.emplace_back(base + n, base + n + 1, -1.0);
    }
    const double middle = 0.5 * (piece.left + piece.right);
    for (Eigen::Index j = 0; j < distributed; ++j) {
      const Interval& interval = config_.inputs[static_cast<std::size_t>(j)];
      if (middle > interval.from && middle < interval.to) {
        rhs.col(j).segment(base + 1, n - 1).setConstant(1.0 / interval.length());
      }
    }
  }
  if (config_.flux_input == FluxInput::kLeft) rhs(0, m - 1) = 1.0;        // z_x(0) = u
  if (config_.flux_input == FluxInput::kRight) rhs(size - 1, m - 1) = 1.0;  // z_x(ℓ) = u
  Eigen::SparseMatrix<Complex> matrix(size, size);
  matrix.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<Complex>> lu;
  lu.compute(matrix);
  PDEODE_THROW_UNLESS(lu.info() == Eigen::Success,
                      "heat_rod: s = {}{:+}i is an eigenvalue of the rod (the collocation system is singular)",
                      s.real(), s.imag());
  return lu.solve(rhs);
}

Eigen::MatrixXcd HeatRodModel::CollocationTransferFunction(Complex s, int points) const {
  const auto pieces = Sample(points);
  const Eigen::MatrixXcd z = Solve(pieces, s);
  const Eigen::Index n = points;
  const auto q = static_cast<Eigen::Index>(config_.outputs.size());
  Eigen::MatrixXcd g(q, z.cols());
  for (Eigen::Index i = 0; i < q; ++i) {
    const Interval& interval = config_.outputs[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < z.cols(); ++j) {
      Complex total = 0.0;
      for (std::size_t k = 0; k < pieces.size(); ++k) {
        const double middle = 0.5 * (pieces[k].left + pieces[k].right);
        if (middle > interval.from && middle < interval.to) {
          total += pieces[k].weights.cast<Complex>().dot(
              z.col(j).segment(static_cast<Eigen::Index>(k) * (n + 1), n + 1));
        }
      }
      g(i, j) = total / interval.length();
    }
  }
  return g;
}

Eigen::MatrixXcd HeatRodModel::TransferFunction(Complex s) const {
  return CollocationTransferFunction(s, PointsFor(s));
}

// The eigenproblem (a φ_x)_x + r φ = λ φ on the same collocation: the end and continuity rows
// C_E φ_E + C_I φ_I = 0 give the piece-end values φ_E = −C_E⁻¹ C_I φ_I, which leaves a standard
// eigenproblem on the inner points.
std::vector<HeatRodModel::Mode> HeatRodModel::Modes(int points) const {
  const auto pieces = Sample(points);
  const auto pieces_count = static_cast<Eigen::Index>(pieces.size());
  const Eigen::Index n = points;
  const Eigen::Index size = pieces_count * (n + 1);
  const Eigen::Index inner = pieces_count * (n - 1), ends = 2 * pieces_count;
  std::vector<Eigen::Index> inner_index(static_cast<std::size_t>(size), -1), end_index(static_cast<std::size_t>(size), -1);
  Eigen::Index next_inner = 0, next_end = 0;
  for (Eigen::Index i = 0; i < size; ++i) {
    const Eigen::Index local = i % (n + 1);
    if (local == 0 || local == n) end_index[static_cast<std::size_t>(i)] = next_end++;
    else inner_index[static_cast<std::size_t>(i)] = next_inner++;
  }
  Eigen::MatrixXd operator_rows = Eigen::MatrixXd::Zero(inner, size);  // (a φ_x)_x + r φ at inner points
  Eigen::MatrixXd constraints = Eigen::MatrixXd::Zero(ends, size);
  for (Eigen::Index k = 0; k < pieces_count; ++k) {
    const Piece& piece = pieces[static_cast<std::size_t>(k)];
    const Eigen::Index base = k * (n + 1);
    const Eigen::MatrixXd& d2 = piece.D2;
    for (Eigen::Index i = 1; i < n; ++i) {
      const Eigen::Index row = inner_index[static_cast<std::size_t>(base + i)];
      operator_rows.block(row, base, 1, n + 1) = piece.a(i) * d2.row(i) + piece.da(i) * piece.D.row(i);
      operator_rows(row, base + i) += piece.r(i);
    }
    const Eigen::Index first = 2 * k, last = 2 * k + 1;
    if (k == 0) {
      if (config_.left == EndCondition::kDirichlet) constraints(first, base) = 1.0;
      else constraints.block(first, base, 1, n + 1) = piece.D.row(0);
    } else {
      constraints.block(first, base - (n + 1), 1, n + 1) = pieces[static_cast<std::size_t>(k - 1)].D.row(n);
      constraints.block(first, base, 1, n + 1) -= piece.D.row(0);
    }
    if (k == pieces_count - 1) {
      if (config_.right == EndCondition::kDirichlet) constraints(last, base + n) = 1.0;
      else constraints.block(last, base, 1, n + 1) = piece.D.row(n);
    } else {
      constraints(last, base + n) = 1.0;
      constraints(last, base + n + 1) = -1.0;
    }
  }
  const auto columns = [&](const Eigen::MatrixXd& full, const std::vector<Eigen::Index>& index, Eigen::Index count) {
    Eigen::MatrixXd part(full.rows(), count);
    for (std::size_t i = 0; i < index.size(); ++i) {
      if (index[i] >= 0) part.col(index[i]) = full.col(static_cast<Eigen::Index>(i));
    }
    return part;
  };
  const Eigen::MatrixXd end_from_inner =
      -columns(constraints, end_index, ends).partialPivLu().solve(columns(constraints, inner_index, inner));
  const Eigen::MatrixXd reduced =
      columns(operator_rows, inner_index, inner) + columns(operator_rows, end_index, ends) * end_from_inner;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(reduced);
  PDEODE_THROW_UNLESS(solver.info() == Eigen::Success, "heat_rod: the collocation eigenproblem did not converge");
  std::vector<Eigen::Index> order(static_cast<std::size_t>(inner));
  for (Eigen::Index i = 0; i < inner; ++i) order[static_cast<std::size_t>(i)] = i;
  const Eigen::VectorXcd values = solver.eigenvalues();
  std::sort(order.begin(), order.end(), [&](Eigen::Index i, Eigen::Index j) { return values(i).real() > values(j).real(); });
  std::vector<Mode> modes;
  for (const Eigen::Index i : order) {
    // Self-adjoint: the eigenvalues are real. The spurious complex ones of the collocation lie
    // far out on the left, so the list stops at the first.
    if (std::abs(values(i).imag()) > 1e-8 * std::max(1.0, std::abs(values(i)))) break;
    const Eigen::VectorXd inner_values = solver.eigenvectors().col(i).real();
    const Eigen::VectorXd end_values = end_from_inner * inner_values;
    Mode mode;
    mode.eigenvalue = values(i).real();
    double norm = 0.0;
    for (Eigen::Index k = 0; k < pieces_count; ++k) {
      Eigen::VectorXd phi(n + 1);
      for (Eigen::Index j = 0; j <= n; ++j) {
        const auto at = static_cast<std::size_t>(k * (n + 1) + j);
        phi(j) = inner_index[at] >= 0 ? inner_values(inner_index[at]) : end_values(end_index[at]);
      }
      norm += pieces[static_cast<std::size_t>(k)].weights.dot(phi.cwiseProduct(phi));
      mode.phi.push_back(std::move(phi));
    }
    for (auto& phi : mode.phi) phi /= std::sqrt(norm);  // ∫ φ² = 1
    // The Rayleigh quotient λ = ∫ (r φ² − a φ_x²) (∫ φ² = 1; the end terms a φ φ_x vanish at
    // Dirichlet and Neumann ends) is stationary at the eigenfunction: its error is the square of
    // φ's, where the eigenvalue of the collocation matrix carries that matrix's rounding (~1e-10).
    double rayleigh = 0.0;
    for (Eigen::Index k = 0; k < pieces_count; ++k) {
      const Piece& piece = pieces[static_cast<std::size_t>(k)];
      const Eigen::VectorXd& phi = mode.phi[static_cast<std::size_t>(k)];
      const Eigen::VectorXd slope = piece.D * phi;
      rayleigh += piece.weights.dot((piece.r.cwiseProduct(phi.cwiseProduct(phi)) -
                                     piece.a.cwiseProduct(slope.cwiseProduct(slope))).eval());
    }
    mode.eigenvalue = rayleigh;
    modes.push_back(std::move(mode));
    if (modes.size() >= 64) break;
  }
  return modes;
}

std::vector<Complex> HeatRodModel::KnownEigenvalues(int count) const {
  std::vector<Complex> result;
  for (const auto& mode : modes_) {
    if (static_cast<int>(result.size()) >= count) break;
    result.emplace_back(mode.eigenvalue, 0.0);
  }
  return result;
}

std::vector<UnstableMode> HeatRodModel::UnstableModes() const {
  const double tolerance = 1e-9 * a_min_ / (config_.length * config_.length);
  const auto pieces = Sample(mode_points_);
  std::vector<UnstableMode> result;
  for (const auto& mode : modes_) {
    if (mode.eigenvalue < -tolerance) break;
    UnstableMode entry;
    entry.eigenvalue = std::max(mode.eigenvalue, 0.0);
    // ψ = φ (∫ φ² = 1 and the operator is self-adjoint on L²): C φ and ⟨B, ψ⟩ are averages of φ.
    entry.output_coupling.resize(static_cast<Eigen::Index>(config_.outputs.size()));
    for (std::size_t i = 0; i < config_.outputs.size(); ++i) {
      entry.output_coupling(static_cast<Eigen::Index>(i)) =
          Integrate(pieces, mode.phi, config_.outputs[i]) / config_.outputs[i].length();
    }
    const auto distributed = static_cast<Eigen::Index>(config_.inputs.size());
    entry.input_coupling.resize(distributed + (config_.flux_input == FluxInput::kNone ? 0 : 1));
    for (Eigen::Index j = 0; j < distributed; ++j) {
      const Interval& interval = config_.inputs[static_cast<std::size_t>(j)];
      entry.input_coupling(j) = Integrate(pieces, mode.phi, interval) / interval.length();
    }
    if (config_.flux_input == FluxInput::kLeft) entry.input_coupling(distributed) = -A(0.0) * mode.phi.front()(0);
    if (config_.flux_input == FluxInput::kRight) {
      entry.input_coupling(distributed) = A(config_.length) * mode.phi.back()(mode.phi.back().size() - 1);
    }
    entry.description = fmt::format("eigenvalue {:.6g} of the neumann-neumann rod (collocation)", mode.eigenvalue);
    result.push_back(std::move(entry));
  }
  return result;
}

ModelInfo HeatRodModel::Info() const {
  ModelInfo info;
  info.roles = {Role::kActuator, Role::kSensor};
  for (const auto& interval : config_.inputs) info.input_names.push_back("u on " + Text(interval));
  if (config_.flux_input == FluxInput::kLeft) info.input_names.emplace_back("z_x(0)");
  if (config_.flux_input == FluxInput::kRight) info.input_names.push_back(fmt::format("z_x({:g})", config_.length));
  for (const auto& interval : config_.outputs) info.output_names.push_back("mean z on " + Text(interval));
  info.stiffness = StiffnessClass::kParabolic;
  info.default_resolution = 100;
  info.declared_order = 2.0;
  const double tolerance = 1e-9 * a_min_ / (config_.length * config_.length);
  for (const auto& mode : modes_) {
    if (mode.eigenvalue < -tolerance) {
      info.stable_part_abscissa = mode.eigenvalue;
      break;
    }
  }
  info.input_admissible = true;
  const auto end_text = [](EndCondition condition, const std::string& at) {
    return condition == EndCondition::kDirichlet ? "z(" + at + ") = 0" : "z_x(" + at + ") = 0";
  };
  info.description = fmt::format("heat rod z_t = (a z_x)_x + r z + b u on (0, {:g}), a = {}, r = {}; {}, {}; "
                                 "{} distributed input(s){}, {} interval average(s)",
                                 config_.length, config_.a, config_.r, end_text(config_.left, "0"),
                                 end_text(config_.right, fmt::format("{:g}", config_.length)), config_.inputs.size(),
                                 config_.flux_input == FluxInput::kNone ? "" : " and a boundary flux input",
                                 config_.outputs.size());
  return info;
}

// ---------------------------------------------------------------------------------------------
// Discrete view
// ---------------------------------------------------------------------------------------------

// Lumped-mass linear elements on x_j = j h: W z' = −K z + W diag(r_j) z + F u with K the stiffness
// matrix for a at the midpoints (K's rows are the conservative differences a_{j±½}(z_{j±1} − z_j)/h),
// W the trapezoid weights, F_jk = ∫ b_k φ_j and a boundary flux −a(0) u at node 0 (or +a(ℓ) u at N).
DiscreteSystem HeatRodModel::Discretize(int resolution) const {
  PDEODE_THROW_UNLESS(resolution >= 2 && resolution <= 50'000'000,
                      "heat_rod: resolution N = {} is out of range; expected 2 <= N <= 5e7", resolution);
  const int cells = resolution;
  const double length = config_.length;
  const double h = length / cells;
  std::vector<int> state(static_cast<std::size_t>(cells + 1));
  int n = 0;
  for (int j = 0; j <= cells; ++j) {
    const bool eliminated = (j == 0 && config_.left == EndCondition::kDirichlet) ||
                            (j == cells && config_.right == EndCondition::kDirichlet);
    state[static_cast<std::size_t>(j)] = eliminated ? -1 : n++;
  }
  const auto node = [&](int j) { return j * h; };
  const auto weight = [&](int j) { return (j == 0 || j == cells) ? 0.5 * h : h; };
  const auto index = [&](int j) { return state[static_cast<std::size_t>(j)]; };

  std::vector<Eigen::Triplet<double>> a_entries, gram_entries;
  {
    const std::lock_guard lock(expression_mutex_);
    for (int c = 0; c < cells; ++c) {
      const double a = a_expr_(node(c) + 0.5 * h);
      PDEODE_THROW_UNLESS(a > 0.0, "heat_rod: {}.a = '{}' is {:g} at x = {:g}; expected > 0", config_.key_path,
                          config_.a, a, node(c) + 0.5 * h);
      const int left = index(c), right = index(c + 1);
      const double k = a / h;
      if (left >= 0) {
        a_entries.emplace_back(left, left, -k / weight(c));
        if (right >= 0) a_entries.emplace_back(left, right, k / weight(c));
      }
      if (right >= 0) {
        a_entries.emplace_back(right, right, -k / weight(c + 1));
        if (left >= 0) a_entries.emplace_back(right, left, k / weight(c + 1));
      }
    }
    for (int j = 0; j <= cells; ++j) {
      if (index(j) < 0) continue;
      a_entries.emplace_back(index(j), index(j), r_expr_(node(j)));
      gram_entries.emplace_back(index(j), index(j), weight(j));
    }
  }
  const auto distributed = static_cast<int>(config_.inputs.size());
  const int m = distributed + (config_.flux_input == FluxInput::kNone ? 0 : 1);
  const auto q = static_cast<int>(config_.outputs.size());
  // Only the nodes whose hat functions meet an interval: j in [from/h − 1, to/h + 1].
  const auto overlaps = [&](const Interval& interval, auto&& add) {
    const int first = std::max(0, static_cast<int>(std::floor(interval.from / h)) - 1);
    const int last = std::min(cells, static_cast<int>(std::ceil(interval.to / h)) + 1);
    for (int j = first; j <= last; ++j) {
      if (index(j) < 0) continue;
      const double overlap = HatOverlap(node(j), h, interval.from, interval.to);
      if (overlap != 0.0) add(j, overlap / interval.length());
    }
  };
  std::vector<Eigen::Triplet<double>> b_entries, c_entries;
  for (int k = 0; k < distributed; ++k) {
    overlaps(config_.inputs[static_cast<std::size_t>(k)],
             [&](int j, double value) { b_entries.emplace_back(index(j), k, value / weight(j)); });
  }
  if (config_.flux_input == FluxInput::kLeft) b_entries.emplace_back(index(0), m - 1, -A(0.0) / weight(0));
  if (config_.flux_input == FluxInput::kRight) b_entries.emplace_back(index(cells), m - 1, A(length) / weight(cells));
  for (int i = 0; i < q; ++i) {
    overlaps(config_.outputs[static_cast<std::size_t>(i)],
             [&](int j, double value) { c_entries.emplace_back(i, index(j), value); });
  }

  DiscreteSystem system;
  system.A.resize(n, n);
  system.A.setFromTriplets(a_entries.begin(), a_entries.end());
  system.B.resize(n, m);
  system.B.setFromTriplets(b_entries.begin(), b_entries.end());
  system.C.resize(q, n);
  system.C.setFromTriplets(c_entries.begin(), c_entries.end());
  system.D.resize(q, m);
  system.gram.resize(n, n);
  system.gram.setFromTriplets(gram_entries.begin(), gram_entries.end());
  Eigen::VectorXd nodes(cells + 1);
  std::vector<Eigen::Triplet<double>> profile_entries;
  for (int j = 0; j <= cells; ++j) {
    nodes(j) = node(j);
    if (index(j) >= 0) profile_entries.emplace_back(j, index(j), 1.0);
  }
  system.nodes = nodes;
  ProfileMap profile;
  profile.name = "z";
  profile.map.resize(cells + 1, n);
  profile.map.setFromTriplets(profile_entries.begin(), profile_entries.end());
  system.profiles.push_back(std::move(profile));
  return system;
}

}  // namespace pdeode::plugins::heat_rod
