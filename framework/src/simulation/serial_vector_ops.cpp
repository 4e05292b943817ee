#include "serial_vector_ops.h"

#include <Eigen/Core>

#include <cmath>

namespace pdeode::simulation::detail {

namespace {

using Map = Eigen::Map<Eigen::ArrayXd>;

Map Of(N_Vector v) { return {NV_DATA_S(v), static_cast<Eigen::Index>(NV_LENGTH_S(v))}; }

void LinearSum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) { Of(z) = a * Of(x) + b * Of(y); }
void Const(sunrealtype c, N_Vector z) { Of(z).setConstant(c); }
void Prod(N_Vector x, N_Vector y, N_Vector z) { Of(z) = Of(x) * Of(y); }
void Div(N_Vector x, N_Vector y, N_Vector z) { Of(z) = Of(x) / Of(y); }
void Scale(sunrealtype c, N_Vector x, N_Vector z) { Of(z) = c * Of(x); }
void Abs(N_Vector x, N_Vector z) { Of(z) = Of(x).abs(); }
void Inv(N_Vector x, N_Vector z) { Of(z) = Of(x).inverse(); }
void AddConst(N_Vector x, sunrealtype b, N_Vector z) { Of(z) = Of(x) + b; }
sunrealtype DotProd(N_Vector x, N_Vector y) { return (Of(x) * Of(y)).sum(); }
sunrealtype MaxNorm(N_Vector x) { return NV_LENGTH_S(x) == 0 ? 0.0 : Of(x).abs().maxCoeff(); }
sunrealtype WSqrSum(N_Vector x, N_Vector w) { return (Of(x) * Of(w)).square().sum(); }
sunrealtype WSqrSumMask(N_Vector x, N_Vector w, N_Vector id) {
  return ((Of(id) > 0.0).select(Of(x) * Of(w), 0.0)).square().sum();
}
sunrealtype WrmsNorm(N_Vector x, N_Vector w) {
  return std::sqrt(WSqrSum(x, w) / static_cast<sunrealtype>(NV_LENGTH_S(x)));
}
sunrealtype WrmsNormMask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(WSqrSumMask(x, w, id) / static_cast<sunrealtype>(NV_LENGTH_S(x)));
}
sunrealtype Min(N_Vector x) { return Of(x).minCoeff(); }
sunrealtype WL2Norm(N_Vector x, N_Vector w) { return std::sqrt(WSqrSum(x, w)); }
sunrealtype L1Norm(N_Vector x) { return Of(x).abs().sum(); }
void Compare(sunrealtype c, N_Vector x, N_Vector z) { Of(z) = (Of(x).abs() >= c).cast<double>(); }

/// z = Σ c_j X_j (X_0 may be z itself).
int LinearCombination(int count, sunrealtype* c, N_Vector* x, N_Vector z) {
  if (count < 1) return -1;
  Map out = Of(z);
  if (x[0] == z) {
    if (c[0] != 1.0) out *= c[0];
  } else {
    out = c[0] * Of(x[0]);
  }
  for (int j = 1; j < count; ++j) out += c[j] * Of(x[j]);
  return 0;
}

/// Z_j = a_j x + Y_j.
int ScaleAddMulti(int count, sunrealtype* a, N_Vector x, N_Vector* y, N_Vector* z) {
  if (count < 1) return -1;
  for (int j = 0; j < count; ++j) Of(z[j]) = a[j] * Of(x) + Of(y[j]);
  return 0;
}

}  // namespace

void UseEigenKernels(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = LinearSum;
  ops->nvconst = Const;
  ops->nvprod = Prod;
  ops->nvdiv = Div;
  ops->nvscale = Scale;
  ops->nvabs = Abs;
  ops->nvinv = Inv;
  ops->nvaddconst = AddConst;
  ops->nvdotprod = DotProd;
  ops->nvmaxnorm = MaxNorm;
  ops->nvwrmsnorm = WrmsNorm;
  ops->nvwrmsnormmask = WrmsNormMask;
  ops->nvmin = Min;
  ops->nvwl2norm = WL2Norm;
  ops->nvl1norm = L1Norm;
  ops->nvcompare = Compare;
  ops->nvlinearcombination = LinearCombination;
  ops->nvscaleaddmulti = ScaleAddMulti;
  ops->nvdotprodlocal = DotProd;
  ops->nvmaxnormlocal = MaxNorm;
  ops->nvminlocal = Min;
  ops->nvl1normlocal = L1Norm;
  ops->nvwsqrsumlocal = WSqrSum;
  ops->nvwsqrsummasklocal = WSqrSumMask;
}

}  // namespace pdeode::simulation::detail
