#pragma once
/// @file
/// The open cascade on the PDE's grid, one sparse system with state x = [w; z_h]:
///   actuator  ẇ = E w + F C_h z + J u,  ż = A_h z + B_h u,            y = G w + H C_h z
///   sensor    ẇ = E w + F u,            ż = A_h z + B_h (G w + H u),  y = C_h z + J w
/// (u is the PDE's input for an actuator, the plant's own input for a sensor). Controllers and
/// observers are realized against it, and the closed loop is its interconnection with one
/// realization (simulation/interconnection.h). Every block is sparse or has O(n + N) entries.

#include <Eigen/SparseCore>

#include <string>
#include <vector>

#include "pdeode/pde/operator.h"
#include "pdeode/synthesis/problem.h"

namespace pdeode::synthesis {

/// A named range of a state vector.
struct StateBlock {
  std::string name;  ///< "w", "z", "controller_w", "controller_z", "w_hat", "z_hat"
  Eigen::Index offset{0};
  Eigen::Index size{0};
};

struct DiscreteCascade {
  Role role{Role::kActuator};
  SparseMatrix A;  ///< (n + N) × (n + N)
  SparseMatrix B;  ///< (n + N) × inputs
  SparseMatrix C;  ///< p × (n + N); no feedthrough (D_h = 0 is required)
  Eigen::Index plant_states{0};  ///< n
  Eigen::Index pde_states{0};    ///< N
  /// Sensor: the PDE's boundary input Ḡ w + H u as pde_input · x + pde_input_ex · u, u the
  /// cascade's input (the profiles' value at a Dirichlet input node). Empty for an actuator,
  /// whose PDE input is the cascade's input itself.
  SparseMatrix pde_input, pde_input_ex;
  Eigen::Index states() const { return A.rows(); }
  Eigen::Index inputs() const { return B.cols(); }
  Eigen::Index outputs() const { return C.rows(); }
};

/// @throws DesignError when the PDE has a direct feedthrough D_h ≠ 0 (an algebraic loop).
DiscreteCascade BuildDiscreteCascade(const PlantMatrices& plant, const DiscreteSystem& pde, Role role);

/// Sparse helpers shared by the realizations and the interconnection.
SparseMatrix ToSparse(const Eigen::MatrixXd& dense);
/// The rows × cols matrix with `block` at (row, col).
SparseMatrix Embed(const SparseMatrix& block, Eigen::Index rows, Eigen::Index cols, Eigen::Index row,
                   Eigen::Index col);

/// Collects triplets of a block matrix; duplicates are summed, exact zeros dropped.
class BlockBuilder {
 public:
  BlockBuilder(Eigen::Index rows, Eigen::Index cols) : rows_(rows), cols_(cols) {}
  void Add(Eigen::Index row, Eigen::Index col, const SparseMatrix& block, double scale = 1.0);
  void Add(Eigen::Index row, Eigen::Index col, const Eigen::MatrixXd& block, double scale = 1.0);
  SparseMatrix Build() const;

 private:
  Eigen::Index rows_, cols_;
  std::vector<Eigen::Triplet<double>> entries_;
};

}  // namespace pdeode::synthesis
