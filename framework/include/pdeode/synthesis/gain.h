#pragma once
/// @file
/// The finite-dimensional gain of a design, chosen as its `design.controller` /
/// `design.observer` section asks (placed poles, LQR weights, or given), shared by the
/// Sylvester designs (on (E1, ΠB1 + J1)) and the backstepping designs (on (E1, F1)).

#include <Eigen/Dense>

#include <string>

#include "pdeode/pde/operator.h"
#include "pdeode/scenario/scenario.h"

namespace pdeode::synthesis {

/// K with σ(a + b K) as `section` asks, or (observer = true, b = c) L with σ(a + L c).
/// `method` receives a description ("poles (KNV)", "lqr", "explicit"), `condition` the
/// eigenvector condition number of a placement (0 otherwise), `riccati` (optional) the CARE
/// solution X of an LQR gain (of the dual pair (aᵀ, cᵀ) for an observer; empty otherwise).
/// @throws InputError at the section's key for a wrong pole count or weight / gain size.
Eigen::MatrixXd ChooseGain(const GainSection& section, const Eigen::MatrixXd& a,
                           const Eigen::MatrixXd& b, bool observer, std::string* method,
                           double* condition, Eigen::MatrixXd* riccati = nullptr);

/// The eigenvalues of a dense matrix (empty for an empty one).
Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXd& m);

/// @throws DesignError naming `what` and the offending eigenvalue unless all have Re < 0.
void DemandHurwitz(const Eigen::VectorXcd& eigenvalues, const std::string& what);

/// "1.5" or "-0.2+0.96i" (`digits` significant digits).
std::string FormatComplex(Complex z, int digits = 6);
/// "{a, b, c}".
std::string FormatList(const Eigen::VectorXcd& values, int digits = 6);
/// "[a, b; c, d]" (rows separated by ';'), "[]" for an empty matrix.
std::string FormatMatrix(const Eigen::MatrixXd& m, int digits = 6);

}  // namespace pdeode::synthesis
