// Backstepping laws and observers of docs/backstepping.md (see backstepping.h for conventions and provenance).
#include "pdeode/synthesis/backstepping.h"

#include <fmt/format.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/synthesis/sylvester_design.h"

namespace pdeode::synthesis {
namespace {

using Eigen::MatrixXd;

constexpr double kPi = 3.14159265358979323846;

double Scalar(const MatrixXd& m) { return m(0, 0); }

const ProfileMap* FindProfile(const DiscreteSystem& discrete, const std::string& name) {
  for (const auto& p : discrete.profiles) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

// Trapezoid weights on the (possibly non-uniform) nodes.
Eigen::VectorXd TrapezoidWeights(const Eigen::VectorXd& x) {
  const Eigen::Index n = x.size();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  for (Eigen::Index j = 0; j + 1 < n; ++j) {
    const double h = x(j + 1) - x(j);
    w(j) += h / 2;
    w(j + 1) += h / 2;
  }
  return w;
}

// Row j of a sparse matrix is zero?
bool RowIsZero(const SparseMatrix& m, Eigen::Index row) {
  for (int k = 0; k < m.outerSize(); ++k) {
    for (SparseMatrix::InnerIterator it(m, k); it; ++it) {
      if (it.row() == row && it.value() != 0.0) return false;
    }
  }
  return true;
}

// For a selection-type profile map (each state column holds one 1 at its node): node of each
// state column, -1 when the column is empty (a state of another field).
std::vector<Eigen::Index> StateNodes(const SparseMatrix& map, const std::string& name) {
  std::vector<Eigen::Index> node(static_cast<size_t>(map.cols()), -1);
  for (int k = 0; k < map.outerSize(); ++k) {
    for (SparseMatrix::InnerIterator it(map, k); it; ++it) {
      if (it.value() == 0.0) continue;
      const auto col = static_cast<size_t>(it.col());
      if (std::abs(it.value() - 1.0) > 1e-12 || node[col] != -1) {
        throw DesignError(fmt::format(
            "backstepping observer: the profile map '{}' is not a node selection (state {} has "
            "weight {:g}); a pointwise injection cannot be mapped onto this state",
            name, it.col(), it.value()));
      }
      node[col] = it.row();
    }
  }
  return node;
}

Eigen::VectorXcd Eigenvalues(const MatrixXd& m) {
  return Eigen::EigenSolver<MatrixXd>(m, false).eigenvalues();
}

Complex Candidate(BacksteppingLaw law, Complex s, double d) {
  switch (law) {
    case BacksteppingLaw::kTransport: return std::exp(-s * d);
    case BacksteppingLaw::kHeat: return 1.0 / std::cosh(std::sqrt(s) * d);
    case BacksteppingLaw::kHeatNeumannInterconnection: {
      const Complex r = std::sqrt(s);
      return r / std::sinh(r * d);
    }
    case BacksteppingLaw::kString: return 1.0 / std::cosh(s * d);
    case BacksteppingLaw::kAuto: break;
  }
  return {};
}

const char* Formula(BacksteppingLaw law) {
  switch (law) {
    case BacksteppingLaw::kTransport: return "e^{-sD}";
    case BacksteppingLaw::kHeat: return "1/cosh(sqrt(s) D)";
    case BacksteppingLaw::kHeatNeumannInterconnection: return "sqrt(s)/sinh(sqrt(s) D)";
    case BacksteppingLaw::kString: return "1/cosh(s D)";
    case BacksteppingLaw::kAuto: break;
  }
  return "?";
}

// D from the real value g = G(1) (NaN where impossible).
double FitLength(BacksteppingLaw law, double g) {
  if (!(g > 0.0) || !std::isfinite(g)) return std::nan("");
  switch (law) {
    case BacksteppingLaw::kTransport: return -std::log(g);
    case BacksteppingLaw::kHeat:
    case BacksteppingLaw::kString: return g < 1.0 ? std::acosh(1.0 / g) : std::nan("");
    case BacksteppingLaw::kHeatNeumannInterconnection: return std::asinh(1.0 / g);
    case BacksteppingLaw::kAuto: break;
  }
  return std::nan("");
}

}  // namespace

const char* ToString(BacksteppingLaw law) {
  switch (law) {
    case BacksteppingLaw::kAuto: return "auto";
    case BacksteppingLaw::kTransport: return "transport";
    case BacksteppingLaw::kHeat: return "heat";
    case BacksteppingLaw::kHeatNeumannInterconnection: return "heat_neumann_interconnection";
    case BacksteppingLaw::kString: return "string";
  }
  return "?";
}

// --- matrix functions ---------------------------------------------------------------------------

CoshSinh MatrixCoshSinh(const MatrixXd& a, double x) {
  const Eigen::Index n = a.rows();
  MatrixXd m = MatrixXd::Zero(2 * n, 2 * n);
  m.topRightCorner(n, n) = a;
  m.bottomLeftCorner(n, n).setIdentity();
  const MatrixXd e = (m * x).exp();
  // e^{Mx} = [[Ch, A Sh], [Sh, Ch]]: Sh is the LOWER-left block (docs/backstepping.md §0 pitfall).
  return {e.topLeftCorner(n, n), e.bottomLeftCorner(n, n)};
}

MatrixXd IntegratedExponential(const MatrixXd& a, double x) {
  const Eigen::Index n = a.rows();
  MatrixXd m = MatrixXd::Zero(2 * n, 2 * n);
  m.topLeftCorner(n, n) = a;
  m.topRightCorner(n, n).setIdentity();
  return (m * x).exp().topRightCorner(n, n);
}

MatrixXd StringObserverShape(const MatrixXd& a, double x, double c) {
  const MatrixXd ep = (a * x).exp(), em = (-a * x).exp();
  return 0.5 * (1.0 + c) * ep + 0.5 * (1.0 - c) * em;
}

Eigen::RowVectorXd ActuatorStateGain(BacksteppingLaw law, const MatrixXd& a, const MatrixXd& /*b*/,
                                     const MatrixXd& k, double d, double c) {
  switch (law) {
    case BacksteppingLaw::kTransport: return k * (a * d).exp();
    case BacksteppingLaw::kHeat: return k * MatrixCoshSinh(a, d).ch;
    case BacksteppingLaw::kHeatNeumannInterconnection: return k * MatrixCoshSinh(a, d).sh;
    case BacksteppingLaw::kString: return k * StringObserverShape(a, d, c);
    case BacksteppingLaw::kAuto: break;
  }
  throw DesignError("backstepping: no law selected");
}

double ActuatorKernel(BacksteppingLaw law, const MatrixXd& a, const MatrixXd& b, const MatrixXd& k,
                      double xi, double c) {
  switch (law) {
    case BacksteppingLaw::kTransport: return Scalar(k * (a * xi).exp() * b);
    case BacksteppingLaw::kHeat:
    case BacksteppingLaw::kHeatNeumannInterconnection:
      return Scalar(k * MatrixCoshSinh(a, xi).sh * b);
    case BacksteppingLaw::kString: {
      // sinh(Aξ) + c cosh(Aξ) = (1+c)/2 e^{Aξ} − (1−c)/2 e^{−Aξ}
      const MatrixXd ep = (a * xi).exp(), em = (-a * xi).exp();
      return Scalar(k * (0.5 * (1.0 + c) * ep - 0.5 * (1.0 - c) * em) * b);
    }
    case BacksteppingLaw::kAuto: break;
  }
  throw DesignError("backstepping: no law selected");
}

double ActuatorVelocityKernel(BacksteppingLaw law, const MatrixXd& a, const MatrixXd& b,
                              const MatrixXd& k, double xi, double c) {
  if (law != BacksteppingLaw::kString) return 0.0;
  const MatrixXd phi = IntegratedExponential(a, xi), phim = IntegratedExponential(-a, xi);
  return -c + Scalar(k * (0.5 * (1.0 + c) * phi + 0.5 * (1.0 - c) * phim) * b);
}

Eigen::VectorXd ObserverOdeGain(BacksteppingLaw law, const MatrixXd& a, const MatrixXd& l, double d,
                                double c) {
  switch (law) {
    case BacksteppingLaw::kTransport: return (a * d).exp() * l;
    case BacksteppingLaw::kHeat: return MatrixCoshSinh(a, d).ch * l;
    case BacksteppingLaw::kString: return StringObserverShape(a, d, c) * l;
    default: break;
  }
  throw DesignError(fmt::format("backstepping: no observer for the law '{}'", ToString(law)));
}

double ObserverPdeGain(BacksteppingLaw law, const MatrixXd& a, const MatrixXd& c_out,
                       const MatrixXd& l, double x, double c) {
  switch (law) {
    case BacksteppingLaw::kTransport: return Scalar(c_out * (a * x).exp() * l);
    case BacksteppingLaw::kHeat: return Scalar(c_out * MatrixCoshSinh(a, x).ch * l);
    case BacksteppingLaw::kString: return Scalar(c_out * StringObserverShape(a, x, c) * l);
    default: break;
  }
  throw DesignError(fmt::format("backstepping: no observer for the law '{}'", ToString(law)));
}

MatrixXd EquivalentSylvesterGain(BacksteppingLaw law, const MatrixXd& a, const MatrixXd& k,
                                 double d) {
  switch (law) {
    case BacksteppingLaw::kTransport: return k * (a * d).exp();
    case BacksteppingLaw::kHeat: return k * MatrixCoshSinh(a, d).ch;
    case BacksteppingLaw::kHeatNeumannInterconnection: return k * MatrixCoshSinh(a, d).sh;
    default: break;
  }
  throw DesignError(fmt::format(
      "backstepping: no Sylvester-equivalent gain is stated for the law '{}' (docs/backstepping.md §6 covers "
      "transport and heat only)",
      ToString(law)));
}

// --- identification -----------------------------------------------------------------------------

IdentifiedConfiguration IdentifyConfiguration(const PdeModel& model, BacksteppingLaw law,
                                              double tolerance) {
  const Eigen::MatrixXcd g1 = model.TransferFunction(Complex(1.0, 0.0));
  if (g1.rows() != 1 || g1.cols() != 1) {
    throw DesignError(fmt::format(
        "backstepping: the PDE has {} outputs and {} inputs; the laws of docs/backstepping.md are for one "
        "boundary input and one output",
        g1.rows(), g1.cols()));
  }
  const std::vector<BacksteppingLaw> all = {BacksteppingLaw::kTransport, BacksteppingLaw::kHeat,
                                            BacksteppingLaw::kHeatNeumannInterconnection,
                                            BacksteppingLaw::kString};
  const std::vector<BacksteppingLaw> candidates =
      law == BacksteppingLaw::kAuto ? all : std::vector<BacksteppingLaw>{law};
  const std::vector<Complex> points = {{0.5, 1.0}, {2.0, -0.7}, {-0.3, 2.0}, {3.0, 0.0}, {0.2, 0.3}};
  std::string tried;
  for (const auto cand : candidates) {
    const double d = std::abs(g1(0, 0).imag()) < 1e-12 ? FitLength(cand, g1(0, 0).real())
                                                         : std::nan("");
    double err = std::numeric_limits<double>::infinity();
    if (std::isfinite(d) && d > 0.0) {
      err = 0.0;
      for (const Complex s : points) {
        const Complex ref = Candidate(cand, s, d);
        const Complex got = model.TransferFunction(s)(0, 0);
        err = std::max(err, std::abs(got - ref) / std::abs(ref));
      }
    }
    if (err <= tolerance) return {cand, d, err};
    tried += fmt::format("\n  {} G(s) = {}: {}", ToString(cand), Formula(cand),
                         std::isfinite(err) ? fmt::format("D = {:.6g}, relative misfit {:.2e}", d, err)
                                            : std::string("G(1) does not fit"));
  }
  throw DesignError(fmt::format(
      "backstepping: the PDE's transfer function is not one a backstepping law of docs/backstepping.md covers "
      "(G(1) = {:.6g}{:+.6g}i; tolerance {:.1e}):{}\nCovered: transport z_t = z_x (speed rescaled, "
      "no reaction); heat with Neumann end at the ODE and Dirichlet input (§2a); heat with "
      "Dirichlet end and flux output (Neumann interconnection §4); undamped string with free end "
      "and Dirichlet input (§3a). Not covered e.g.: Neumann input on a rod with a zero eigenvalue "
      "(paper Example 5.1), reaction terms, variable coefficients, damped ends.",
      g1(0, 0).real(), g1(0, 0).imag(), tolerance, tried));
}

// --- the design ---------------------------------------------------------------------------------

void RefuseUnstableModes(const PdeModel& model) {
  const auto modes = model.UnstableModes();
  if (modes.empty()) return;
  std::string values;
  for (const auto& mode : modes) {
    values += fmt::format("{}{:g}", values.empty() ? "" : ", ", mode.eigenvalue);
    if (mode.pair()) values += fmt::format(" +- {:g}i", mode.frequency);
  }
  throw DesignError(fmt::format(
      "backstepping: the PDE has eigenvalues with Re >= 0 ({}); the laws of docs/backstepping.md act on a stable "
      "PDE with a Dirichlet input (e.g. the paper's Example 5.1, a Neumann input on a rod with the "
      "eigenvalue 0, is not the setting of §2a). Use design.method: sylvester, which moves such "
      "modes into the ODE",
      values));
}

BacksteppingDesign DesignBackstepping(const PdeModel& model, const DiscreteSystem& discrete,
                                      const MatrixXd& E, const MatrixXd& F, const MatrixXd& g_or_c,
                                      Role role, const MatrixXd& gain,
                                      const BacksteppingOptions& options) {
  const Eigen::Index n = E.rows();
  if (E.cols() != n || n == 0) throw InputError("backstepping: E must be square and non-empty");
  RefuseUnstableModes(model);
  const IdentifiedConfiguration id =
      IdentifyConfiguration(model, options.law, options.identification_tolerance);
  BacksteppingDesign out;
  out.role = role;
  out.law = id.law;
  out.D = id.D;
  const double c = options.string_damping;
  if (id.law == BacksteppingLaw::kString) {
    if (!(c > 0.0) || !std::isfinite(c)) {
      throw InputError(fmt::format("backstepping: string_damping c = {:g} must be > 0", c));
    }
    out.string_damping = c;
  }
  if (discrete.dimension() != 1) {
    throw DesignError("backstepping: the laws are for an interval (1-D nodes); this PDE is a plate");
  }
  const Eigen::VectorXd x = discrete.nodes.col(0);
  if (x.size() < 3 || std::abs(x(0)) > 1e-12) {
    throw DesignError("backstepping: the discrete view must have nodes 0 = x_0 < ... < x_N = l");
  }
  const double length = x(x.size() - 1);
  out.scale = length / id.D;
  const double s = out.scale;
  const Eigen::VectorXd w = TrapezoidWeights(x) / s;  // weights in ξ = x/s
  const Eigen::Index last = x.size() - 1;
  const Eigen::Index big_n = discrete.state_size();

  const bool wave = id.law == BacksteppingLaw::kString;
  const ProfileMap* pz = FindProfile(discrete, wave ? "displacement" : "z");
  const ProfileMap* pv = wave ? FindProfile(discrete, "velocity") : nullptr;
  if (pz == nullptr || (wave && pv == nullptr)) {
    throw DesignError(fmt::format(
        "backstepping ({}): the discrete view has no profile '{}' (a transfer function can match "
        "while the state is another PDE's, e.g. the absorbing string of Example 5.2 is a pure "
        "delay); refused",
        ToString(id.law), wave ? "displacement/velocity" : "z"));
  }
  if (pz->map.rows() != x.size() || pz->map.cols() != big_n) {
    throw InputError("backstepping: the profile map does not match the nodes and states");
  }
  // The transfer function alone does not fix the boundary conditions (e.g. a rod with z(0) = 0,
  // flux input z_x(ℓ) = u and flux output z_x(0) also has G = 1/cosh(√s ℓ)); check the structure
  // of the discrete view: a Dirichlet (value) input at x = ℓ is not a state, and the output is
  // the value at x = 0 (or, for §4, the Dirichlet end x = 0 is not a state either).
  if (!RowIsZero(pz->map, last)) {
    throw DesignError(fmt::format(
        "backstepping ({}): the input node x = l is a state of the discrete view, so the input is "
        "not a Dirichlet (value) input as the laws of docs/backstepping.md assume (G(s) matches, the boundary "
        "conditions do not); refused",
        ToString(id.law)));
  }
  if (id.law == BacksteppingLaw::kHeatNeumannInterconnection) {
    if (!RowIsZero(pz->map, 0)) {
      throw DesignError("backstepping (§4): the node x = 0 is a state; §4 needs u(0) = 0");
    }
  } else {
    const MatrixXd c_h = MatrixXd(discrete.C), first = MatrixXd(pz->map).row(0);
    if (c_h.rows() != 1 || (c_h - first).norm() > 1e-12 * std::max(1.0, first.norm())) {
      throw DesignError(fmt::format(
          "backstepping ({}): the output is not the value u(0) at the ODE end; refused",
          ToString(id.law)));
    }
  }

  switch (id.law) {
    case BacksteppingLaw::kTransport:
      out.law_name = role == Role::kActuator
                         ? "docs/backstepping.md §1a transport/delay predictor (Krstic-Smyshlyaev 2008) [derived]"
                         : "docs/backstepping.md §1b sensor-delay observer (Krstic-Smyshlyaev 2008) [derived]";
      break;
    case BacksteppingLaw::kHeat:
      out.law_name = role == Role::kActuator
                         ? "docs/backstepping.md §2a heat actuator (Krstic 2009 SCL) [derived]"
                         : "docs/backstepping.md §2b heat sensor observer (Krstic 2009 SCL) [derived here, "
                           "not taken from the paper]";
      for (int k = 0; k < 6; ++k) {
        out.target_pde_eigenvalues.conservativeResize(k + 1);
        out.target_pde_eigenvalues(k) = -std::pow((2 * k + 1) * kPi / (2 * id.D), 2);
      }
      break;
    case BacksteppingLaw::kHeatNeumannInterconnection:
      out.law_name = "docs/backstepping.md §4 heat, Neumann interconnection (Susto-Krstic 2010) [derived]";
      for (int k = 1; k <= 6; ++k) {
        out.target_pde_eigenvalues.conservativeResize(k);
        out.target_pde_eigenvalues(k - 1) = -std::pow(k * kPi / id.D, 2);
      }
      break;
    case BacksteppingLaw::kString: {
      out.law_name = "docs/backstepping.md §3a string actuator (Krstic 2009 TAC) [derived]";
      const int count = 6;
      if (std::abs(c - 1.0) > 1e-14) {
        out.target_pde_eigenvalues.resize(count);
        const int less[] = {0, -1, 1, -2, 2, -3}, more[] = {0, 1, -1, 2, -2, 3};
        for (int k = 0; k < count; ++k) {
          const int kk = c < 1.0 ? less[k] : more[k];
          const double re = std::log(std::abs((1.0 - c) / (1.0 + c))) / (2 * id.D);
          const double im = c < 1.0 ? kPi * (2 * kk + 1) / (2 * id.D) : 2 * kPi * kk / (2 * id.D);
          out.target_pde_eigenvalues(k) = Complex(re, im);
        }
      }
      break;
    }
    case BacksteppingLaw::kAuto: break;
  }

  if (role == Role::kActuator) {
    if (F.rows() != n || F.cols() != 1 || gain.rows() != 1 || gain.cols() != n) {
      throw InputError(fmt::format(
          "backstepping actuator: need F n x 1 and K 1 x n (n = {}), got F {}x{}, K {}x{}", n,
          F.rows(), F.cols(), gain.rows(), gain.cols()));
    }
    if (discrete.B.cols() != 1) throw InputError("backstepping: the PDE must have one input");
    out.target_eigenvalues = Eigenvalues(E + F * gain);
    if (out.target_eigenvalues.real().maxCoeff() >= 0.0) {
      throw DesignError(fmt::format("backstepping: E + F K is not Hurwitz (max Re = {:g})",
                                    out.target_eigenvalues.real().maxCoeff()));
    }
    const double d = id.D;
    const Eigen::RowVectorXd gamma = ActuatorStateGain(id.law, E, F, gain, d, c);
    Eigen::RowVectorXd qz(x.size()), qv = Eigen::RowVectorXd::Zero(x.size());
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      const double xi = std::max(0.0, d - x(j) / s);
      qz(j) = w(j) * ActuatorKernel(id.law, E, F, gain, xi, c);
      if (wave) qv(j) = w(j) * ActuatorVelocityKernel(id.law, E, F, gain, xi, c);
    }
    if (RowIsZero(pz->map, last)) {
      // u(D) = U is the input itself, not a state: its quadrature term is extrapolated linearly
      // from the two state nodes before it, u(x_N) = u(x_{N−1}) + ρ (u(x_{N−1}) − u(x_{N−2})),
      // ρ = h_N / h_{N−1} (docs/backstepping.md §7). One O(h³) interval keeps the quadrature
      // second order and the law free of an algebraic loop; keeping the trapezoid term and
      // solving U = (...)/(1 − (h/2) k(0)) instead puts an O(h) factor on every gain (0.75 % on
      // K_w at N = 200 for the unit delay), since u is not continuous at x = ℓ at t = 0.
      const double rho = (x(last) - x(last - 1)) / (x(last - 1) - x(last - 2));
      qz(last - 1) += (1.0 + rho) * qz(last);
      qz(last - 2) -= rho * qz(last);
      qz(last) = 0.0;
    }
    if (wave) {
      if (RowIsZero(pv->map, last)) {
        // σ(0) U̇ at the input node: U̇ is not in the state; u_t(x_{N−1}) = U̇ + O(h), so moving
        // the term to the neighbour keeps an O(h²) quadrature error (dropping it would be O(h)).
        out.notes.push_back(fmt::format(
            "string: the endpoint term sigma(0) dU/dt (weight {:.3g}) uses u_t(x_(N-1)) for dU/dt",
            qv(last)));
        qv(last - 1) += qv(last);
        qv(last) = 0.0;
      }
    }
    out.continuous_ode_gain = gamma;
    out.K_w = gamma;
    out.K_z = qz * pz->map;
    if (wave) out.K_z += qv * pv->map;
    return out;
  }

