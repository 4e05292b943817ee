#include "pdeode/numerics/block_partition.h"

#include <algorithm>
#include <cmath>

#include "pdeode/core/error.h"

namespace pdeode::numerics {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

/// The pattern of S + Sᵀ with the value 2 where both s_ij and s_ji are stored, 1 where one is.
SparseMatrix SymmetricPattern(const SparseMatrix& s) {
  SparseMatrix ones = s;
  ones.makeCompressed();
  std::fill(ones.valuePtr(), ones.valuePtr() + ones.nonZeros(), 1.0);
  SparseMatrix pattern = ones + SparseMatrix(ones.transpose());
  pattern.makeCompressed();
  return pattern;
}

/// Disjoint sets of states (union by size, path halving).
class DisjointSets {
 public:
  explicit DisjointSets(Eigen::Index n) : parent_(static_cast<std::size_t>(n)), size_(static_cast<std::size_t>(n), 1) {
    for (std::size_t v = 0; v < parent_.size(); ++v) parent_[v] = static_cast<Eigen::Index>(v);
  }
  Eigen::Index Find(Eigen::Index v) {
    while (parent_[static_cast<std::size_t>(v)] != v) {
      auto& up = parent_[static_cast<std::size_t>(v)];
      up = parent_[static_cast<std::size_t>(up)];
      v = up;
    }
    return v;
  }
  void Join(Eigen::Index a, Eigen::Index b) {
    a = Find(a), b = Find(b);
    if (a == b) return;
    if (size_[static_cast<std::size_t>(a)] < size_[static_cast<std::size_t>(b)]) std::swap(a, b);
    parent_[static_cast<std::size_t>(b)] = a;
    size_[static_cast<std::size_t>(a)] += size_[static_cast<std::size_t>(b)];
  }
  Eigen::Index Size(Eigen::Index v) { return size_[static_cast<std::size_t>(Find(v))]; }

 private:
  std::vector<Eigen::Index> parent_, size_;
};

}  // namespace

std::optional<BlockPartition> PartitionLoop(const SparseMatrix& s, const BlockPartitionLimits& limits) {
  PDEODE_DEMAND(s.rows() == s.cols());
  const Eigen::Index n = s.rows();
  const SparseMatrix pattern = SymmetricPattern(s);
  const auto* outer = pattern.outerIndexPtr();
  const auto* inner = pattern.innerIndexPtr();
  const double* both = pattern.valuePtr();
  std::vector<char> hub(static_cast<std::size_t>(n), 0);
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::Index degree = 0;
    for (auto k = outer[j]; k < outer[j + 1]; ++k) degree += inner[k] != j ? 1 : 0;
    hub[static_cast<std::size_t>(j)] = degree > limits.hub_degree ? 1 : 0;
  }
  const auto joinable = [&](Eigen::Index v) { return hub[static_cast<std::size_t>(v)] == 0; };
  // Grid-like blocks are held together by two-way links (s_ij and s_ji); an ODE state that only
  // reads a segment, or is only read, hangs on one-way links and stays out of them.
  DisjointSets sets(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    if (!joinable(j)) continue;
    for (auto k = outer[j]; k < outer[j + 1]; ++k) {
      if (both[k] > 1.5 && joinable(inner[k])) sets.Join(inner[k], j);
    }
  }
  // A one-way link between two large blocks joins them: the blocks must not touch.
  std::vector<char> large(static_cast<std::size_t>(n), 0);
  for (Eigen::Index v = 0; v < n; ++v) large[static_cast<std::size_t>(v)] = joinable(v) && sets.Size(v) >= limits.min_block;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (large[static_cast<std::size_t>(j)] == 0) continue;
    for (auto k = outer[j]; k < outer[j + 1]; ++k) {
      if (large[static_cast<std::size_t>(inner[k])] != 0) sets.Join(inner[k], j);
    }
  }
  BlockPartition partition;
  std::vector<Eigen::Index> block_of_root(static_cast<std::size_t>(n), -1);
  for (Eigen::Index v = 0; v < n; ++v) {
    if (large[static_cast<std::size_t>(v)] == 0) {
      partition.coupling.push_back(v);
      continue;
    }
    auto& block = block_of_root[static_cast<std::size_t>(sets.Find(v))];
    if (block < 0) {
      block = static_cast<Eigen::Index>(partition.blocks.size());
      partition.blocks.emplace_back();
    }
    partition.blocks[static_cast<std::size_t>(block)].push_back(v);  // ascending: v ascends
  }
  if (partition.blocks.empty() || static_cast<Eigen::Index>(partition.coupling.size()) > limits.max_coupling) {
    return std::nullopt;
  }
  return partition;
}

std::optional<Eigen::VectorXd> DiagonalSymmetrizer(const SparseMatrix& s) {
  PDEODE_DEMAND(s.rows() == s.cols());
  const Eigen::Index n = s.rows();
  SparseMatrix a = s.pruned();  // explicit zeros (a stored diagonal) are no entries
  a.makeCompressed();
  SparseMatrix t = a.transpose();
  t.makeCompressed();
  if (a.nonZeros() != t.nonZeros() ||
      !std::equal(a.outerIndexPtr(), a.outerIndexPtr() + n + 1, t.outerIndexPtr()) ||
      !std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), t.innerIndexPtr())) {
    return std::nullopt;
  }
  // Same pattern: entry k of column i is a(j, i) in a and a(i, j) in t. d_j a_ji = d_i a_ij.
  const auto* outer = a.outerIndexPtr();
  const auto* inner = a.innerIndexPtr();
  const double* lower = a.valuePtr();  // a_ji
  const double* upper = t.valuePtr();  // a_ij
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::Index> queue;
  for (Eigen::Index start = 0; start < n; ++start) {
    if (d(start) > 0) continue;
    d(start) = 1.0;
    queue.assign(1, start);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const Eigen::Index i = queue[head];
      for (auto k = outer[i]; k < outer[i + 1]; ++k) {
        const Eigen::Index j = inner[k];
        if (j == i) continue;
        if (!(lower[k] * upper[k] > 0)) return std::nullopt;
        if (d(j) > 0) continue;
        d(j) = d(i) * upper[k] / lower[k];
        queue.push_back(j);
      }
    }
  }
  if (!d.allFinite()) return std::nullopt;
  // Every entry, the cycles' too: the ratios accumulate round-off along the search's paths.
  for (Eigen::Index i = 0; i < n; ++i) {
    for (auto k = outer[i]; k < outer[i + 1]; ++k) {
      const Eigen::Index j = inner[k];
      const double left = d(j) * lower[k], right = d(i) * upper[k];
      if (std::abs(left - right) > 1e-10 * std::max(std::abs(left), std::abs(right))) return std::nullopt;
    }
  }
  return Eigen::VectorXd(d / d.maxCoeff());
}

}  // namespace pdeode::numerics
