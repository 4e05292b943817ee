#include "plugins/heat_plate/heat_plate_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <set>
#include <utility>

#include "pdeode/core/error.h"

namespace pdeode::plugins::heat_plate {
namespace {

using Triplet = Eigen::Triplet<double>;
using Kind = EdgeCondition::Kind;

constexpr double kPi = 3.14159265358979323846;
/// Terms of G(s_ref) when the output segment touches the input edge: the rest is below
/// 1e-10 of the largest term (terms ~ k^-3).
constexpr int kReferenceTerms = 1 << 16;
/// More unstable modes than this are refused: each is moved into the ODE.
constexpr int kMaxUnstableModes = 16;
/// (N_x + 1)(N_y + 1) above this is refused before anything is allocated: at 1000 x 1000 cells
/// (10⁶ nodes) Example 5.1's output-feedback run takes 7 minutes and 5.2 GB on two cores (500 x
/// 500: 50 s and 1.2 GB), and the sparse factors' fill grows faster than the nodes
/// (tools/bench/README.md). The host's memory check (pde.resolution) comes on top.
constexpr double kMaxNodes = 1.1e6;

constexpr const char* kEdgeNames[4] = {"left", "right", "bottom", "top"};

Edge EdgeFromName(const std::string& name) {
  for (int i = 0; i < 4; ++i) {
    if (name == kEdgeNames[i]) return static_cast<Edge>(i);
  }
  throw InputError(fmt::format("heat_plate: edge '{}' is not one of left|right|bottom|top", name));
}

bool Vertical(Edge edge) { return edge == Edge::kLeft || edge == Edge::kRight; }

Edge Opposite(Edge edge) {
  switch (edge) {
    case Edge::kLeft: return Edge::kRight;
    case Edge::kRight: return Edge::kLeft;
    case Edge::kBottom: return Edge::kTop;
    case Edge::kTop: return Edge::kBottom;
  }
  return edge;
}

/// The distance of (x, y) from `edge` of the plate (0, l_x) × (0, l_y).
double DistanceFromEdge(Edge edge, double x, double y, double lx, double ly) {
  switch (edge) {
    case Edge::kLeft: return x;
    case Edge::kRight: return lx - x;
    case Edge::kBottom: return y;
    case Edge::kTop: return ly - y;
  }
  return 0.0;
}

const char* KindName(Kind kind) {
  switch (kind) {
    case Kind::kNeumann: return "neumann";
    case Kind::kDirichlet: return "dirichlet";
    case Kind::kRobin: return "robin";
  }
  return "?";
}

/// ∫_{low}^{high} of the hat function of the node at `center` (spacing h), [low, high] inside
/// the edge: the exact weight of that node in ∫_seg v for a piecewise-linear v.
double HatIntegral(double center, double h, double low, double high) {
  double total = 0.0;
  // Rising side on [center − h, center]: u/h with u = τ − (center − h).
  const double a = std::max(low, center - h), b = std::min(high, center);
  if (b > a) {
    const double ua = a - (center - h), ub = b - (center - h);
    total += (ub * ub - ua * ua) / (2.0 * h);
  }
  // Falling side on [center, center + h]: v/h with v = (center + h) − τ.
  const double c = std::max(low, center), d = std::min(high, center + h);
  if (d > c) {
    const double vc = center + h - c, vd = center + h - d;
    total += (vc * vc - vd * vd) / (2.0 * h);
  }
  return total;
}

}  // namespace

const char* ToString(Edge edge) { return kEdgeNames[static_cast<int>(edge)]; }

const ParameterSchema& HeatPlateSchema() {
  static const ParameterSchema schema = [] {
    ParameterSchema s;
    s.AddReal("length_x", 1.0, "m", "side L_x of the plate (0, L_x) x (0, L_y)", Range::AboveUpTo(0.0, 1e3));
    s.AddReal("length_y", 1.0, "m", "side L_y", Range::AboveUpTo(0.0, 1e3));
    s.AddReal("diffusivity", 1.0, "m^2/s", "a in z_t = a (z_xx + z_yy) + r z", Range::AboveUpTo(0.0, 1e6));
    s.AddReal("reaction", 0.0, "1/s", "r in z_t = a (z_xx + z_yy) + r z (r > 0: unstable modes, moved into the ODE)",
              Range::Between(-1e6, 1e6));
    for (const char* edge : kEdgeNames) {
      s.AddChoice(edge, "neumann", {"neumann", "dirichlet", "robin"},
                  fmt::format("condition on the {} edge: dz/dn = 0, z = 0, or dz/dn + beta z = 0 (n the outward normal)", edge));
    }
    for (const char* edge : kEdgeNames) {
      s.AddReal(fmt::format("{}_robin", edge), 1.0, "1/m",
                fmt::format("beta of the {} edge when it is robin", edge), Range::AboveUpTo(0.0, 1e6));
    }
    s.AddChoice("input_edge", "right", {"left", "right", "bottom", "top"},
                "edge whose segment carries the input flux dz/dn (+ beta z) = u (not a dirichlet edge)");
    s.AddReal("input_from", 0.0, "", "start of the input segment, a fraction of the edge from its lower/left end",
              Range::Between(0.0, 1.0));
    s.AddReal("input_to", 1.0, "", "end of the input segment (fraction of the edge)", Range::Between(0.0, 1.0));
    s.AddChoice("output_edge", "left", {"left", "right", "bottom", "top"},
                "edge whose segment the output averages z over (not a dirichlet edge)");
    s.AddReal("output_from", 0.0, "", "start of the output segment (fraction of the edge)", Range::Between(0.0, 1.0));
    s.AddReal("output_to", 1.0, "", "end of the output segment (fraction of the edge)", Range::Between(0.0, 1.0));
    s.AddChoice("input2_edge", "none", {"none", "left", "right", "bottom", "top"},
                "edge of a second input segment (a second column of B), or none");
    s.AddReal("input2_from", 0.0, "", "start of the second input segment (fraction of its edge)", Range::Between(0.0, 1.0));
    s.AddReal("input2_to", 1.0, "", "end of the second input segment (fraction of its edge)", Range::Between(0.0, 1.0));
    s.AddChoice("output2_edge", "none", {"none", "left", "right", "bottom", "top"},
                "edge of a second output segment (the mean of z over it, a second row of C), or none");
    s.AddReal("output2_from", 0.0, "", "start of the second output segment (fraction of its edge)", Range::Between(0.0, 1.0));
    s.AddReal("output2_to", 1.0, "", "end of the second output segment (fraction of its edge)", Range::Between(0.0, 1.0));
    s.AddChoice("output", "edge_mean", {"edge_mean", "point"},
                "the output: the mean of z on the output segment, or z at the point (output_x, output_y)");
    s.AddReal("output_x", 0.5, "", "output: point: x of the point, a fraction of L_x", Range::Between(0.0, 1.0));
    s.AddReal("output_y", 0.5, "", "output: point: y of the point, a fraction of L_y", Range::Between(0.0, 1.0));
    return s;
  }();
  return schema;
}

PlateConfig ConfigFromParameters(const ParameterSet& parameters) {
  PlateConfig config;
  config.length_x = parameters.GetReal("length_x");
  config.length_y = parameters.GetReal("length_y");
  config.diffusivity = parameters.GetReal("diffusivity");
  config.reaction = parameters.GetReal("reaction");
  for (int i = 0; i < 4; ++i) {
    const std::string& kind = parameters.GetString(kEdgeNames[i]);
    EdgeCondition& condition = config.edges[static_cast<std::size_t>(i)];
    condition.kind = kind == "dirichlet" ? Kind::kDirichlet : kind == "robin" ? Kind::kRobin : Kind::kNeumann;
    condition.beta = condition.kind == Kind::kRobin ? parameters.GetReal(fmt::format("{}_robin", kEdgeNames[i])) : 0.0;
  }
  config.inputs = {Segment{EdgeFromName(parameters.GetString("input_edge")), parameters.GetReal("input_from"),
                           parameters.GetReal("input_to")}};
  PlateOutput first;
  first.segment = {EdgeFromName(parameters.GetString("output_edge")), parameters.GetReal("output_from"),
                   parameters.GetReal("output_to")};
  first.point = parameters.GetString("output") == "point";
  first.x = parameters.GetReal("output_x");
  first.y = parameters.GetReal("output_y");
  config.outputs = {first};
  if (parameters.GetString("input2_edge") != "none") {
    config.inputs.push_back({EdgeFromName(parameters.GetString("input2_edge")), parameters.GetReal("input2_from"),
                             parameters.GetReal("input2_to")});
  }
  if (parameters.GetString("output2_edge") != "none") {
    PlateOutput second;
    second.segment = {EdgeFromName(parameters.GetString("output2_edge")), parameters.GetReal("output2_from"),
                      parameters.GetReal("output2_to")};
    config.outputs.push_back(second);
  }
  for (std::size_t i = 0; i < config.inputs.size(); ++i) {
    const Segment& input = config.inputs[i];
    const std::string prefix = i == 0 ? "input" : "input2";
    PDEODE_THROW_UNLESS(input.to - input.from >= 1e-6,
                        "heat_plate: {} = {:g} must exceed {} = {:g} (by 1e-6 at least): the input segment is empty",
                        parameters.Key(prefix + "_to"), input.to, parameters.Key(prefix + "_from"), input.from);
    PDEODE_THROW_UNLESS(config.edges[static_cast<std::size_t>(input.edge)].kind != Kind::kDirichlet,
                        "heat_plate: {} = {} is a dirichlet edge (z = 0 there); a flux input needs a neumann or robin edge",
                        parameters.Key(prefix + "_edge"), ToString(input.edge));
  }
  for (std::size_t i = 0; i < config.outputs.size(); ++i) {
    const PlateOutput& output = config.outputs[i];
    const std::string prefix = i == 0 ? "output" : "output2";
    if (output.point) continue;
    PDEODE_THROW_UNLESS(output.segment.to - output.segment.from >= 1e-6,
                        "heat_plate: {} = {:g} must exceed {} = {:g} (by 1e-6 at least): the output segment is empty",
                        parameters.Key(prefix + "_to"), output.segment.to, parameters.Key(prefix + "_from"),
                        output.segment.from);
    PDEODE_THROW_UNLESS(config.edges[static_cast<std::size_t>(output.segment.edge)].kind != Kind::kDirichlet,
                        "heat_plate: {} = {} is a dirichlet edge, where z = 0: the output would be identically zero",
                        parameters.Key(prefix + "_edge"), ToString(output.segment.edge));
  }
  if (!first.point) return config;
  // The point's distance from each input edge, as a fraction of the plate across it: the series
  // falls off like e^{−κ_k ν}, too slowly on the input edge itself (and on a Dirichlet edge z = 0).
  for (const Segment& input : config.inputs) {
    const double across = DistanceFromEdge(input.edge, first.x, first.y, 1.0, 1.0);
    PDEODE_THROW_UNLESS(across >= 1e-3,
                        "heat_plate: the output point ({}, {}) = ({:g}, {:g}) lies within 0.1 % of the input edge, "
                        "where the point value of the series converges too slowly; move it off the edge "
                        "or use output: edge_mean", parameters.Key("output_x"), parameters.Key("output_y"),
                        first.x, first.y);
  }
  const auto on = [&](Edge edge) {
    return DistanceFromEdge(edge, first.x, first.y, 1.0, 1.0) == 0.0 &&
           config.edges[static_cast<std::size_t>(edge)].kind == Kind::kDirichlet;
  };
  for (const Edge edge : {Edge::kLeft, Edge::kRight, Edge::kBottom, Edge::kTop}) {
    PDEODE_THROW_UNLESS(!on(edge), "heat_plate: the output point ({:g}, {:g}) lies on the dirichlet {} edge, where z = 0",
                        first.x, first.y, ToString(edge));
  }
  return config;
}

SeparatedSeries::SeparatedSeries(const PlateConfig& config, const Segment& input, const PlateOutput& output,
                                 const ModeFamily& modes_x, const ModeFamily& modes_y)
    : diffusivity_(config.diffusivity), reaction_(config.reaction) {
  const Edge in = input.edge, out = output.segment.edge;
  const bool vertical = Vertical(in);
  tangential_ = vertical ? &modes_y : &modes_x;
  normal_length_ = vertical ? config.length_x : config.length_y;
  const double tangential_length = tangential_->length();
  input_condition_ = config.edges[static_cast<std::size_t>(in)];
  opposite_condition_ = config.edges[static_cast<std::size_t>(Opposite(in))];
  input_low_ = input.from * tangential_length;
  input_high_ = input.to * tangential_length;
  if (output.point) {
    output_place_ = OutputPlace::kPoint;
    const double x = output.x * config.length_x, y = output.y * config.length_y;
    side_tau_ = vertical ? y : x;
    point_nu_ = DistanceFromEdge(in, x, y, config.length_x, config.length_y);
    decay_distance_ = point_nu_;
  } else if (out == in || out == Opposite(in)) {
    output_place_ = out == in ? OutputPlace::kInputEdge : OutputPlace::kOppositeEdge;
    output_low_ = output.segment.from * tangential_length;
    output_high_ = output.segment.to * tangential_length;
    decay_distance_ = out == in ? 0.0 : normal_length_;
  } else {
    // A side edge: it runs along ν, the distance from the input edge.
    output_place_ = OutputPlace::kSideEdge;
    side_tau_ = (out == Edge::kLeft || out == Edge::kBottom) ? 0.0 : tangential_length;
    const double from = output.segment.from * normal_length_, to = output.segment.to * normal_length_;
    const bool measured_from_input = in == Edge::kLeft || in == Edge::kBottom;
    output_low_ = measured_from_input ? from : normal_length_ - to;
    output_high_ = measured_from_input ? to : normal_length_ - from;
    decay_distance_ = output_low_;
  }
  kummer_ = decay_distance_ < 40.0 * tangential_length / (kPi * 2048.0);
  if (output_place_ == OutputPlace::kInputEdge || output_place_ == OutputPlace::kOppositeEdge) {
    // The segments' factors do not depend on s: every term the series takes at |s| ≲ 10⁴, once.
    const double terms = kummer_ ? kReferenceTerms : 40.0 * tangential_length / (kPi * decay_distance_) + 64.0;
    segment_factors_.resize(static_cast<std::size_t>(std::min(terms, static_cast<double>(kReferenceTerms))));
    for (std::size_t k = 0; k < segment_factors_.size(); ++k) segment_factors_[k] = ComputedSegmentFactor(static_cast<int>(k));
  }
  if (kummer_) {
    const Complex reference = reaction_ + diffusivity_;  // s_ref: m_k = 1 + κ_k²
    reference_terms_.resize(kReferenceTerms);
    // Smallest terms first, so the rounding of the large ones does not swamp them.
    for (int k = kReferenceTerms - 1; k >= 0; --k) {
      reference_terms_[static_cast<std::size_t>(k)] = Term(k, reference);
    }
    for (int k = kReferenceTerms - 1; k >= 0; --k) reference_sum_ += reference_terms_[static_cast<std::size_t>(k)];
  }
}

HeatPlateModel::HeatPlateModel(PlateConfig config)
    : config_(config),
      modes_x_(config.length_x, config.edges[0], config.edges[1]),
      modes_y_(config.length_y, config.edges[2], config.edges[3]) {
  for (const PlateOutput& output : config_.outputs) {
    std::vector<SeparatedSeries> row;
    for (const Segment& input : config_.inputs) row.emplace_back(config_, input, output, modes_x_, modes_y_);
    series_.push_back(std::move(row));
  }
  const std::vector<PlateMode> leading = LargestModes(kMaxUnstableModes + 1);
  for (const auto& mode : leading) {
    if (mode.lambda >= 0.0) unstable_.push_back(mode);
  }
  PDEODE_THROW_UNLESS(static_cast<int>(unstable_.size()) <= kMaxUnstableModes,
                      "heat_plate: reaction {:g} leaves more than {} unstable modes; lower pde.parameters.reaction",
                      config_.reaction, kMaxUnstableModes);
  for (std::size_t i = 1; i < unstable_.size(); ++i) {
    // Closer than 1e-3 (relative), no grid a run can afford tells the two apart.
    PDEODE_THROW_UNLESS(unstable_[i - 1].lambda - unstable_[i].lambda > 1e-3 * std::max(1.0, std::abs(unstable_[i].lambda)),
                        "heat_plate: the unstable eigenvalue {:g} is double or nearly so (modes ({}, {}) and ({}, {})); "
                        "it cannot be moved into the ODE as a simple mode: make pde.parameters.length_x and "
                        "length_y differ by more than 0.1 % or lower the reaction",
                        unstable_[i].lambda, unstable_[i - 1].j, unstable_[i - 1].k, unstable_[i].j, unstable_[i].k);
  }
  stable_abscissa_ = leading[unstable_.size()].lambda;
}

ModelInfo HeatPlateModel::Info() const {
  ModelInfo info;
  info.roles = {Role::kActuator, Role::kSensor};
  const auto segment = [this](Edge edge, double from, double to) {
    const double length = Vertical(edge) ? config_.length_y : config_.length_x;
    return fmt::format("{} edge, {} in [{:g}, {:g}]", ToString(edge), Vertical(edge) ? "y" : "x", from * length,
                       to * length);
  };
  std::string inputs, outputs;
  for (const Segment& input : config_.inputs) {
    info.input_names.push_back("dz/dn on the " + segment(input.edge, input.from, input.to));
    inputs += (inputs.empty() ? "" : " and on the ") + segment(input.edge, input.from, input.to);
  }
  for (const PlateOutput& output : config_.outputs) {
    info.output_names.push_back(
        output.point ? fmt::format("z({:g}, {:g})", output.x * config_.length_x, output.y * config_.length_y)
                     : "mean z on the " + segment(output.segment.edge, output.segment.from, output.segment.to));
    outputs += (outputs.empty() ? "" : " and ") +
               (output.point ? info.output_names.back()
                             : "the mean of z on the " + segment(output.segment.edge, output.segment.from, output.segment.to));
  }
  info.stiffness = StiffnessClass::kParabolic;
  info.default_resolution = 16;
  info.declared_order = 2.0;
  info.stable_part_abscissa = stable_abscissa_;
  info.input_admissible = true;  // a boundary flux is admissible for the (analytic) heat semigroup
  std::string edges;
  for (int i = 0; i < 4; ++i) {
    const EdgeCondition& condition = config_.edges[static_cast<std::size_t>(i)];
    edges += fmt::format("{}{} {}", i == 0 ? "" : ", ", kEdgeNames[i], KindName(condition.kind));
    if (condition.kind == Kind::kRobin) edges += fmt::format(" (beta {:g})", condition.beta);
  }
  info.description = fmt::format(
      "heat plate z_t = {:g} (z_xx + z_yy) + {:g} z on (0, {:g}) x (0, {:g}); {}; input dz/dn = u on the {}; "
      "output {}; 5-point finite differences",
      config_.diffusivity, config_.reaction, config_.length_x, config_.length_y, edges, inputs, outputs);
  return info;
}

Complex SeparatedSeries::Term(int k, Complex s) const {
  const ModeFamily& modes = *tangential_;
  const double kappa = modes.Wavenumber(k);
  const Complex m = (s - reaction_) / diffusivity_ + kappa * kappa;
  const double length = normal_length_;
  const double beta_opposite = opposite_condition_.beta;
  // ζ_k(ν) = c_k f(L_ν − ν): f satisfies the opposite edge's condition at ξ = 0, and the input
  // edge's −ζ' + β_in ζ = b_k u fixes c_k = b_k u / (f'(L_ν) + β_in f(L_ν)).
  // f, f' and F = ∫_0^ξ f at one ξ (mantissas, × e^{at.exponent}): Neumann f = cosh μξ,
  // Dirichlet sinh(μξ)/μ, Robin cosh μξ + β sinh(μξ)/μ.
  struct Opposite {
    Complex f, slope, integral;
  };
  const auto opposite = [&](const NormalProfile& at) -> Opposite {
    switch (opposite_condition_.kind) {
      case Kind::kNeumann: return {at.c, m * at.s, at.s};
      case Kind::kDirichlet: return {at.s, at.c, at.q};
      case Kind::kRobin:
        return {at.c + beta_opposite * at.s, m * at.s + beta_opposite * at.c, at.s + beta_opposite * at.q};
    }
    return {};
  };
  const NormalProfile end = NormalProfile::At(m, length, false);  // f and f' only: no Q
  const Opposite at_end = opposite(end);
  const Complex f = at_end.f;
  const Complex denominator = at_end.slope + input_condition_.beta * f;  // × e^{end.exponent}
  switch (output_place_) {
    case OutputPlace::kInputEdge:
      return SegmentFactor(k) * f / denominator;
    case OutputPlace::kOppositeEdge:  // f(0) = 1 (a dirichlet output edge is refused)
      return SegmentFactor(k) * std::exp(-end.exponent) / denominator;
    case OutputPlace::kPoint: {
      const double input = modes.Integral(k, input_low_, input_high_);
      const NormalProfile at = NormalProfile::At(m, length - point_nu_, false);  // ξ = L_ν − ν
      return input * modes.Value(k, side_tau_) * std::exp(at.exponent - end.exponent) * opposite(at).f / denominator;
    }
    case OutputPlace::kSideEdge: {
      const double input = modes.Integral(k, input_low_, input_high_);
      // ∫ ζ_k dν over [ν1, ν2] = c_k (F(L_ν − ν1) − F(L_ν − ν2)), F' = f, F(0) = 0.
      const auto antiderivative = [&](double xi) {
        const NormalProfile at = NormalProfile::At(m, xi);
        return std::exp(at.exponent - end.exponent) * opposite(at).integral;
      };
      const Complex integral = antiderivative(length - output_low_) - antiderivative(length - output_high_);
      return input * modes.Value(k, side_tau_) * integral / (denominator * (output_high_ - output_low_));
    }
  }
  return 0.0;
}

double SeparatedSeries::SegmentFactor(int k) const {
  if (static_cast<std::size_t>(k) < segment_factors_.size()) return segment_factors_[static_cast<std::size_t>(k)];
  return ComputedSegmentFactor(k);
}

double SeparatedSeries::ComputedSegmentFactor(int k) const {
  const ModeFamily& modes = *tangential_;
  return modes.Integral(k, input_low_, input_high_) * modes.Integral(k, output_low_, output_high_) /
         (output_high_ - output_low_);
}

int SeparatedSeries::TermsNeeded(Complex s) const {
  const double tangential_length = tangential_->length();
  // Modes with κ_k² below |m0| do not decay yet; beyond, terms fall off like e^{−κ_k d}.
  const double slow = std::sqrt(std::abs((s - reaction_) / diffusivity_)) * tangential_length / kPi;
  if (!kummer_) {
    const double terms = 40.0 * tangential_length / (kPi * decay_distance_) + slow + 4.0;
    return static_cast<int>(std::min(terms, static_cast<double>(kReferenceTerms)));
  }
  return static_cast<int>(std::min(2048.0 + 4.0 * slow, static_cast<double>(kReferenceTerms)));
}

Complex SeparatedSeries::Evaluate(Complex s) const {
  const int terms = TermsNeeded(s);
  Complex sum = 0.0;
  if (!kummer_) {
    for (int k = terms - 1; k >= 0; --k) sum += Term(k, s);
  } else {
    // Kummer: G(s) = G(s_ref) + Σ_k [term_k(s) − term_k(s_ref)], differences ~ k^-5.
    for (int k = terms - 1; k >= 0; --k) sum += Term(k, s) - reference_terms_[static_cast<std::size_t>(k)];
    sum += reference_sum_;
  }
  return sum;
}

Eigen::MatrixXcd HeatPlateModel::TransferFunction(Complex s) const {
  Eigen::MatrixXcd g(static_cast<Eigen::Index>(series_.size()), static_cast<Eigen::Index>(config_.inputs.size()));
  for (Eigen::Index i = 0; i < g.rows(); ++i) {
    for (Eigen::Index j = 0; j < g.cols(); ++j) {
      g(i, j) = series_[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)].Evaluate(s);
    }
  }
  return g;
}

