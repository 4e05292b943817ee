#pragma once
/// @file
/// Internal: the serial N_Vector's kernels (z = a x + b y, weighted RMS norms, ...) replaced by
/// Eigen's. Debian 12's SUNDIALS 6.4.1 is built without optimisation: its serial kernels keep
/// every operand on the stack (N_VWSqrSumLocal_Serial: a load, two multiplies, a store and a
/// reload per element), so on Example 5.1 at N = 2·10⁴ one weighted norm of 40,006 values took
/// 0.14 ms and the norms alone were 17 % of the run. The integrators' own logic is per step, not
/// per element, and stays SUNDIALS'.

#include <nvector/nvector_serial.h>

namespace pdeode::simulation::detail {

/// Replaces the element-wise operations of `v`'s operation table (which its clones copy, so
/// call it before handing `v` to a solver) by Eigen expressions with the semantics of the
/// SUNDIALS documentation; operations not listed in the implementation stay SUNDIALS'.
void UseEigenKernels(N_Vector v);

}  // namespace pdeode::simulation::detail
