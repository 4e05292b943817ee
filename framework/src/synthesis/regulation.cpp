#include "pdeode/synthesis/regulation.h"

#include <fmt/format.h>

#include <cmath>

namespace pdeode::synthesis {

InternalModel BuildInternalModel(const std::vector<double>& frequencies, Eigen::Index outputs) {
  InternalModel model;
  model.frequencies = frequencies;
  model.outputs = outputs;
  Eigen::Index size = 0;
  for (const double omega : frequencies) size += (omega == 0.0 ? 1 : 2) * outputs;
  model.G1 = Eigen::MatrixXd::Zero(size, size);
  model.G2 = Eigen::MatrixXd::Zero(size, outputs);
  Eigen::Index row = 0;
  for (const double omega : frequencies) {
    for (Eigen::Index j = 0; j < outputs; ++j) {
      if (omega == 0.0) {
        model.G2(row, j) = 1.0;  // S = [0], b = [1]: the integral of e_j
        row += 1;
      } else {
        // S = [[0, ω], [−ω, 0]], b = [0; 1]: (S, b) controllable for ω ≠ 0.
        model.G1(row, row + 1) = omega;
        model.G1(row + 1, row) = -omega;
        model.G2(row + 1, j) = 1.0;
        row += 2;
      }
    }
  }
  return model;
}

double Regulation::FrequencyOf(Complex lambda, double tolerance) const {
  for (const double omega : model.frequencies) {
    if (std::abs(lambda.real()) <= tolerance * std::max(1.0, omega) &&
        std::abs(std::abs(lambda.imag()) - omega) <= tolerance * std::max(1.0, omega)) {
      return omega;
    }
  }
  return -1.0;
}

Regulation BindRegulation(const RegulationSection& section, const PlantMatrices& plant, Eigen::Index pde_inputs,
                          Eigen::Index pde_outputs) {
  Regulation regulation;
  const Eigen::Index n = plant.states();
  regulation.plant_states = n;
  regulation.measurements = plant.G.rows();
  if (section.G.given() && n == 0) {
    section.G.at->Fail("regulation.output.G: there is no plant (a PDE alone); its regulated output is "
                       "H y_pde (regulation.output.H, default: the PDE's outputs)");
  }
  if (section.G.given() || section.H.given()) {
    const Eigen::Index rows = section.G.given() ? section.G.value.rows() : section.H.value.rows();
    if (section.G.given() && section.G.value.cols() != n) {
      section.G.Fail(section.at, fmt::format("regulation.output.G must be p_r x n = {} x {} (the plant has {} states), "
                                             "got {} x {}", rows, n, n, rows, section.G.value.cols()));
    }
    if (section.H.given() && (section.H.value.rows() != rows || section.H.value.cols() != pde_outputs)) {
      section.H.Fail(section.at, fmt::format("regulation.output.H must be p_r x q = {} x {} (the PDE has {} "
                                             "output(s)), got {} x {}", rows, pde_outputs, pde_outputs,
                                             section.H.value.rows(), section.H.value.cols()));
    }
    regulation.G_r = section.G.given() ? section.G.value : Eigen::MatrixXd(Eigen::MatrixXd::Zero(rows, n));
    regulation.H_r = section.H.given() ? section.H.value : Eigen::MatrixXd(Eigen::MatrixXd::Zero(rows, pde_outputs));
  } else {
    // e = y − r: the measured output follows the reference (a PDE alone: its outputs, y = C_Λ z).
    regulation.G_r = plant.G;
    regulation.H_r = plant.H;
  }
  const Eigen::Index p_r = regulation.G_r.rows();
  if (p_r > pde_inputs) {
    (section.G.given() ? *section.G.at : section.H.given() ? *section.H.at : section.at)
        .Fail(fmt::format("{} regulated outputs but the PDE has {} input(s): each regulated output needs an "
                          "input of its own (the transfer from u to e must have full row rank)",
                          p_r, pde_inputs));
  }
  if (static_cast<Eigen::Index>(section.reference.size()) > p_r) {
    section.reference_at.Fail(fmt::format("{} references for {} regulated output(s)", section.reference.size(), p_r));
  }
  if (section.Bd.given() && n == 0) {
    section.Bd.at->Fail("regulation.Bd: there is no plant (a PDE alone) for a disturbance to enter; a disturbance at "
                        "the PDE's input is simulation.disturbance");
  }
  if (section.Bd.given()) {
    const Eigen::Index n_d = static_cast<Eigen::Index>(section.disturbance.size());
    if (section.Bd.value.rows() != n || section.Bd.value.cols() != n_d) {
      section.Bd.Fail(section.at, fmt::format("regulation.Bd must be n x (number of disturbances) = {} x {}, got "
                                              "{} x {}", n, n_d, section.Bd.value.rows(), section.Bd.value.cols()));
    }
    regulation.Bd = section.Bd.value;
  } else {
    regulation.Bd = Eigen::MatrixXd::Zero(n, 0);
  }
  regulation.pde_disturbances = static_cast<Eigen::Index>(section.pde_disturbance_inputs.size());
  regulation.model = BuildInternalModel(section.frequencies, p_r);
  return regulation;
}

PlantMatrices WithInternalModel(const PlantMatrices& plant, const Regulation& regulation) {
  const InternalModel& model = regulation.model;
  const Eigen::Index n = plant.states();
  const Eigen::Index k = model.states();
  const Eigen::Index p = plant.G.rows();
  PlantMatrices augmented;
  augmented.E = Eigen::MatrixXd::Zero(n + k, n + k);
  augmented.E.topLeftCorner(n, n) = plant.E;
  augmented.E.bottomLeftCorner(k, n) = model.G2 * regulation.G_r;
  augmented.E.bottomRightCorner(k, k) = model.G1;
  augmented.F = Eigen::MatrixXd::Zero(n + k, plant.F.cols());
  augmented.F.topRows(n) = plant.F;
  augmented.F.bottomRows(k) = model.G2 * regulation.H_r;
  augmented.J = Eigen::MatrixXd::Zero(n + k, plant.J.cols());
  augmented.J.topRows(n) = plant.J;
  augmented.G = Eigen::MatrixXd::Zero(p + k, n + k);
  augmented.G.topLeftCorner(p, n) = plant.G;
  augmented.G.bottomRightCorner(k, k).setIdentity();
  augmented.H = Eigen::MatrixXd::Zero(p + k, plant.H.cols());
  augmented.H.topRows(p) = plant.H;
  augmented.initial_state = Eigen::VectorXd::Zero(n + k);
  augmented.initial_state.head(n) = plant.initial_state;
  augmented.has_J = plant.has_J;
  return augmented;
}

}  // namespace pdeode::synthesis
