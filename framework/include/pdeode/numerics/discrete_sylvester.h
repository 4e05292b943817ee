#pragma once
/// @file
/// Π on the discretised PDE state (a step of synthesis/sylvester_design.cpp): the Sylvester equations of Theorems 3.4
/// and 4.2 with the PDE replaced by its sparse discretisation, solved by Bartels–Stewart on the
/// small side. Cost: one sparse LU of an N × N shifted matrix per distinct eigenvalue of E1
/// (conjugate eigenvalues share one), plus O(n1² N) dense work; never a dense N × N solve.

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace pdeode::numerics {

/// Result of SolveDiscreteSylvesterActuator / SolveDiscreteSylvesterSensor.
struct DiscreteSylvesterSolution {
  Eigen::MatrixXd pi;              ///< n1 × N (actuator) or N × n1 (sensor)
  double relative_residual{0.0};   ///< ‖residual‖_F / ‖F1 C_h‖_F (resp. ‖B_h G1‖_F)
  double imaginary_part{0.0};      ///< ‖Im‖_F of the complex computation (discarded)
  int factorizations{0};           ///< sparse LU factorizations performed
};

/// Solves  E1 Π = Π A_h + F1 C_h  (eq. act:sylth, discretised) for Π (n1 × N).
/// With the complex Schur form E1 = U T U* and Y = U* Π, row i of T Y = Y A_h + U* F1 C_h is
///     y_i (t_ii I − A_h) = r_i − Σ_{j>i} t_ij y_j,
/// solved bottom-up by one sparse LU of (t_ii I − A_h)ᵀ per eigenvalue; Π = Re(U Y).
/// @param e1 n1 × n1; @param a_h N × N sparse; @param f1 n1 × q; @param c_h q × N sparse.
/// @throws pdeode::InputError on inconsistent sizes or non-finite input.
/// @throws pdeode::DesignError if some t_ii I − A_h is singular (σ(E1) ∩ σ(A_h) ≠ ∅).
DiscreteSylvesterSolution SolveDiscreteSylvesterActuator(
    const Eigen::Ref<const Eigen::MatrixXd>& e1, const Eigen::SparseMatrix<double>& a_h,
    const Eigen::Ref<const Eigen::MatrixXd>& f1, const Eigen::SparseMatrix<double>& c_h);

/// Solves  Π E1 = A_h Π + B_h G1  (eq. sen:sylth, discretised) for Π (N × n1).
/// With E1 = U T U* and Z = Π U, column k of Z T = A_h Z + B_h G1 U is
///     (t_kk I − A_h) z_k = r_k − Σ_{j<k} t_jk z_j,
/// solved left to right by one sparse LU of (t_kk I − A_h) per eigenvalue; Π = Re(Z U*).
/// @param e1 n1 × n1; @param a_h N × N sparse; @param b_h N × q sparse; @param g1 q × n1.
/// @throws as SolveDiscreteSylvesterActuator.
DiscreteSylvesterSolution SolveDiscreteSylvesterSensor(const Eigen::Ref<const Eigen::MatrixXd>& e1,
                                                       const Eigen::SparseMatrix<double>& a_h,
                                                       const Eigen::SparseMatrix<double>& b_h,
                                                       const Eigen::Ref<const Eigen::MatrixXd>& g1);

}  // namespace pdeode::numerics
