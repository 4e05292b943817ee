#pragma once
/// @file
/// Ordered Schur forms and real invariant subspaces: the spectral workhorse behind
/// SplitSpectrum (paper eq. act:Edecom) and the Hamiltonian CARE solver.
///
/// Method (why it is this simple): Eigen has no trsen. Instead of swapping 1×1/2×2 blocks of a
/// real Schur form (LAPACK dlaexc), we use the *complex* Schur form M = U T U*, where every
/// diagonal block is 1×1, and reorder it by complex Givens swaps of adjacent diagonal entries.
/// For an eigenvalue set closed under conjugation the leading invariant subspace span(V) is
/// real; a real orthonormal basis is the range of [Re V, Im V]. Since V V* is then the real
/// orthogonal projector P onto that subspace, [Re V, Im V][Re V, Im V]ᵀ = P: its singular values
/// are exactly 1 (k times) and 0, so extracting the basis is perfectly conditioned.

#include <Eigen/Dense>

#include <complex>
#include <functional>

namespace pdeode::numerics {

/// Which eigenvalues to move to the top-left of the Schur form.
using EigenvalueSelector = std::function<bool(std::complex<double>)>;

/// Result of OrderedComplexSchur: M = u · t · u*, t upper triangular, selected eigenvalues first.
struct OrderedSchur {
  Eigen::MatrixXcd t;        ///< n × n upper triangular
  Eigen::MatrixXcd u;        ///< n × n unitary
  Eigen::Index selected{0};  ///< number of selected eigenvalues (they are t(0..selected-1))
};

/// Complex Schur form of M (n × n, real or complex) reordered so that the eigenvalues for which
/// `select` is true occupy the leading `selected` diagonal positions (stable bubble order).
/// @throws pdeode::InputError if M is not square or not finite.
/// @throws pdeode::DesignError if the Schur iteration does not converge.
OrderedSchur OrderedComplexSchur(const Eigen::Ref<const Eigen::MatrixXcd>& m,
                                 const EigenvalueSelector& select);

/// Swaps the adjacent diagonal entries k, k+1 of the upper triangular t by a unitary Givens
/// rotation G: t ← G* t G, u ← u G (so u t u* is unchanged). Exposed for pole placement.
void SwapAdjacentSchurEntries(Eigen::MatrixXcd& t, Eigen::MatrixXcd& u, Eigen::Index k);

/// Real invariant subspace of a real matrix for a conjugation-closed eigenvalue selection.
struct RealInvariantSubspace {
  Eigen::MatrixXd basis;            ///< n × k, orthonormal columns, M·basis = basis·(basisᵀ M basis)
  Eigen::MatrixXd complement;       ///< n × (n−k), orthonormal basis of basis⊥
  Eigen::VectorXcd selected_eigenvalues;  ///< k eigenvalues (Schur order)
  Eigen::VectorXcd other_eigenvalues;     ///< n − k eigenvalues (Schur order)
  double realness_defect{0.0};  ///< (k+1)-th singular value of [Re V, Im V]; 0 in exact arithmetic
};

/// Computes RealInvariantSubspace for M (n × n real) and the eigenvalues selected by `select`.
/// @throws pdeode::InputError if M is not square or not finite.
/// @throws pdeode::DesignError if the selection is not closed under complex conjugation
///         (the selected subspace is then not real), or the Schur iteration fails.
RealInvariantSubspace ComputeRealInvariantSubspace(const Eigen::Ref<const Eigen::MatrixXd>& m,
                                                   const EigenvalueSelector& select);

}  // namespace pdeode::numerics
