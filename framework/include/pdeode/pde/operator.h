#pragma once
/// @file
/// The operator interface: what a PDE plugin is.
///
/// A plugin turns validated parameters into a regular linear system (A, B, C, D) on a state
/// space Z with m inputs and q outputs (paper, Section 2):
///     ż = A z + B u,    y = C_Λ z + D u,    G(s) = C_Λ (sI − A)^{-1} B + D.
/// Every design and every simulation sees a PDE only through `PdeModel`, in two views:
///  - the exact view, for design: G(s) at complex s, known eigenvalues, and the finitely many
///    eigenvalues with Re ≥ 0 with their eigenfunction data (so the framework can move them into
///    the ODE, as in the paper's Example 5.1);
///  - the discrete view, for simulation: sparse A_h, B_h, C_h, D_h at a resolution N (grid
///    cells, chosen by the user), with n states (n may differ from N: N + 1 nodes, two fields per
///    node, ...), the nodes, the Gram matrix W of the state-space inner product and the map from
///    state to physical profiles.
/// Notation: m inputs, q outputs, n discrete states; ⟨z, v⟩ is the state-space inner product,
/// the one whose discrete form is W (`DiscreteSystem::gram`): ⟨z_h, v_h⟩ = z_hᵀ W v_h.
/// The host checks every result against this contract (pde/contract.h); `pdeode plugin-check`
/// checks the two views against each other (pde/conformance.h).
/// The interface is linear on purpose: the host assembles every closed loop as one sparse matrix.

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <complex>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "pdeode/core/logging.h"
#include "pdeode/pde/parameters.h"

namespace pdeode {

using Complex = std::complex<double>;
using SparseMatrix = Eigen::SparseMatrix<double>;

/// Where the PDE sits in the cascade. Actuator: ẇ = Ew + F C_Λ z, ż = Az + Bu.
/// Sensor: ẇ = Ew + Fu, ż = Az + B(Gw + Hu), y = C_Λ z.
enum class Role { kActuator, kSensor };
const char* ToString(Role role);

/// Integrator hint: stiff diffusion-like spectrum, or wave-like (keep the wave, don't smear it).
enum class StiffnessClass { kParabolic, kHyperbolic };
const char* ToString(StiffnessClass stiffness);

/// The largest resolution N pdeode discretizes with (`pde.resolution`, a plugin's default).
inline constexpr int kMaxResolution = 10000000;

/// Static facts about a configured model.
struct ModelInfo {
  std::vector<Role> roles;                ///< roles this configuration supports
  std::vector<std::string> input_names;   ///< m entries, e.g. "z_x(1)"
  std::vector<std::string> output_names;  ///< q entries, e.g. "z(0)"
  StiffnessClass stiffness{StiffnessClass::kParabolic};
  int default_resolution{100};            ///< N used when a scenario gives none (2 to kMaxResolution)
  double declared_order{2.0};             ///< |G_h(s) − G(s)| = O(N^-order) at fixed s
  /// Required: Re of the rightmost point of σ(A) once the unstable modes are removed (< 0: the
  /// stable part is exponentially stable with that margin, Assumption 3.1 / 4.1; −inf for an
  /// empty spectrum). The Sylvester design refuses a PDE whose value is ≥ 0, and plugin-check
  /// checks σ(A_h) against it. Left unset (NaN), the host refuses the model as a plugin error.
  double stable_part_abscissa{std::numeric_limits<double>::quiet_NaN()};
  /// False where B is not admissible (e.g. Dirichlet boundary input for diffusion): the design
  /// then inserts the first-order input filter of Remark 3.8.
  bool input_admissible{true};
  std::string description;                ///< one line: the PDE and its boundary conditions
};

/// An eigenvalue of A with Re ≥ 0 and what the framework needs to move it into the ODE
/// (paper, discussion below Assumption 3.1 and Example 5.1): the mode's output coupling C φ and
/// its input coupling ⟨B, ψ⟩, with ψ the eigenfunction of the adjoint A* (adjoint in the inner
/// product ⟨·,·⟩ of `gram`) normalised by ⟨φ, ψ⟩ = 1. Their product Cφ⟨B, ψ⟩ is the residue of
/// G at the eigenvalue (plugin-check compares the two). The discrete projection onto the mode
/// is computed by the framework from A_h (left and right eigenvectors), so the plugin states
/// only the exact data.
/// Example 5.1: λ = 0, φ = ψ = 1, C φ = φ(0) = 1, ⟨B, ψ⟩ = ψ(1) = 1.
///
/// A complex-conjugate pair λ, λ̄ (λ = eigenvalue + i·frequency, frequency > 0) is one entry:
/// the couplings are those of λ, complex (real parts in `output_coupling` / `input_coupling`,
/// imaginary parts in the `_imag` fields), so that the residue of G at λ is Cφ⟨B, ψ⟩ and that at
/// λ̄ its conjugate. Only the product is fixed: any scaling of φ (e.g. C φ = 1 for one output)
/// with ⟨B, ψ⟩ = residue / Cφ is valid. The framework moves the pair into the ODE in real form
/// (docs/pipeline.md): two states ξ = (2 Re ζ, −2 Im ζ) with ξ' = [[a, b], [−b, a]] ξ +
/// [2 Re⟨B, ψ⟩; −2 Im⟨B, ψ⟩] u and output contribution [Re Cφ, Im Cφ] ξ (λ = a + i b).
struct UnstableMode {
  double eigenvalue{0.0};             ///< Re λ (≥ 0)
  double frequency{0.0};              ///< Im λ ≥ 0; > 0: the entry stands for the pair λ, λ̄
  Eigen::VectorXd output_coupling;    ///< (Re) C φ, q entries
  Eigen::RowVectorXd input_coupling;  ///< (Re) ⟨B, ψ⟩, m entries
  Eigen::VectorXd output_coupling_imag;    ///< Im C φ, q entries (pairs; empty or zero otherwise)
  Eigen::RowVectorXd input_coupling_imag;  ///< Im ⟨B, ψ⟩, m entries (pairs; empty or zero otherwise)
  std::string description;            ///< e.g. "φ0 = 1 (Neumann-Neumann constant mode)"

