#pragma once
/// @file
/// The structure of a discretized closed loop, read off its sparse matrix: a few large blocks
/// that do not touch each other (a PDE's grid, the controller's copy of it) and a small set of
/// states that couple them (the ODE plant, an observer's ODE part, the internal model).
///
/// The states are joined along two-way links (s_ij ≠ 0 and s_ji ≠ 0, as a grid's neighbours are),
/// except the hubs, states with more than `hub_degree` neighbours (an ODE state that reads a
/// whole output segment); the groups of at least `min_block` states are the large blocks (two
/// that a one-way link connects are merged), and the hubs and all smaller groups form the
/// coupling set Σ: an ODE state linked one way only (it reads a segment, or the PDE reads it)
/// stays out of the blocks. With Σ's rows and columns set aside, S is block diagonal over the
/// large blocks (numerics/block_shifted_solver.h).

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <optional>
#include <vector>

namespace pdeode::numerics {

struct BlockPartitionLimits {
  Eigen::Index hub_degree{32};   ///< more neighbours make a state a hub
  Eigen::Index min_block{256};   ///< a smaller component joins the coupling set
  Eigen::Index max_coupling{256};  ///< a larger coupling set: no useful structure
  /// The block solver's dense parts of Z (numerics/block_shifted_solver.h) at most this large.
  double max_woodbury_bytes{512.0 * 1024 * 1024};
};

struct BlockPartition {
  std::vector<std::vector<Eigen::Index>> blocks;  ///< the large blocks' states, each ascending
  std::vector<Eigen::Index> coupling;             ///< Σ, ascending
};

/// The partition of S's states, or nothing when S has no large block or Σ would exceed
/// `max_coupling` states.
std::optional<BlockPartition> PartitionLoop(const Eigen::SparseMatrix<double>& s,
                                            const BlockPartitionLimits& limits = {});

/// d > 0 with diag(d) S symmetric (d_i s_ij = d_j s_ji for every entry, to round-off), scaled
/// so that max d = 1; nothing when S's pattern is not symmetric, some s_ij s_ji ≤ 0, or the
/// ratios disagree around a cycle. A lumped-mass diffusion operator W⁻¹K has d = W's diagonal
/// (up to scale): then (α I + β S) x = b is the symmetric system (α D + β D S) x = D b.
std::optional<Eigen::VectorXd> DiagonalSymmetrizer(const Eigen::SparseMatrix<double>& s);

}  // namespace pdeode::numerics
