#pragma once
/// @file
/// The closed loop of a regulation problem (synthesis/regulation.h) with its exogenous signals
/// and its regulated output. The loop's exogenous vector is
///     q = [d_u; r; d_p; d_z]:  d_u the disturbance added to the control u (simulation.disturbance, m),
///                              r the references (regulation.reference, p_r),
///                              d_p the plant disturbances (regulation.disturbance, n_d),
///                              d_z the signals at PDE inputs the controller does not drive
///                              (regulation.pde_disturbance, n_z),
/// entering as ẋ = A_cl x + B_ex q (r through −G2 on the internal model's rows, d_p through Bd on
/// the plant's, d_z through B_h's undriven columns on the PDE's), and the regulated output is
/// e = E x + E_ex q = G_r w + H_r C_h z − r.

#include <Eigen/SparseCore>

#include <vector>

#include "pdeode/simulation/closed_loop.h"
#include "pdeode/synthesis/regulation.h"

namespace pdeode::simulation {

/// `loop` (closed by a design of the problem with the internal model appended) with the
/// reference and disturbance columns added to B_ex and `loop.regulation` set. `pde_output` is the
/// discrete PDE's C_h (q × N) the cascade was built from, `undriven_inputs` the columns of its B_h
/// the controller does not drive (N × n_z, the PDE's own states; empty without them).
ClosedLoop WithRegulation(ClosedLoop loop, const synthesis::Regulation& regulation, const SparseMatrix& pde_output,
                          const SparseMatrix& undriven_inputs = {});

}  // namespace pdeode::simulation
