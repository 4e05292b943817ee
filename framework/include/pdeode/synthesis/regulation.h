#pragma once
/// @file
/// Output regulation (docs/regulation.md) as a cascade pdeode already solves. An exosystem with
/// frequencies ω_1 … ω_K generates the references r(t) and the disturbances; the regulated output
/// e = G_r w + H_r C_Λ z − r must tend to zero for all of them. By the internal model principle
/// (Francis & Wonham 1976; for regular linear systems Hämäläinen & Pohjolainen 2010, Paunonen 2016)
/// a stabilizing controller that contains a p_r-copy of the exosystem, driven by e, does it,
/// robustly. The copy is appended to the plant,
///     η' = G1 η + G2 e,   G1 = blockdiag_k(I ⊗ S_k), G2 = [I ⊗ b_1; I ⊗ b_2; …] (frequency by
///     frequency, within one output by output),
///     S_k = [0], b_k = [1] for ω_k = 0;   S_k = [[0, ω_k], [−ω_k, 0]], b_k = [0; 1] for ω_k > 0,
/// so the ODE the design sees is
///     x_a = [w; η],  E_a = [[E, 0], [G2 G_r, G1]],  F_a = [F; G2 H_r],  J_a = [J; 0],
///     y_a = [G w + H C_Λ z; η]  (G_a = [[G, 0], [0, I]], H_a = [H; 0]),
/// and any stabilizing design of the cascade PDE → x_a (Theorems 3.4, 3.7) regulates. The
/// exogenous signals do not enter the design: r enters η as −G2 r, a plant disturbance d as Bd d.
/// Solvability (Proposition 3.5 on E_a) is then the non-resonance condition: the cascade's
/// transfer from u to e has full row rank at every i ω_k.

#include <Eigen/Dense>

#include <vector>

#include "pdeode/scenario/scenario.h"
#include "pdeode/synthesis/problem.h"

namespace pdeode::synthesis {

/// η' = G1 η + G2 e: one block per frequency and regulated output, in the listed order.
struct InternalModel {
  std::vector<double> frequencies;
  Eigen::Index outputs{0};  ///< p_r
  Eigen::MatrixXd G1;       ///< n_η × n_η
  Eigen::MatrixXd G2;       ///< n_η × p_r
  Eigen::Index states() const { return G1.rows(); }
};
InternalModel BuildInternalModel(const std::vector<double>& frequencies, Eigen::Index outputs);

/// The regulation problem, bound against the plant's and the PDE's sizes.
struct Regulation {
  InternalModel model;
  Eigen::Index plant_states{0};  ///< n of the scenario's plant (η follows it in x_a)
  Eigen::Index measurements{0};  ///< p of the scenario's plant (y_a = [y; η])
  Eigen::MatrixXd G_r;           ///< p_r × n
  Eigen::MatrixXd H_r;           ///< p_r × q
  Eigen::MatrixXd Bd;            ///< n × n_d (plant disturbances; 0 columns when none)
  /// Disturbances at PDE inputs the controller does not drive (regulation.pde_disturbance); they
  /// enter the loop through those columns of B_h (pde/driven_inputs.h).
  Eigen::Index pde_disturbances{0};
  Eigen::Index references() const { return G_r.rows(); }
  Eigen::Index disturbances() const { return Bd.cols(); }
  /// The frequency whose internal-model block has the eigenvalue λ (±i ω_k), or a negative value.
  double FrequencyOf(Complex lambda, double tolerance) const;
};

/// @throws InputError at the offending key: an output matrix of the wrong shape, more regulated
///         outputs than the PDE has inputs, more references than regulated outputs, Bd not n × n_d.
Regulation BindRegulation(const RegulationSection& section, const PlantMatrices& plant, Eigen::Index pde_inputs,
                          Eigen::Index pde_outputs);

/// The plant with the internal model appended (the sizes above); w0 is extended by η(0) = 0.
PlantMatrices WithInternalModel(const PlantMatrices& plant, const Regulation& regulation);

}  // namespace pdeode::synthesis
