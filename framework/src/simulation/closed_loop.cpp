#include "pdeode/simulation/closed_loop.h"

#include <Eigen/SparseQR>
#include <Eigen/OrderingMethods>
#include <fmt/format.h>

#include "pdeode/core/error.h"
#include "pdeode/core/expression.h"

namespace pdeode::simulation {

namespace {

/// Collects triplets of a block matrix; dense blocks keep only nonzeros.
class BlockBuilder {
 public:
  BlockBuilder(Eigen::Index rows, Eigen::Index cols) : rows_(rows), cols_(cols) {}
  void Add(Eigen::Index row, Eigen::Index col, const SparseMatrix& block, double scale = 1.0) {
    for (int k = 0; k < block.outerSize(); ++k) {
      for (SparseMatrix::InnerIterator it(block, k); it; ++it) {
        entries_.emplace_back(row + it.row(), col + it.col(), scale * it.value());
      }
    }
  }
  void Add(Eigen::Index row, Eigen::Index col, const Eigen::MatrixXd& block, double scale = 1.0) {
    for (Eigen::Index j = 0; j < block.cols(); ++j) {
      for (Eigen::Index i = 0; i < block.rows(); ++i) {
        if (block(i, j) != 0.0) entries_.emplace_back(row + i, col + j, scale * block(i, j));
      }
    }
  }
  SparseMatrix Build() const {
    SparseMatrix matrix(rows_, cols_);
    matrix.setFromTriplets(entries_.begin(), entries_.end());  // sums duplicates
    matrix.prune(0.0);
    matrix.makeCompressed();
    return matrix;
  }

