#pragma once
/// @file
/// Backstepping compensation of PDE actuator / sensor dynamics (Krstic et al.), as the
/// comparison designs for the Sylvester-equation designs. The laws are derived from the target
/// systems of Krstic and Smyshlyaev (2008), Krstic (2009, SCL and TAC) and Susto and Krstic (2010);
/// docs/backstepping.md states them, and "§k" below (and in law names) cites its sections.
///
/// Laws (actuator, state feedback) and observers (sensor) covered:
///  - §1a transport / input delay (Krstic–Smyshlyaev 2008): predictor
///        U = K e^{AD} X + ∫_0^D K e^{A(D−y)} B u(y) dy;
///  - §1b sensor delay observer: gains e^{AD} L (ODE) and C e^{Ax} L (PDE injection);
///  - §2a heat, Neumann at the ODE end, Dirichlet input (Krstic 2009 SCL):
///        U = K Ch(D) X + ∫_0^D K Sh(D−y) B u(y) dy;
///  - §2b its observer: gains Ch(D) L and C Ch(x) L;
///  - §4  heat with Neumann interconnection (ODE driven by u_x(0), u(0) = 0; Susto–Krstic 2010):
///        U = K Sh(D) X + ∫_0^D K Sh(D−y) B u(y) dy;
///  - §3a string with a free end at the ODE (Krstic 2009 TAC), design damping c > 0:
///        U = K G(D) X + ∫ k(D−y) u dy + ∫ σ(D−y) u_t dy  (G = cosh(Ax) + c sinh(Ax)).
/// Ch(x) = Σ A^k x^{2k}/(2k)!, Sh(x) = Σ A^k x^{2k+1}/(2k+1)! are read off e^{Mx},
/// M = [[0, A], [I, 0]]: Ch = [I 0] e^{Mx} [I; 0], Sh = [0 I] e^{Mx} [I; 0] (docs/backstepping.md §0).
///
/// PROVENANCE. Every formula is DERIVED from the papers' stated target systems and checked
/// numerically; the observers §1b, §2b and in particular the string observer §3b are derived,
/// not copied from the papers. The §3b observer needs the
/// output derivative Ẏ (or 2D of stored output for the delayed-output alternative); neither fits
/// the host's observer structure (injection through C_h ẑ − y only), so DesignBackstepping
/// refuses the string in the sensor role; its kernels are available below (StringObserverShape)
/// and verified through the characteristic function in tests/backstepping.
///
/// NOTATION. Krstic's (X, A, B, K) are the host's (w, E, F, K); Krstic's PDE state u(x, t) is the
/// plugin's z, his input U is the host's u. The ODE sits at x = 0, the input (or, for sensors, the
/// ODE output) at x = ℓ. Lengths: D is the *normalized* length (speed / diffusivity 1): the plugin
/// grid coordinate x ∈ [0, ℓ] is mapped to ξ = x/s with s = ℓ/D (transport and wave: s = speed c;
/// heat: s = √a). D is identified from the transfer function, so it is exact.
///
/// SIGN CONVENTIONS (differ from the Sylvester code, read this):
///  - actuator gain K (m × n) with E + F K Hurwitz (as the Sylvester code's K on the stable part);
///  - observer gain L (n × p) with E − L G Hurwitz (docs/backstepping.md §0). The Sylvester code uses E + L G;
///    pass −L_sylvester. The host's observer is ŵ' = Eŵ + L_w (C_h ẑ − y) + F u,
///    ẑ' = A_h ẑ + B_h G ŵ + Pi2L (C_h ẑ − y), so the returned L_w = −(ODE gain) and
///    Pi2L = −(PDE injection kernel at the nodes) (the injection is on y − ŷ in docs/backstepping.md).
///  - Equivalence with the Sylvester law (docs/backstepping.md §6): in the solver's convention E Π = Π A_h + F C_h
///    (numerics::SolveDiscreteSylvesterActuator), the Sylvester law is u = K_N (w + Π_h z), and it
///    coincides with the backstepping law for K_N = K e^{ED} (transport), K Ch(D) (heat §2a),
///    K Sh(D) (heat §4) — see EquivalentSylvesterGain().
///
/// DISCRETE LEVEL. ∫ kernel(y) u(y) dy becomes a row vector on the plugin's state: trapezoid
/// weights on the plugin nodes times the kernel at the nodes, mapped through the profile map
/// ("z", or "displacement" / "velocity"). The input node x = ℓ is not a state; its trapezoid term
/// would multiply U itself, and is extrapolated linearly from the two state nodes before it
/// (docs/backstepping.md §7): second order, no algebraic loop, K_w = γ(D) exactly (heat has
/// kernel Sh(0) = 0 there, nothing to move). The string's σ(0) U̇ endpoint term (U̇ is not in the
/// state) uses u_t(x_{N−1}) = U̇ + O(h), which keeps the law second order; dropping it (docs/backstepping.md §7)
/// gave O(h) eigenvalue errors of 0.2 at N = 200. Before the law is assembled, the discrete view
/// is checked to have a Dirichlet input node that is not a state and y = u(0) (or u(0) = 0 for
/// §4): a transfer function alone does not fix the boundary conditions.
/// The plain discrete view must be given (not the Remark 3.8 filtered one of DesignPde).

