#include "pdeode/simulation/closed_loop.h"

#include <Eigen/SparseQR>
#include <Eigen/OrderingMethods>
#include <fmt/format.h>

#include "pdeode/core/error.h"
#include "pdeode/core/expression.h"

namespace pdeode::simulation {

const StateBlock& ClosedLoop::Block(const std::string& name) const {
  for (const auto& block : blocks) {
    if (block.name == name) return block;
  }
  // A realization read from a file can lack a block the run looks up (its list is data there).
  throw DesignError(fmt::format("the closed loop has no state block '{}' (a stored realization without it?)", name));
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
    const bool plate = system.dimension() == 2;
    const Expression expression = plate ? Expression(text, "x", "y", where + "." + name)
                                        : Expression(text, "x", where + "." + name);
    for (int k = 0; k < found->map.outerSize(); ++k) {
      for (SparseMatrix::InnerIterator it(found->map, k); it; ++it) {
        entries.emplace_back(row + it.row(), it.col(), it.value());
      }
    }
    for (Eigen::Index i = 0; i < found->map.rows(); ++i) {
      targets.push_back(plate ? expression(system.nodes(i, 0), system.nodes(i, 1)) : expression(system.nodes(i, 0)));
    }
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

ClosedLoop AssembleClosedLoop(const synthesis::DiscreteCascade& cascade,
                              const synthesis::ControllerRealization* realization,
                              const Eigen::VectorXd& cascade_initial_state) {
  using synthesis::BlockBuilder;
  using synthesis::ControllerRealization;
  using synthesis::Signal;
  const Eigen::Index n_p = cascade.states();
  const Eigen::Index n_c = realization != nullptr ? realization->states() : 0;
  const Eigen::Index size = n_p + n_c;
  const Eigen::Index inputs = cascade.inputs();
  const Eigen::Index n = cascade.plant_states;
  PDEODE_DEMAND(cascade_initial_state.size() == n_p);

  ClosedLoop loop;
  loop.role = cascade.role;
  loop.plant_states = n;
  loop.blocks = {{"w", 0, n}, {"z", n, cascade.pde_states}};
  loop.controller = {"controller", n_p, n_c};
  loop.x0 = Eigen::VectorXd::Zero(size);
  loop.x0.head(n_p) = cascade_initial_state;
  loop.U_ex = SparseMatrix(inputs, inputs);
  loop.U_ex.setIdentity();
  loop.Y = synthesis::Embed(cascade.C, cascade.outputs(), size, 0, 0);
  loop.Y_ex = SparseMatrix(cascade.outputs(), inputs);
  if (cascade.pde_input.size() > 0) {
    loop.pde_input = synthesis::Embed(cascade.pde_input, cascade.pde_input.rows(), size, 0, 0);
    loop.pde_input_ex = cascade.pde_input_ex;
  }

  BlockBuilder a(size, size), b_ex(size, inputs);
  a.Add(0, 0, cascade.A);
  b_ex.Add(0, 0, cascade.B);
  if (realization == nullptr) {
    loop.A = numerics::SparsePlusLowRank(a.Build());
    loop.B_ex = b_ex.Build();
    loop.U = SparseMatrix(inputs, size);
    return loop;
  }

  const auto& r = *realization;
  const auto* state_port = r.Input(Signal::kCascadeState);
  const auto* measurement_port = r.Input(Signal::kMeasurement);
  const auto* input_port = r.Input(Signal::kPlantInput);
  const auto check = [&](const synthesis::RealizationInput* port, Eigen::Index columns) {
    if (port == nullptr) return;
    if (port->B.rows() != n_c || port->B.cols() != columns || port->D.rows() != r.outputs() ||
        port->D.cols() != columns) {
      throw DesignError(fmt::format(
          "the {} was realized for a cascade with other sizes (its {}-port is {} x {}, the "
          "simulated cascade's signal has {} entries): a perturbation must keep the grid",
          r.law, ToString(port->signal), port->B.rows(), port->B.cols(), columns));
    }
  };
  check(state_port, n_p);
  check(measurement_port, cascade.outputs());
  check(input_port, inputs);

  // The realization's own dynamics and what it reads of x_p: x_c' = A_c x_c + B_x x_p + B_y y.
  // The products of a gain and a signal map are low-rank terms P Q, the loop's sparse part S.
  a.Add(n_p, n_p, r.A.sparse);
  if (state_port != nullptr) a.Add(n_p, 0, state_port->B);
  std::vector<std::pair<SparseMatrix, SparseMatrix>> terms;
  terms.emplace_back(synthesis::Embed(r.A.left, size, r.A.rank(), n_p, 0),
                     synthesis::Embed(r.A.right, r.A.rank(), size, 0, n_p));
  if (measurement_port != nullptr) {
    terms.emplace_back(synthesis::Embed(measurement_port->B, size, cascade.outputs(), n_p, 0),
                       synthesis::Embed(cascade.C, cascade.outputs(), size, 0, 0));
  }
  // A term is folded into S when it at most doubles S's entries.
  const auto close = [&terms](const SparseMatrix& sparse) {
    numerics::SparsePlusLowRank closed(sparse);
    const auto limit = static_cast<double>(sparse.nonZeros());
    for (const auto& [p, q] : terms) closed.Add(p, q, limit);
    return closed;
  };
  for (const auto& block : r.blocks) loop.blocks.push_back({block.name, n_p + block.offset, block.size});
  loop.has_observer = n_c > 0;

  if (r.output == ControllerRealization::Output::kControl) {
    // Checked, not assumed: a realization may come from a file (storage/stored_design.h).
    if (input_port != nullptr) {
      throw DesignError(fmt::format("the {} reads the input it produces: not a controller's realization", r.law));
    }
    if (r.outputs() != inputs) {
      throw DesignError(fmt::format("the {} puts out {} signals; the cascade has {} inputs", r.law, r.outputs(),
                                    inputs));
    }
    // u = K_x x_p + D_y C x_p + C_c x_c + d, fed into the cascade through B.
    SparseMatrix law_on_cascade(inputs, n_p);
    if (state_port != nullptr) law_on_cascade = state_port->D;
    if (measurement_port != nullptr) law_on_cascade = SparseMatrix(law_on_cascade + measurement_port->D * cascade.C);
    BlockBuilder u(inputs, size);
    u.Add(0, 0, law_on_cascade);
    u.Add(0, n_p, r.C);
    loop.U = u.Build();
    terms.emplace_back(synthesis::Embed(cascade.B, size, inputs, 0, 0), loop.U);
    loop.A = close(a.Build());
    loop.B_ex = b_ex.Build();
    return loop;
  }

  // An observer: the plant's input is d(t) alone; the observer reads it too; e = w − ŵ.
  if (r.outputs() != n) {
    throw DesignError(fmt::format("the {} estimates {} states; the plant has {}", r.law, r.outputs(), n));
  }
  loop.Block("w_hat");  // the run records the estimate from it: a realization without it is refused now
  if (input_port != nullptr) b_ex.Add(n_p, 0, input_port->B);
  loop.A = close(a.Build());
  loop.B_ex = b_ex.Build();
  loop.U = SparseMatrix(inputs, size);
  BlockBuilder error(n, size);
  for (Eigen::Index i = 0; i < n; ++i) error.Add(i, i, Eigen::MatrixXd::Identity(1, 1));
  error.Add(0, n_p, r.C, -1.0);
  loop.error_map = error.Build();
  return loop;
}

}  // namespace pdeode::simulation