  bool pair() const { return frequency > 0.0; }
  /// 1 for a real mode, 2 for a pair: the ODE states the entry adds.
  int states() const { return pair() ? 2 : 1; }
  Complex lambda() const { return {eigenvalue, frequency}; }
  /// C φ and ⟨B, ψ⟩ as complex vectors (imaginary parts zero for a real mode).
  Eigen::VectorXcd OutputCoupling() const {
    Eigen::VectorXcd c = output_coupling.cast<Complex>();
    if (pair() && output_coupling_imag.size() == c.size()) c.imag() = output_coupling_imag;
    return c;
  }
  Eigen::RowVectorXcd InputCoupling() const {
    Eigen::RowVectorXcd b = input_coupling.cast<Complex>();
    if (pair() && input_coupling_imag.size() == b.size()) b.imag() = input_coupling_imag;
    return b;
  }
};

/// A physical field reconstructed from the discrete state and the boundary input:
/// values = map · state + input_map · u.
struct ProfileMap {
  std::string name;  ///< "z", or "displacement" / "velocity" for the wave
  SparseMatrix map;  ///< (number of nodes) × n
  /// (number of nodes) × m, or empty (no input term): the rows of nodes whose value is the
  /// input itself, a Dirichlet input node that is not a state (z(ℓ) = u: a 1 in its row).
  SparseMatrix input_map;
};

/// The discrete view at one resolution.
struct DiscreteSystem {
  SparseMatrix A;      ///< n × n
  SparseMatrix B;      ///< n × m
  SparseMatrix C;      ///< q × n
  SparseMatrix D;      ///< q × m
  /// The profile points: (number of nodes) × d, one row of d coordinates per node (d = 1 for an
  /// interval, 2 for a plate). A 1-D plugin may assign an Eigen::VectorXd (one column).
  Eigen::MatrixXd nodes;
  /// For d = 2, the axes of the structured grid the nodes form: grid[0] holds the n_x distinct
  /// x values, grid[1] the n_y distinct y values, and node i0 + n_x·i1 is (grid[0](i0),
  /// grid[1](i1)): x varies fastest. Empty for d = 1 (the nodes are their own axis). The run
  /// files store 2-D profiles as n_y × n_x arrays on these axes.
  std::vector<Eigen::VectorXd> grid;
  /// n × n, symmetric positive definite: ⟨z_h, v_h⟩ = z_hᵀ W v_h, the discrete state-space inner
  /// product (L², or energy H¹ × L² for the wave). plugin-check computes σ(A_h) in this norm
  /// (Lᵀ A_h L⁻ᵀ, W = L Lᵀ), where the dense eigensolver's round-off is ε ‖A_h‖_W, and the
  /// contract checks that it is symmetric positive definite.
  SparseMatrix gram;
  std::vector<ProfileMap> profiles;
  int state_size() const { return static_cast<int>(A.rows()); }
  Eigen::Index node_count() const { return nodes.rows(); }
  int dimension() const { return nodes.rows() == 0 ? 1 : static_cast<int>(nodes.cols()); }
};

/// A configured PDE: one parameter set, immutable. Created by a PdePlugin.
class __attribute__((visibility("default"))) PdeModel {
 public:
  virtual ~PdeModel() = default;

  virtual ModelInfo Info() const = 0;

  /// G(s) = C_Λ (sI − A)^{-1} B + D, a q × m matrix, for s ∈ ρ(A). Includes the unstable modes.
  virtual Eigen::MatrixXcd TransferFunction(Complex s) const = 0;

  /// The first `count` eigenvalues of A in order of decreasing real part, those with Re ≥ 0
  /// (the unstable modes) included; empty if unknown. plugin-check compares them with σ(A_h).
  /// Where the spectrum accumulates (a Kelvin–Voigt beam's at −1/β), return only the eigenvalues
  /// right of a line to whose right the list is complete (the beam: Re λ > −1/(2β)), fewer than
  /// `count` if need be: every returned eigenvalue must be the one of σ(A) it claims to be.
  virtual std::vector<Complex> KnownEigenvalues(int /*count*/) const { return {}; }

  /// Eigenvalues with Re ≥ 0, with coupling data (empty when A is exponentially stable).
  virtual std::vector<UnstableMode> UnstableModes() const { return {}; }

  /// The discrete view at resolution N (N ≥ 2; the number of states n may differ from N).
  virtual DiscreteSystem Discretize(int resolution) const = 0;
};

/// One PDE family (what a plugin library provides): its schema and a model factory.
class __attribute__((visibility("default"))) PdePlugin {
 public:
  virtual ~PdePlugin() = default;
  /// One paragraph: the PDE family, its boundary conditions, its discretization.
  virtual std::string Description() const = 0;
  virtual const ParameterSchema& Schema() const = 0;
  /// Builds a model from validated parameters.
  /// @throws InputError for a combination of values the plugin does not support.
  virtual std::unique_ptr<PdeModel> CreateModel(const ParameterSet& parameters,
                                                const HostServices& services) const = 0;
};

}  // namespace pdeode
