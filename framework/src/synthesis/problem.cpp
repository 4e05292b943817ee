#include "pdeode/synthesis/problem.h"

#include <fmt/format.h>

#include "pdeode/synthesis/regulation.h"

namespace pdeode::synthesis {

PlantMatrices BindPlant(const PlantSection& plant, Eigen::Index pde_inputs, Eigen::Index pde_outputs,
                        Role role) {
  if (!plant.given) {
    // A PDE alone (regulation only): no plant states, and the measured output is the PDE's own,
    // y = C_Λ z (G is q x 0, H = I).
    PlantMatrices none;
    none.E = Eigen::MatrixXd::Zero(0, 0);
    none.F = Eigen::MatrixXd::Zero(0, pde_outputs);
    none.J = Eigen::MatrixXd::Zero(0, pde_inputs);
    none.G = Eigen::MatrixXd::Zero(pde_outputs, 0);
    none.H = Eigen::MatrixXd::Identity(pde_outputs, pde_outputs);
    none.initial_state = Eigen::VectorXd::Zero(0);
    return none;
  }
  const InputLocation& where = plant.at;
  const Eigen::Index n = plant.E.value.rows();
  const Eigen::Index m = pde_inputs;
  const Eigen::Index q = pde_outputs;
  const auto expect = [&](const MatrixEntry& entry, const char* name, Eigen::Index rows,
                          Eigen::Index cols, const std::string& why) {
    if (entry.value.rows() != rows || entry.value.cols() != cols) {
      entry.Fail(where, fmt::format("{} must be {} x {} ({}), got {} x {}", name, rows, cols, why,
                                    entry.value.rows(), entry.value.cols()));
    }
  };
  const auto or_zero = [](const MatrixEntry& entry, Eigen::Index rows, Eigen::Index cols) {
    return entry.given() ? entry.value : Eigen::MatrixXd(Eigen::MatrixXd::Zero(rows, cols));
  };
  // Entries near the floating-point range leave no eigenvalue computable (1e308 squared is inf).
  if (!(plant.E.value.cwiseAbs().maxCoeff() < 1e150)) {
    plant.E.Fail(where, fmt::format("E has an entry of magnitude {:.3g}: entries must stay below 1e150 for "
                                    "its eigenvalues to be computable", plant.E.value.cwiseAbs().maxCoeff()));
  }
  PlantMatrices bound;
  bound.E = plant.E.value;
  bound.initial_state = plant.initial_state;
  if (role == Role::kActuator) {
    expect(plant.F, "F", n, q, fmt::format("n x q: the PDE has {} output(s)", q));
    if (plant.J.given()) expect(plant.J, "J", n, m, fmt::format("n x m: the PDE has {} input(s)", m));
    const Eigen::Index p = plant.G.value.rows();
    expect(plant.G, "G", p, n, "p x n");
    if (plant.H.given()) expect(plant.H, "H", p, q, "p x q");
    bound.F = plant.F.value;
    bound.G = plant.G.value;
    bound.H = or_zero(plant.H, p, q);
    bound.J = or_zero(plant.J, n, m);
  } else {
    const Eigen::Index mu = plant.F.value.cols();
    expect(plant.F, "F", n, mu, "n x (number of plant inputs)");
    expect(plant.G, "G", m, n, fmt::format("(PDE inputs) x n: the PDE has {} input(s)", m));
    if (plant.H.given()) expect(plant.H, "H", m, mu, "(PDE inputs) x (plant inputs)");
    if (plant.J.given()) expect(plant.J, "J", q, n, fmt::format("p x n: the PDE has {} output(s)", q));
    bound.F = plant.F.value;
    bound.G = plant.G.value;
    bound.H = or_zero(plant.H, m, mu);
    bound.J = or_zero(plant.J, q, n);
  }
  bound.has_J = plant.J.given() && !bound.J.isZero();
  return bound;
}

CascadeProblem BindProblem(const PlantSection& plant, const DesignSection& design, Eigen::Index pde_inputs,
                           Eigen::Index pde_outputs, Role role, const RegulationSection& regulation) {
  CascadeProblem problem{role, BindPlant(plant, pde_inputs, pde_outputs, role), design, nullptr};
  if (regulation.enabled) {
    auto bound = std::make_shared<Regulation>(BindRegulation(regulation, problem.plant, pde_inputs, pde_outputs));
    problem.plant = WithInternalModel(problem.plant, *bound);
    problem.regulation = std::move(bound);
  }
  return problem;
}

}  // namespace pdeode::synthesis