std::vector<HeatPlateModel::PlateMode> HeatPlateModel::LargestModes(int count) const {
  const auto lambda = [this](int j, int k) {
    const double kx = modes_x_.Wavenumber(j), ky = modes_y_.Wavenumber(k);
    return config_.reaction - config_.diffusivity * (kx * kx + ky * ky);
  };
  const auto lower = [](const PlateMode& a, const PlateMode& b) { return a.lambda < b.lambda; };
  std::priority_queue<PlateMode, std::vector<PlateMode>, decltype(lower)> frontier(lower);
  std::set<std::pair<int, int>> seen{{0, 0}};
  frontier.push({lambda(0, 0), 0, 0});
  std::vector<PlateMode> modes;
  while (static_cast<int>(modes.size()) < count) {
    const PlateMode top = frontier.top();
    frontier.pop();
    modes.push_back(top);
    for (const auto& [j, k] : {std::pair{top.j + 1, top.k}, std::pair{top.j, top.k + 1}}) {
      if (seen.insert({j, k}).second) frontier.push({lambda(j, k), j, k});
    }
  }
  return modes;
}

std::vector<Complex> HeatPlateModel::KnownEigenvalues(int count) const {
  std::vector<Complex> eigenvalues;
  for (const auto& mode : LargestModes(std::clamp(count, 0, 100000))) eigenvalues.emplace_back(mode.lambda, 0.0);
  return eigenvalues;
}

