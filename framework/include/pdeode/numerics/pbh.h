#pragma once
/// @file
/// Popov–Belevitch–Hautus margins: the solvability margins of Propositions pr:act:stabcon and
/// pr:sen:detcon (a step of synthesis/sylvester_design.cpp). For the actuator design the pair is (E1, ΠB1 + J1) (Remark 3.10),
/// for the sensor design (C1Π + J1, E1) (Remark 4.8).

#include <Eigen/Dense>

namespace pdeode::numerics {

/// Result of PbhMargins / PbhObserverMargins.
struct PbhMarginResult {
  Eigen::VectorXcd eigenvalues;   ///< σ(E), one entry per eigenvalue (with multiplicity)
  Eigen::VectorXd margins;        ///< the smallest singular value at each eigenvalue
  double scale{1.0};              ///< max(1, ‖[E, B]‖_F) (resp. ‖[E; C]‖_F), for relative use
  double min_margin{0.0};         ///< min of margins (+inf when E is empty)
  Eigen::Index weakest{-1};       ///< index of the eigenvalue with the smallest margin
};

/// For each λ ∈ σ(E): σ_min([λI − E, B]) (complex n × (n+m) matrix). Zero iff λ is an
/// uncontrollable eigenvalue of (E, B); for b = ΠB1 + J1 this is assumption
/// as:act:stabnotcas, v^T F1 G(λ) + v^T J1 ≠ 0, in quantitative form.
/// @throws pdeode::InputError on inconsistent sizes or non-finite input.
PbhMarginResult PbhMargins(const Eigen::Ref<const Eigen::MatrixXd>& e,
                           const Eigen::Ref<const Eigen::MatrixXd>& b);

/// The dual: for each λ ∈ σ(E): σ_min([λI − E; C]) ((n+p) × n). Zero iff λ is an unobservable
/// eigenvalue of (C, E); for C = C1Π + J1 this is assumption as:sen:detnotcas
/// quantitatively.
/// @throws pdeode::InputError on inconsistent sizes or non-finite input.
PbhMarginResult PbhObserverMargins(const Eigen::Ref<const Eigen::MatrixXd>& e,
                                   const Eigen::Ref<const Eigen::MatrixXd>& c);

}  // namespace pdeode::numerics