 private:
  Eigen::Index rows_, cols_;
  std::vector<Eigen::Triplet<double>> entries_;
};

Eigen::MatrixXd OrZero(const MatrixEntry& entry, Eigen::Index rows, Eigen::Index cols) {
  return entry.node ? entry.value : Eigen::MatrixXd(Eigen::MatrixXd::Zero(rows, cols));
}

}  // namespace

const StateBlock& ClosedLoop::Block(const std::string& name) const {
  for (const auto& block : blocks) {
    if (block.name == name) return block;
  }
  PDEODE_DEMAND_MSG(false, "closed loop has no state block '{}'", name);
}

Eigen::VectorXd InitialPdeState(const DiscreteSystem& system,
                                const std::map<std::string, std::string>& profiles,
                                const std::string& where) {
  const Eigen::Index n = system.A.rows();
  if (profiles.empty()) return Eigen::VectorXd::Zero(n);
  // Stack the named profiles' maps and target values; least squares gives the state.
  std::vector<Eigen::Triplet<double>> entries;
  std::vector<double> targets;
  Eigen::Index row = 0;
  for (const auto& [name, text] : profiles) {
    const ProfileMap* found = nullptr;
    std::string known;
    for (const auto& profile : system.profiles) {
      known += (known.empty() ? "" : ", ") + profile.name;
      if (profile.name == name) found = &profile;
    }
    if (found == nullptr) {
      throw InputError(fmt::format("{}.{}: the PDE has no profile '{}'; it has: {}", where, name, name, known));
    }
    const Expression expression(text, "x", where + "." + name);
    for (int k = 0; k < found->map.outerSize(); ++k) {
      for (SparseMatrix::InnerIterator it(found->map, k); it; ++it) {
        entries.emplace_back(row + it.row(), it.col(), it.value());
      }
    }
    for (Eigen::Index i = 0; i < found->map.rows(); ++i) targets.push_back(expression(system.nodes(i)));
    row += found->map.rows();
  }
  SparseMatrix stacked(row, n);
  stacked.setFromTriplets(entries.begin(), entries.end());
  stacked.makeCompressed();
  Eigen::SparseQR<SparseMatrix, Eigen::COLAMDOrdering<int>> qr(stacked);
  PDEODE_DEMAND(qr.info() == Eigen::Success);
  const Eigen::VectorXd values = Eigen::Map<const Eigen::VectorXd>(targets.data(), row);
  Eigen::VectorXd state = qr.solve(values);
  // Nodes that are inputs (a Dirichlet end) have zero rows: the state cannot hold them.
  for (Eigen::Index i = 0; i < state.size(); ++i) {
    if (!std::isfinite(state(i))) state(i) = 0.0;
  }
  return state;
}

ClosedLoop AssembleClosedLoop(const Scenario& scenario, const synthesis::DesignPde& pde,
                              const synthesis::SylvesterDesign* design,
                              const DiscreteSystem& simulated) {
  const auto& plant = scenario.plant;
  const Role role = scenario.pde.role;
  const bool open = scenario.simulation.loop == SimulationSection::Loop::kOpen || design == nullptr;
  const Eigen::Index n = plant.E.value.rows();
  const Eigen::Index big_n = simulated.A.rows();
  const Eigen::Index m = simulated.B.cols();
  const Eigen::Index q = simulated.C.rows();
  if (simulated.D.nonZeros() > 0) {
    throw DesignError("the PDE has a direct feedthrough D != 0 from input to output; closing the "
                      "loop through it would be an algebraic loop, which is not supported");
  }
  if (design != nullptr && big_n != pde.discrete().A.rows()) {
    throw InputError(fmt::format(
        "perturb: the simulated PDE has {} discrete states, the designed-for one {}; a "
        "perturbation must keep the grid (change coefficients, not the resolution)",
        big_n, pde.discrete().A.rows()));
  }

  ClosedLoop loop;
  loop.role = role;
  loop.plant_states = n;
  // The plant's PDE is the simulated one (perhaps perturbed); the controller's and the
  // observer's own PDE copies are the designed-for model (Theorems 3.2, 3.4: the nominal
  // controller acting on A + δA).
  const SparseMatrix& a_h = simulated.A;
  const SparseMatrix& b_h = simulated.B;
  const SparseMatrix& c_h = simulated.C;
  const DiscreteSystem& nominal = pde.discrete();
  const SparseMatrix& a_n = nominal.A;
  const SparseMatrix& b_n = nominal.B;
  const SparseMatrix& c_n = nominal.C;
  const Eigen::MatrixXd e = plant.E.value;
  const Eigen::VectorXd z0 =
      InitialPdeState(simulated, scenario.simulation.initial_profiles, "simulation.initial_profiles");

  if (role == Role::kActuator) {
    const Eigen::MatrixXd f = plant.F.value;                    // n × q
    const Eigen::MatrixXd j = OrZero(plant.J, n, m);            // n × m
    const Eigen::MatrixXd g = plant.G.value;                    // p × n
    const Eigen::Index p = g.rows();
    const Eigen::MatrixXd h = OrZero(plant.H, p, q);
    if (pde.filtered() && plant.J.node && !j.isZero()) {
      throw DesignError("plant.J with a non-admissible (filtered) PDE input is not supported");
    }
    const Eigen::MatrixXd fc = f * Eigen::MatrixXd(c_h);       // n × N, as dense as C_h is sparse
    const bool output_feedback = !open && design->type == DesignType::kOutput;
    const Eigen::Index n_a = output_feedback ? design->plant.E.rows() : 0;
    const Eigen::Index size = n + big_n + (output_feedback ? n_a + big_n : 0);
    loop.blocks = {{"w", 0, n}, {"z", n, big_n}};
    if (output_feedback) {
      loop.blocks.push_back({"controller_w", n + big_n, n_a});
      loop.blocks.push_back({"controller_z", n + big_n + n_a, big_n});
      loop.has_observer = true;
    }
    BlockBuilder a(size, size), b_ex(size, m), u_map(m, size), y_map(p, size);
    // Plant and PDE: ẇ = E w + F C_h z + J u,  ż = A_h z + B_h u.
    a.Add(0, 0, e);
    a.Add(0, n, fc);
    a.Add(n, n, a_h);
    // u = (law) + d: the law's part is added through u_map below; d enters as J d, B_h d.
    b_ex.Add(0, 0, j);
    b_ex.Add(n, 0, b_h);
    if (!open && !output_feedback) {
      u_map.Add(0, 0, design->K_w);
      u_map.Add(0, n, design->K_z);
    } else if (output_feedback) {
      // Σ_c of Theorem 3.4 with Remark 3.6, in the augmented coordinates of the design:
      //   w̃' = (E + LG + J K1) w̃ + ((F + LH) C P + J K2) z̃ − L y,   u = K1 w̃ + K2 z̃,
      //   z̃' = B K1 w̃ + (A + B K2) z̃.
      // The paper's z̃ lives on the stable part (P = I − V Uᵀ projects the moved modes out). The
      // projected dynamics P B K2 would be a dense N × N block; instead z̃ keeps its component
      // along the moved modes, which nothing reads: C P and K2 = K Π_h (Π_h V = 0) annihilate it,
      // so P z̃ evolves exactly as the paper's controller and A_cl stays sparse.
      // A backstepping law is K_w w + K_z z on the same states (no moved modes): the same Σ_c
      // with (K1, K2) = (K_w, K_z) is its observer-based output feedback (separation principle).
      const auto& aug = design->plant;
      const bool backstepping = design->method == DesignMethod::kBackstepping;
      const Eigen::MatrixXd k1 =
          backstepping ? design->K_w : Eigen::MatrixXd(design->K * design->split.t_inv.topRows(design->split.n1));
      const Eigen::MatrixXd k2 = backstepping ? design->K_z : Eigen::MatrixXd(design->K * design->Pi_h);
      const Eigen::MatrixXd& l = design->L_w;
      Eigen::MatrixXd cp = Eigen::MatrixXd(c_n);
      if (pde.mode_right().cols() > 0) cp -= (cp * pde.mode_right()) * pde.mode_left().transpose();
      const Eigen::Index cw = n + big_n, cz = n + big_n + n_a;
      a.Add(cw, cw, aug.E + l * aug.G + aug.J * k1);
      a.Add(cw, cz, (aug.F + l * aug.H) * cp + aug.J * k2);
      // − L y with y = G w + H C_h z (the plant's measured output, original coordinates).
      a.Add(cw, 0, -l * g);
      a.Add(cw, n, -l * h * Eigen::MatrixXd(c_h));
      a.Add(cz, cw, Eigen::MatrixXd(b_n * k1));
      a.Add(cz, cz, a_n);
      a.Add(cz, cz, Eigen::MatrixXd(b_n * k2));
      u_map.Add(0, cw, k1);
      u_map.Add(0, cz, k2);
    }
    loop.U = u_map.Build();
    loop.U_ex = SparseMatrix(m, m);
    loop.U_ex.setIdentity();
    // Close the loop: A += [J; B_h] U  (the control enters the plant and the PDE).
    BlockBuilder input(size, m);
    input.Add(0, 0, j);
    input.Add(n, 0, b_h);
    const SparseMatrix input_matrix = input.Build();
    loop.A = a.Build();
    if (!open) loop.A = SparseMatrix(loop.A + input_matrix * loop.U);
    loop.A.makeCompressed();
    loop.B_ex = b_ex.Build();
    y_map.Add(0, 0, g);
    y_map.Add(0, n, h * Eigen::MatrixXd(c_h));
    loop.Y = y_map.Build();
    loop.Y_ex = SparseMatrix(p, m);
    loop.x0 = Eigen::VectorXd::Zero(size);
    loop.x0.head(n) = plant.initial_state;
    loop.x0.segment(n, big_n) = z0;
    return loop;
  }

  // Sensor cascade: ẇ = E w + F d, ż = A_h z + B_h (G w + H d), y = C_h z + J w.
  const Eigen::MatrixXd f = plant.F.value;
  const Eigen::Index mu = f.cols();
  const Eigen::MatrixXd g = plant.G.value;            // m × n
  const Eigen::MatrixXd h = OrZero(plant.H, m, mu);
  const Eigen::MatrixXd j = OrZero(plant.J, q, n);
  const bool observer = !open;
  if (observer && !pde.moved_modes().empty()) {
    throw DesignError("simulating an observer whose sensor PDE has unstable modes is not supported yet");
  }
  const Eigen::Index size = observer ? 2 * (n + big_n) : n + big_n;
  loop.blocks = {{"w", 0, n}, {"z", n, big_n}};
  BlockBuilder a(size, size), b_ex(size, mu), y_map(q, size), error(n, size);
  a.Add(0, 0, e);
  a.Add(n, 0, Eigen::MatrixXd(b_h * g));
  a.Add(n, n, a_h);
  b_ex.Add(0, 0, f);
  b_ex.Add(n, 0, Eigen::MatrixXd(b_h * h));
  y_map.Add(0, n, c_h);
  y_map.Add(0, 0, j);
  if (observer) {
    // Theorem 4.2 with Remark 4.5:
    //   ŵ' = (E + L̃J) ŵ + L̃ C ẑ − L̃ y + F u,   ẑ' = (B G + Π2L J) ŵ + (A + Π2L C) ẑ − Π2L y + B H u.
    loop.has_observer = true;
    loop.blocks.push_back({"w_hat", n + big_n, n});
    loop.blocks.push_back({"z_hat", 2 * n + big_n, big_n});
    const Eigen::MatrixXd& lt = design->L_w;   // L̃ = T [L; 0]
    const Eigen::MatrixXd& pil = design->Pi2L; // Π2 L
    const Eigen::Index ow = n + big_n, oz = 2 * n + big_n;
    a.Add(ow, ow, e + lt * j);
    a.Add(ow, oz, Eigen::MatrixXd(lt * Eigen::MatrixXd(c_n)));
    a.Add(ow, n, Eigen::MatrixXd(-lt * Eigen::MatrixXd(c_h)));
    a.Add(ow, 0, -lt * j);
    a.Add(oz, ow, Eigen::MatrixXd(b_n * g) + pil * j);
    a.Add(oz, oz, a_n);
    a.Add(oz, oz, Eigen::MatrixXd(pil * Eigen::MatrixXd(c_n)));
    a.Add(oz, n, Eigen::MatrixXd(-pil * Eigen::MatrixXd(c_h)));
    a.Add(oz, 0, -pil * j);
    b_ex.Add(ow, 0, f);
    b_ex.Add(oz, 0, Eigen::MatrixXd(b_n * h));
    error.Add(0, 0, Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n)));
    error.Add(0, ow, Eigen::MatrixXd(-Eigen::MatrixXd::Identity(n, n)));
    loop.error_map = error.Build();
  }
  loop.A = a.Build();
  loop.B_ex = b_ex.Build();
  loop.Y = y_map.Build();
  loop.Y_ex = SparseMatrix(q, mu);
  loop.U = SparseMatrix(mu, size);
  loop.U_ex = SparseMatrix(mu, mu);
  loop.U_ex.setIdentity();
  loop.x0 = Eigen::VectorXd::Zero(size);
  loop.x0.head(n) = plant.initial_state;
  loop.x0.segment(n, big_n) = z0;
  return loop;
}

}  // namespace pdeode::simulation
