#include "pdeode/simulation/regulation_loop.h"

#include "pdeode/core/error.h"

namespace pdeode::simulation {

ClosedLoop WithRegulation(ClosedLoop loop, const synthesis::Regulation& regulation, const SparseMatrix& pde_output,
                          const SparseMatrix& undriven_inputs) {
  using synthesis::BlockBuilder;
  const Eigen::Index size = loop.A.rows();
  const Eigen::Index n = regulation.plant_states;
  const Eigen::Index k = regulation.model.states();
  const Eigen::Index m = loop.B_ex.cols();
  const Eigen::Index p_r = regulation.references();
  const Eigen::Index n_d = regulation.disturbances();
  const Eigen::Index n_z = regulation.pde_disturbances;
  const StateBlock& z = loop.Block("z");
  PDEODE_DEMAND(loop.plant_states == n + k && pde_output.cols() == z.size);
  // The PDE's own states lead its block (a Remark 3.8 filter's follow them).
  PDEODE_DEMAND(undriven_inputs.cols() == n_z && (n_z == 0 || undriven_inputs.rows() <= z.size));

  RegulationLoop reg;
  reg.frequencies = regulation.model.frequencies;
  reg.plant_states = n;
  reg.internal_model = {"internal_model", n, k};
  reg.measurements = regulation.measurements;
  reg.input_disturbances = m;
  reg.references = p_r;
  reg.disturbances = n_d;
  reg.pde_disturbances = n_z;
  const Eigen::Index n_q = m + p_r + n_d + n_z;

  // ẋ = A x + B_ex q: d_u as before, −G2 r into η' = G1 η + G2 (y_reg − r), Bd d_p into ẇ.
  BlockBuilder b_ex(size, n_q);
  b_ex.Add(0, 0, loop.B_ex);
  b_ex.Add(n, m, regulation.model.G2, -1.0);
  b_ex.Add(0, m + p_r, regulation.Bd);
  if (n_z > 0) b_ex.Add(z.offset, m + p_r + n_d, undriven_inputs);
  loop.B_ex = b_ex.Build();
  // The input and the measured output hold no r or d_p.
  BlockBuilder u_ex(loop.U_ex.rows(), n_q), y_ex(loop.Y_ex.rows(), n_q);
  u_ex.Add(0, 0, loop.U_ex);
  y_ex.Add(0, 0, loop.Y_ex);
  loop.U_ex = u_ex.Build();
  loop.Y_ex = y_ex.Build();

  // e = G_r w + H_r C_h z − r.
  BlockBuilder error(p_r, size), error_ex(p_r, n_q);
  error.Add(0, 0, regulation.G_r);
  error.Add(0, z.offset, SparseMatrix(synthesis::ToSparse(regulation.H_r) * pde_output));
  error_ex.Add(0, m, Eigen::MatrixXd(-Eigen::MatrixXd::Identity(p_r, p_r)));
  reg.error = error.Build();
  reg.error_ex = error_ex.Build();
  loop.blocks.push_back(reg.internal_model);
  loop.regulation = std::move(reg);
  return loop;
}

}  // namespace pdeode::simulation