#include <Eigen/Dense>

#include <string>
#include <vector>

#include "pdeode/pde/operator.h"

namespace pdeode::synthesis {

enum class BacksteppingLaw {
  kAuto,                        ///< detect from the transfer function (and the discrete profiles)
  kTransport,                   ///< §1a / §1b: G(s) = e^{−sD}
  kHeat,                        ///< §2a / §2b: G(s) = 1/cosh(√s D) (Neumann at 0, Dirichlet input)
  kHeatNeumannInterconnection,  ///< §4: G(s) = √s / sinh(√s D) (Dirichlet at 0, output u_x(0))
  kString,                      ///< §3a: G(s) = 1/cosh(sD) (free end at 0, Dirichlet input)
};
const char* ToString(BacksteppingLaw law);

struct BacksteppingOptions {
  BacksteppingLaw law{BacksteppingLaw::kAuto};
  double string_damping{1.0};  ///< c > 0 of §3a (target boundary condition w_x(0) = c w_t(0))
  /// Relative tolerance of the transfer-function identification at the test points.
  double identification_tolerance{1e-6};
};

/// What DesignBackstepping produces: the matrices the host's closed loop consumes.
struct BacksteppingDesign {
  Role role{Role::kActuator};
  BacksteppingLaw law{BacksteppingLaw::kTransport};
  std::string law_name;        ///< e.g. "docs/backstepping.md §2a heat actuator (Krstic 2009 SCL)"
  double D{0.0};               ///< normalized length (delay, or ℓ/√a, or ℓ/c)
  double scale{1.0};           ///< s = ℓ/D, ξ = x/s
  double string_damping{0.0};  ///< c (string only)
  Eigen::MatrixXd K_w;         ///< m × n (actuator): u = K_w w + K_z z
  Eigen::MatrixXd K_z;         ///< m × N (actuator)
  Eigen::MatrixXd L_w;         ///< n × p (sensor): host sign, see the file comment
  Eigen::MatrixXd Pi2L;        ///< N × p (sensor)
  /// The continuous ODE gain: γ(D) (actuator, equal to K_w) or the ODE injection (sensor).
  Eigen::MatrixXd continuous_ode_gain;
  Eigen::VectorXcd target_eigenvalues;      ///< σ(E + F K) or σ(E − L G)
  Eigen::VectorXcd target_pde_eigenvalues;  ///< the first few eigenvalues of the target PDE
  std::vector<std::string> notes;
};

/// The backstepping design for the cascade (E, F, G) with the PDE `model` (exact view, used to
/// identify the configuration and D) and its discrete view `discrete` (the plain plugin view).
/// @param g_or_c  sensor: G (what the plant feeds into the PDE boundary, Krstic's C); actuator:
///                unused (may be empty).
/// @param gain    actuator: K (1 × n, E + F K Hurwitz); sensor: L (n × 1, E − L G Hurwitz).
/// @throws DesignError for a configuration no law covers (names what was found), a law that does
///         not cover the role (§4 and §3b sensors), a non-Hurwitz gain, or unstable PDE modes.
/// @throws InputError for inconsistent sizes or a non-positive string damping.
BacksteppingDesign DesignBackstepping(const PdeModel& model, const DiscreteSystem& discrete,
                                      const Eigen::MatrixXd& E, const Eigen::MatrixXd& F,
                                      const Eigen::MatrixXd& g_or_c, Role role,
                                      const Eigen::MatrixXd& gain,
                                      const BacksteppingOptions& options = {});

/// @throws DesignError naming the eigenvalues when the PDE has modes with Re >= 0 (no law of
///         docs/backstepping.md covers them).
void RefuseUnstableModes(const PdeModel& model);

/// The configuration identified from G(s): the law and the normalized length D.
struct IdentifiedConfiguration {
  BacksteppingLaw law{BacksteppingLaw::kAuto};
  double D{0.0};
  double max_relative_error{0.0};
};
/// @throws DesignError when G(s) matches none of the covered transfer functions (or not `law`).
IdentifiedConfiguration IdentifyConfiguration(const PdeModel& model, BacksteppingLaw law,
                                              double tolerance = 1e-6);

// --- continuous kernels (exposed for verification) ---------------------------------------------

/// Ch(x), Sh(x) of A from one expm of M = [[0, A], [I, 0]] (docs/backstepping.md §0).
struct CoshSinh {
  Eigen::MatrixXd ch, sh;
};
CoshSinh MatrixCoshSinh(const Eigen::MatrixXd& a, double x);
/// Φ(x) = ∫_0^x e^{Aτ} dτ.
Eigen::MatrixXd IntegratedExponential(const Eigen::MatrixXd& a, double x);

/// Actuator law U = γ(D) X + ∫_0^D k(D−y) u(y) dy + ∫_0^D σ(D−y) u_t(y) dy (σ only for the
/// string): the three ingredients, in normalized coordinates, m = 1.
Eigen::RowVectorXd ActuatorStateGain(BacksteppingLaw law, const Eigen::MatrixXd& a,
                                     const Eigen::MatrixXd& b, const Eigen::MatrixXd& k, double d,
                                     double c = 1.0);
/// k(ξ), the kernel multiplying u(D − ξ).
double ActuatorKernel(BacksteppingLaw law, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                      const Eigen::MatrixXd& k, double xi, double c = 1.0);
/// σ(ξ), the kernel multiplying u_t(D − ξ) (string; 0 otherwise).
double ActuatorVelocityKernel(BacksteppingLaw law, const Eigen::MatrixXd& a,
                              const Eigen::MatrixXd& b, const Eigen::MatrixXd& k, double xi,
                              double c = 1.0);

/// Observer, docs/backstepping.md sign: X̂' = AX̂ + BU + ℓ_X (Y − û(0)), û_t = (PDE) + ℓ(x) (Y − û(0)).
/// ℓ_X = e^{AD}L (transport), Ch(D)L (heat), G(D)L (string §3b, derived only).
Eigen::VectorXd ObserverOdeGain(BacksteppingLaw law, const Eigen::MatrixXd& a,
                                const Eigen::MatrixXd& l, double d, double c = 1.0);
/// ℓ(x) = C e^{Ax} L (transport), C Ch(x) L (heat), C G(x) L (string, the û_t equation; the
/// v̂_t equation of §3b carries C G(x) A L, see StringObserverShape).
double ObserverPdeGain(BacksteppingLaw law, const Eigen::MatrixXd& a, const Eigen::MatrixXd& c_out,
                       const Eigen::MatrixXd& l, double x, double c = 1.0);
/// G(x) = cosh(Ax) + c sinh(Ax) (the §3a / §3b shape function).
Eigen::MatrixXd StringObserverShape(const Eigen::MatrixXd& a, double x, double c);

/// K_N of docs/backstepping.md §6 for which the Sylvester law u = K_N (w + Π z) equals the backstepping law.
/// @throws DesignError for the string (no such simple relation is claimed).
Eigen::MatrixXd EquivalentSylvesterGain(BacksteppingLaw law, const Eigen::MatrixXd& a,
                                        const Eigen::MatrixXd& k, double d);

}  // namespace pdeode::synthesis