std::vector<UnstableMode> HeatPlateModel::UnstableModes() const {
  std::vector<UnstableMode> modes;
  // ∫ of φ_jk = X_j(x) Y_k(y) over a segment of `edge`, the segment as fractions.
  const auto edge_integral = [this](int j, int k, Edge edge, double from, double to) {
    switch (edge) {
      case Edge::kLeft: return modes_x_.Value(j, 0.0) * modes_y_.Integral(k, from * config_.length_y, to * config_.length_y);
      case Edge::kRight:
        return modes_x_.Value(j, config_.length_x) * modes_y_.Integral(k, from * config_.length_y, to * config_.length_y);
      case Edge::kBottom: return modes_y_.Value(k, 0.0) * modes_x_.Integral(j, from * config_.length_x, to * config_.length_x);
      case Edge::kTop:
        return modes_y_.Value(k, config_.length_y) * modes_x_.Integral(j, from * config_.length_x, to * config_.length_x);
    }
    return 0.0;
  };
  const auto edge_length = [this](Edge edge) { return Vertical(edge) ? config_.length_y : config_.length_x; };
  for (const auto& plate_mode : unstable_) {
    UnstableMode mode;
    mode.eigenvalue = plate_mode.lambda;
    const auto q = static_cast<Eigen::Index>(config_.outputs.size());
    const auto m = static_cast<Eigen::Index>(config_.inputs.size());
    mode.output_coupling = Eigen::VectorXd::Zero(q);
    mode.input_coupling = Eigen::RowVectorXd::Zero(m);
    const bool constant = modes_x_.IsConstant(plate_mode.j) && modes_y_.IsConstant(plate_mode.k);
    for (Eigen::Index i = 0; i < q; ++i) {
      const PlateOutput& output = config_.outputs[static_cast<std::size_t>(i)];
      const Segment& out = output.segment;
      const double out_length = (out.to - out.from) * edge_length(out.edge);
      const double point_x = output.x * config_.length_x, point_y = output.y * config_.length_y;
      // φ = 1 (the constant mode): C φ = 1; else φ = X_j Y_k (L²-normalised): C φ = mean of φ on Γ_out.
      mode.output_coupling(i) =
          constant ? 1.0
          : output.point ? modes_x_.Value(plate_mode.j, point_x) * modes_y_.Value(plate_mode.k, point_y)
                         : edge_integral(plate_mode.j, plate_mode.k, out.edge, out.from, out.to) / out_length;
    }
    for (Eigen::Index j = 0; j < m; ++j) {
      const Segment& in = config_.inputs[static_cast<std::size_t>(j)];
      const double in_length = (in.to - in.from) * edge_length(in.edge);
      // ψ = 1/(L_x L_y), as for the rod of Example 5.1: ⟨B, ψ⟩ = a |Γ_in| / (L_x L_y); else ⟨B, ψ⟩ = a ∫_{Γ_in} ψ.
      mode.input_coupling(j) = constant ? config_.diffusivity * in_length / (config_.length_x * config_.length_y)
                                        : config_.diffusivity * edge_integral(plate_mode.j, plate_mode.k, in.edge,
                                                                              in.from, in.to);
    }
    mode.description = constant ? "phi = 1 (the constant mode of the all-neumann plate)"
                                : fmt::format("phi = X_{}(x) Y_{}(y), L2-normalised", plate_mode.j, plate_mode.k);
    modes.push_back(std::move(mode));
  }
  return modes;
}