  // Sensor.
  if (id.law == BacksteppingLaw::kHeatNeumannInterconnection) {
    throw DesignError(
        "backstepping: no observer is given for the Neumann interconnection (docs/backstepping.md §4 treats the "
        "actuator only)");
  }
  if (id.law == BacksteppingLaw::kString) {
    throw DesignError(
        "backstepping: the string sensor observer of docs/backstepping.md §3b (derived there, not from the "
        "paper) needs the output derivative dY/dt in its boundary condition, and its delayed-output "
        "alternative needs 2D of stored output; neither fits the host's observer structure "
        "(injection through C_h z_hat - y only). Refused.");
  }
  if (g_or_c.rows() != 1 || g_or_c.cols() != n || gain.rows() != n || gain.cols() != 1) {
    throw InputError(fmt::format(
        "backstepping observer: need G 1 x n and L n x 1 (n = {}), got G {}x{}, L {}x{}", n,
        g_or_c.rows(), g_or_c.cols(), gain.rows(), gain.cols()));
  }
  out.target_eigenvalues = Eigenvalues(E - gain * g_or_c);
  if (out.target_eigenvalues.real().maxCoeff() >= 0.0) {
    throw DesignError(fmt::format(
        "backstepping: E - L G is not Hurwitz (max Re = {:g}); note the sign convention "
        "(the Sylvester code's L has E + L G Hurwitz: pass -L)",
        out.target_eigenvalues.real().maxCoeff()));
  }
  const Eigen::VectorXd lx = ObserverOdeGain(id.law, E, gain, id.D, c);
  out.continuous_ode_gain = lx;
  out.L_w = -lx;
  const std::vector<Eigen::Index> node = StateNodes(pz->map, pz->name);
  out.Pi2L = MatrixXd::Zero(big_n, 1);
  for (Eigen::Index k = 0; k < big_n; ++k) {
    const Eigen::Index j = node[static_cast<size_t>(k)];
    if (j < 0) continue;
    out.Pi2L(k, 0) = -ObserverPdeGain(id.law, E, g_or_c, gain, x(j) / s, c);
  }
  return out;
}

}  // namespace pdeode::synthesis
