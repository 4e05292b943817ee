#include "pdeode/synthesis/discrete_cascade.h"

#include "pdeode/core/error.h"

namespace pdeode::synthesis {

void BlockBuilder::Add(Eigen::Index row, Eigen::Index col, const SparseMatrix& block, double scale) {
  for (int k = 0; k < block.outerSize(); ++k) {
    for (SparseMatrix::InnerIterator it(block, k); it; ++it) {
      entries_.emplace_back(row + it.row(), col + it.col(), scale * it.value());
    }
  }
}

void BlockBuilder::Add(Eigen::Index row, Eigen::Index col, const Eigen::MatrixXd& block, double scale) {
  for (Eigen::Index j = 0; j < block.cols(); ++j) {
    for (Eigen::Index i = 0; i < block.rows(); ++i) {
      if (block(i, j) != 0.0) entries_.emplace_back(row + i, col + j, scale * block(i, j));
    }
  }
}

SparseMatrix BlockBuilder::Build() const {
  SparseMatrix matrix(rows_, cols_);
  matrix.setFromTriplets(entries_.begin(), entries_.end());
  matrix.prune(0.0);
  matrix.makeCompressed();
  return matrix;
}

SparseMatrix ToSparse(const Eigen::MatrixXd& dense) {
  BlockBuilder builder(dense.rows(), dense.cols());
  builder.Add(0, 0, dense);
  return builder.Build();
}

SparseMatrix Embed(const SparseMatrix& block, Eigen::Index rows, Eigen::Index cols, Eigen::Index row,
                   Eigen::Index col) {
  BlockBuilder builder(rows, cols);
  builder.Add(row, col, block);
  return builder.Build();
}

DiscreteCascade BuildDiscreteCascade(const PlantMatrices& plant, const DiscreteSystem& pde, Role role) {
  if (pde.D.nonZeros() > 0) {
    throw DesignError("the PDE has a direct feedthrough D != 0 from input to output; closing the "
                      "loop through it would be an algebraic loop, which is not supported");
  }
  const Eigen::Index n = plant.states();
  const Eigen::Index big_n = pde.A.rows();
  DiscreteCascade cascade;
  cascade.role = role;
  cascade.plant_states = n;
  cascade.pde_states = big_n;
  const Eigen::Index size = n + big_n;
  const SparseMatrix f = ToSparse(plant.F), g = ToSparse(plant.G), h = ToSparse(plant.H), j = ToSparse(plant.J);
  if (role == Role::kActuator) {
    const Eigen::Index m = pde.B.cols();
    const Eigen::Index p = plant.G.rows();
    BlockBuilder a(size, size), b(size, m), c(p, size);
    a.Add(0, 0, plant.E);
    a.Add(0, n, SparseMatrix(f * pde.C));
    a.Add(n, n, pde.A);
    b.Add(0, 0, j);
    b.Add(n, 0, pde.B);
    c.Add(0, 0, g);
    c.Add(0, n, SparseMatrix(h * pde.C));
    cascade.A = a.Build();
    cascade.B = b.Build();
    cascade.C = c.Build();
  } else {
    const Eigen::Index mu = plant.F.cols();
    const Eigen::Index q = pde.C.rows();
    BlockBuilder a(size, size), b(size, mu), c(q, size);
    a.Add(0, 0, plant.E);
    a.Add(n, 0, SparseMatrix(pde.B * g));
    a.Add(n, n, pde.A);
    b.Add(0, 0, f);
    b.Add(n, 0, SparseMatrix(pde.B * h));
    c.Add(0, 0, j);
    c.Add(0, n, pde.C);
    cascade.A = a.Build();
    cascade.B = b.Build();
    cascade.C = c.Build();
    cascade.pde_input = Embed(g, g.rows(), size, 0, 0);
    cascade.pde_input_ex = h;
  }
  return cascade;
}

}  // namespace pdeode::synthesis