DiscreteSystem HeatPlateModel::Discretize(int resolution) const {
  PDEODE_THROW_UNLESS(resolution >= 2, "heat_plate: resolution {} is too small; expected N >= 2 cells along x",
                      resolution);
  const double lx = config_.length_x, ly = config_.length_y;
  const double ny_real = std::max(2.0, std::round(resolution * ly / lx));
  PDEODE_THROW_UNLESS((resolution + 1.0) * (ny_real + 1.0) <= kMaxNodes,
                      "heat_plate: pde.resolution {} gives {} x {} nodes (L_y/L_x = {:g}); at most {:g} nodes are "
                      "supported (a run at 1000 x 1000 cells with an observer takes 7 minutes and 5.2 GB)",
                      resolution, resolution + 1, ny_real + 1, ly / lx, kMaxNodes);
  const int nx = resolution, ny = static_cast<int>(ny_real);
  const double hx = lx / nx, hy = ly / ny;
  const double a = config_.diffusivity, r = config_.reaction;
  const auto condition = [this](Edge edge) { return config_.edges[static_cast<std::size_t>(edge)]; };
  const auto node = [nx](int i, int j) { return i + (nx + 1) * j; };
  const auto dirichlet = [&](int i, int j) {
    return (i == 0 && condition(Edge::kLeft).kind == Kind::kDirichlet) ||
           (i == nx && condition(Edge::kRight).kind == Kind::kDirichlet) ||
           (j == 0 && condition(Edge::kBottom).kind == Kind::kDirichlet) ||
           (j == ny && condition(Edge::kTop).kind == Kind::kDirichlet);
  };
  // Dual-cell widths: half cells on the boundary.
  const auto wx = [&](int i) { return (i == 0 || i == nx) ? hx / 2 : hx; };
  const auto wy = [&](int j) { return (j == 0 || j == ny) ? hy / 2 : hy; };
  const int node_count = (nx + 1) * (ny + 1);
  std::vector<int> state(static_cast<std::size_t>(node_count), -1);
  int n = 0;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      if (!dirichlet(i, j)) state[static_cast<std::size_t>(node(i, j))] = n++;
    }
  }
  Eigen::VectorXd area(n);
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const int p = state[static_cast<std::size_t>(node(i, j))];
      if (p >= 0) area(p) = wx(i) * wy(j);
    }
  }
  // W A_h = −K + r W, K the stiffness of a Σ_links c (z_p − z_q)² (+ Robin edge terms).
  std::vector<Triplet> a_entries;
  a_entries.reserve(static_cast<std::size_t>(5 * n));
  Eigen::VectorXd diagonal = Eigen::VectorXd::Constant(n, 0.0);
  const auto link = [&](int p_node, int q_node, double c) {
    const int p = state[static_cast<std::size_t>(p_node)], q = state[static_cast<std::size_t>(q_node)];
    if (p >= 0) diagonal(p) += c;
    if (q >= 0) diagonal(q) += c;
    if (p >= 0 && q >= 0) {
      a_entries.emplace_back(p, q, c / area(p));
      a_entries.emplace_back(q, p, c / area(q));
    }
  };
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i < nx; ++i) link(node(i, j), node(i + 1, j), a * wy(j) / hx);
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i <= nx; ++i) link(node(i, j), node(i, j + 1), a * wx(i) / hy);
  }
  const auto robin = [&](Edge edge, int i, int j, double edge_weight) {
    const EdgeCondition c = condition(edge);
    const int p = state[static_cast<std::size_t>(node(i, j))];
    if (c.kind == Kind::kRobin && p >= 0) diagonal(p) += a * c.beta * edge_weight;
  };
  for (int j = 0; j <= ny; ++j) {
    robin(Edge::kLeft, 0, j, wy(j));
    robin(Edge::kRight, nx, j, wy(j));
  }
  for (int i = 0; i <= nx; ++i) {
    robin(Edge::kBottom, i, 0, wx(i));
    robin(Edge::kTop, i, ny, wx(i));
  }
  for (int p = 0; p < n; ++p) a_entries.emplace_back(p, p, r - diagonal(p) / area(p));
  DiscreteSystem system;
  system.A.resize(n, n);
  system.A.setFromTriplets(a_entries.begin(), a_entries.end());

  // The nodes of an edge in its own coordinate, and the exact ∫_seg of their hat functions.
  const auto edge_weights = [&](Edge edge, double from, double to, auto&& use) {
    const bool vertical = Vertical(edge);
    const int count = vertical ? ny : nx;
    const double h = vertical ? hy : hx, length = vertical ? ly : lx;
    for (int t = 0; t <= count; ++t) {
      const double weight = HatIntegral(t * h, h, from * length, to * length);
      if (weight == 0.0) continue;
      int i = t, j = t;
      switch (edge) {
        case Edge::kLeft: i = 0; break;
        case Edge::kRight: i = nx; break;
        case Edge::kBottom: j = 0; break;
        case Edge::kTop: j = ny; break;
      }
      const int p = state[static_cast<std::size_t>(node(i, j))];
      if (p >= 0) use(p, weight);
    }
  };
  std::vector<Triplet> b_entries, c_entries;
  // ⟨B u, v⟩ = a ∫_{Γ_in} v u: B_h = W⁻¹ (a ∫ hat_p).
  for (std::size_t column = 0; column < config_.inputs.size(); ++column) {
    const Segment& input = config_.inputs[column];
    edge_weights(input.edge, input.from, input.to, [&](int p, double weight) {
      b_entries.emplace_back(p, static_cast<int>(column), a * weight / area(p));
    });
  }
  for (std::size_t row = 0; row < config_.outputs.size(); ++row) {
    const PlateOutput& output = config_.outputs[row];
    if (output.point) {
      // Cubic Lagrange interpolation in x and y on the 4 × 4 nodes around the point: its error
      // O(h⁴) stays below the scheme's smooth O(h²) nodal error, so G_h converges at a clean order
      // 2 (bilinear interpolation adds an O(h²) term that jumps with the point's place in its cell).
      // Dirichlet nodes hold z = 0 and contribute nothing.
      const auto cubic = [](double at, int cells, int* first, double weights[4]) {
        const int count = std::min(cells + 1, 4);
        *first = std::clamp(static_cast<int>(std::floor(at)) - 1, 0, cells + 1 - count);
        for (int k = 0; k < 4; ++k) {
          weights[k] = 0.0;
          if (k >= count) continue;
          double w = 1.0;
          for (int l = 0; l < count; ++l) {
            if (l != k) w *= (at - (*first + l)) / static_cast<double>(k - l);
          }
          weights[k] = w;
        }
      };
      int first_x = 0, first_y = 0;
      double weight_x[4], weight_y[4];
      cubic(output.x * nx, nx, &first_x, weight_x);
      cubic(output.y * ny, ny, &first_y, weight_y);
      for (int b = 0; b < 4; ++b) {
        for (int c = 0; c < 4; ++c) {
          const double weight = weight_x[c] * weight_y[b];
          if (weight == 0.0) continue;
          const int p = state[static_cast<std::size_t>(node(first_x + c, first_y + b))];
          if (p >= 0) c_entries.emplace_back(static_cast<int>(row), p, weight);
        }
      }
    } else {
      const Segment& out = output.segment;
      const double out_length = (out.to - out.from) * (Vertical(out.edge) ? ly : lx);
      edge_weights(out.edge, out.from, out.to,
                   [&](int p, double weight) { c_entries.emplace_back(static_cast<int>(row), p, weight / out_length); });
    }
  }
  const auto inputs = static_cast<Eigen::Index>(config_.inputs.size());
  const auto outputs = static_cast<Eigen::Index>(config_.outputs.size());
  system.B.resize(n, inputs);
  system.B.setFromTriplets(b_entries.begin(), b_entries.end());
  system.C.resize(outputs, n);
  system.C.setFromTriplets(c_entries.begin(), c_entries.end());
  system.D.resize(outputs, inputs);

  system.grid = {Eigen::VectorXd::LinSpaced(nx + 1, 0.0, lx), Eigen::VectorXd::LinSpaced(ny + 1, 0.0, ly)};
  system.nodes.resize(node_count, 2);
  std::vector<Triplet> gram_entries, profile_entries;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const int id = node(i, j);
      system.nodes(id, 0) = system.grid[0](i);
      system.nodes(id, 1) = system.grid[1](j);
      const int p = state[static_cast<std::size_t>(id)];
      if (p >= 0) {
        gram_entries.emplace_back(p, p, area(p));
        profile_entries.emplace_back(id, p, 1.0);  // dirichlet nodes: rows of zeros
      }
    }
  }
  system.gram.resize(n, n);
  system.gram.setFromTriplets(gram_entries.begin(), gram_entries.end());
  ProfileMap profile;
  profile.name = "z";
  profile.map.resize(node_count, n);
  profile.map.setFromTriplets(profile_entries.begin(), profile_entries.end());
  system.profiles.push_back(std::move(profile));
  return system;
}

}  // namespace pdeode::plugins::heat_plate
