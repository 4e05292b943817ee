#pragma once
/// @file
/// The heat_plate model: z_t = a Δz + r z on the rectangle (0, L_x) × (0, L_y), each edge
/// Neumann, Dirichlet or Robin; each input a boundary flux on a segment of an edge, each output
/// the mean of z over a segment of an edge (the first may instead be z at a point); one or two
/// of each (docs/heat-plate.md has the derivations).
///
/// Exact view. G(s) by separation of variables along the input edge: with T_k the tangential
/// eigenfunctions of that edge (plate_modes.h) and ν the distance from it, each mode is a 1-D
/// two-point problem ζ_k'' = m_k ζ_k, m_k = (s − r)/a + κ_k², solved by cosh and sinh, so
/// G(s) = Σ_k term_k(s), one such series per (output, input) pair. The terms fall off like e^{−κ_k d} when the output segment is a distance
/// d > 0 from the input edge, and like k^{−3} when it touches it; then (or when d is so small
/// that e^{−κ_k d} would need more than 2048 terms) the series is summed as
/// G(s_ref) + Σ_k [term_k(s) − term_k(s_ref)] with s_ref = r + a, whose terms fall off like k^{−5}
/// (G(s_ref) once, with 2^16 terms: truncation below 1e-10). Eigenvalues λ = r − a(κx_j² + κy_k²).
///
/// Discrete view. The 5-point stencil on the (N_x + 1)(N_y + 1) vertices, the boundary nodes with
/// half (corner: quarter) cells, Dirichlet nodes eliminated; the Gram matrix is the cell areas,
/// W A_h symmetric. The input segment acts through the exact integrals of the edge's hat
/// functions over it, the output likewise: |G_h(s) − G(s)| = O(h²).

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "pdeode/pde/operator.h"
#include "plugins/heat_plate/plate_modes.h"

namespace pdeode::plugins::heat_plate {

enum class Edge { kLeft = 0, kRight = 1, kBottom = 2, kTop = 3 };
const char* ToString(Edge edge);

/// A segment of an edge, as fractions of the edge's length from its lower / left end.
struct Segment {
  Edge edge{Edge::kRight};
  double from{0.0};
  double to{1.0};
};

/// An output: the mean of z over a segment, or z at a point.
struct PlateOutput {
  Segment segment{Edge::kLeft, 0.0, 1.0};
  bool point{false};  ///< z(x L_x, y L_y)
  double x{0.5};      ///< fractions of L_x and L_y
  double y{0.5};
};

struct PlateConfig {
  double length_x{1.0};
  double length_y{1.0};
  double diffusivity{1.0};
  double reaction{0.0};
  std::array<EdgeCondition, 4> edges{};  ///< indexed by Edge
  std::vector<Segment> inputs{Segment{}};          ///< one or two (`input_*`, `input2_*`)
  std::vector<PlateOutput> outputs{PlateOutput{}};  ///< one or two (`output_*`, `output2_*`)
};

/// G_ij(s) of one input segment and one output by separation of variables along the input's edge
/// (the file comment): the series, its length and its Kummer reference.
class SeparatedSeries {
 public:
  SeparatedSeries(const PlateConfig& config, const Segment& input, const PlateOutput& output,
                  const ModeFamily& modes_x, const ModeFamily& modes_y);
  Complex Evaluate(Complex s) const;

 private:
  /// term_k(s) of the separated series.
  Complex Term(int k, Complex s) const;
  /// ⟨input segment, X_k⟩ ⟨output segment, X_k⟩ / |output segment| (an output on the input edge
  /// or the opposite one), from segment_factors_ where it holds k.
  double SegmentFactor(int k) const;
  double ComputedSegmentFactor(int k) const;
  /// The number of terms for which the rest of the series is below 1e-16 relative at s.
  int TermsNeeded(Complex s) const;

  double diffusivity_{1.0}, reaction_{0.0};
  const ModeFamily* tangential_{nullptr};
  double normal_length_{0.0};
  EdgeCondition input_condition_, opposite_condition_;
  enum class OutputPlace { kInputEdge, kOppositeEdge, kSideEdge, kPoint } output_place_{OutputPlace::kOppositeEdge};
  double input_low_{0.0}, input_high_{0.0};    ///< the input segment in the tangential coordinate
  double output_low_{0.0}, output_high_{0.0};  ///< the output segment: tangential or (side edge) ν
  double side_tau_{0.0};                       ///< τ of a side output edge, or of the output point
  double point_nu_{0.0};                       ///< ν of the output point
  double decay_distance_{0.0};                 ///< distance from the input edge to the output segment
  /// The output segment is too close to the input edge for e^{−κ_k d} to end the series within
  /// 2048 terms: sum it as G(s_ref) + Σ_k [term_k(s) − term_k(s_ref)].
  bool kummer_{false};
  std::vector<Complex> reference_terms_;       ///< term_k(s_ref), k < 2^16, when kummer_
  std::vector<double> segment_factors_;        ///< SegmentFactor(k) for the first terms
  Complex reference_sum_{0.0};                 ///< G(s_ref) when kummer_
};

const ParameterSchema& HeatPlateSchema();
/// @throws InputError naming the key for a combination the plate does not support.
PlateConfig ConfigFromParameters(const ParameterSet& parameters);

class HeatPlateModel final : public PdeModel {
 public:
  explicit HeatPlateModel(PlateConfig config);

  ModelInfo Info() const override;
  Eigen::MatrixXcd TransferFunction(Complex s) const override;
  std::vector<Complex> KnownEigenvalues(int count) const override;
  std::vector<UnstableMode> UnstableModes() const override;
  DiscreteSystem Discretize(int resolution) const override;

 private:
  /// One eigenvalue r − a(κx_j² + κy_k²) with its indices.
  struct PlateMode {
    double lambda;
    int j, k;
  };
  /// The first `count` eigenvalues in decreasing order (a merge over the two 1-D families).
  std::vector<PlateMode> LargestModes(int count) const;

  PlateConfig config_;
  ModeFamily modes_x_, modes_y_;
  std::vector<std::vector<SeparatedSeries>> series_;  ///< [output][input]
  std::vector<PlateMode> unstable_;
  double stable_abscissa_{0.0};
};

}  // namespace pdeode::plugins::heat_plate
