// The Eigen kernels of the serial N_Vector (framework/src/simulation/serial_vector_ops.h) against
// SUNDIALS' own serial implementations, called directly, on the same random vectors: element-wise
// operations must agree exactly, reductions to the rounding of a different summation order.

#include <gtest/gtest.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <random>
#include <vector>

#include "framework/src/simulation/serial_vector_ops.h"

namespace pdeode::simulation::detail {
namespace {

constexpr sunindextype kLength = 1003;  // not a multiple of any SIMD width

class SerialKernels : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(SUNContext_Create(nullptr, &context_), 0);
    std::mt19937 random(7);
    std::uniform_real_distribution<double> uniform(-2.0, 2.0);
    for (auto** slot : {&x_, &y_, &w_, &id_, &ours_, &theirs_}) {
      const N_Vector v = N_VNew_Serial(kLength, context_);
      for (sunindextype i = 0; i < kLength; ++i) NV_Ith_S(v, i) = uniform(random);
      *slot = v;
    }
    for (sunindextype i = 0; i < kLength; ++i) {
      NV_Ith_S(w_, i) = std::abs(NV_Ith_S(w_, i)) + 0.1;  // weights are positive
      NV_Ith_S(id_, i) = i % 3 == 0 ? 0.0 : 1.0;
    }
    NV_Ith_S(x_, 5) = 0.0;
    UseEigenKernels(ours_);
  }
  void TearDown() override {
    for (N_Vector v : {x_, y_, w_, id_, ours_, theirs_}) N_VDestroy(v);
    SUNContext_Free(&context_);
  }
  void ExpectSame(const char* what) const {
    for (sunindextype i = 0; i < kLength; ++i) {
      ASSERT_EQ(NV_Ith_S(ours_, i), NV_Ith_S(theirs_, i)) << what << " at " << i;
    }
  }
  SUNContext context_{};
  N_Vector x_{}, y_{}, w_{}, id_{}, ours_{}, theirs_{};
};

TEST_F(SerialKernels, ElementWiseOperationsAgreeExactly) {
  const N_Vector_Ops ops = ours_->ops;
  ops->nvlinearsum(0.3, x_, -1.7, y_, ours_), N_VLinearSum_Serial(0.3, x_, -1.7, y_, theirs_), ExpectSame("linear sum");
  ops->nvconst(2.5, ours_), N_VConst_Serial(2.5, theirs_), ExpectSame("const");
  ops->nvprod(x_, y_, ours_), N_VProd_Serial(x_, y_, theirs_), ExpectSame("prod");
  ops->nvdiv(y_, w_, ours_), N_VDiv_Serial(y_, w_, theirs_), ExpectSame("div");
  ops->nvscale(-0.4, x_, ours_), N_VScale_Serial(-0.4, x_, theirs_), ExpectSame("scale");
  ops->nvabs(x_, ours_), N_VAbs_Serial(x_, theirs_), ExpectSame("abs");
  ops->nvinv(w_, ours_), N_VInv_Serial(w_, theirs_), ExpectSame("inv");
  ops->nvaddconst(x_, 0.9, ours_), N_VAddConst_Serial(x_, 0.9, theirs_), ExpectSame("add const");
  ops->nvcompare(1.0, x_, ours_), N_VCompare_Serial(1.0, x_, theirs_), ExpectSame("compare");
  // In place, as the integrators call them: z = a z + b y.
  N_VScale_Serial(1.0, x_, ours_), N_VScale_Serial(1.0, x_, theirs_);
  ops->nvlinearsum(0.5, ours_, 2.0, y_, ours_), N_VLinearSum_Serial(0.5, theirs_, 2.0, y_, theirs_);
  ExpectSame("linear sum in place");
}

TEST_F(SerialKernels, FusedOperationsAgreeWithTheirDefinitions) {
  sunrealtype c[3] = {0.7, -1.1, 0.25};
  N_Vector sources[3] = {x_, y_, w_};
  ASSERT_EQ(ours_->ops->nvlinearcombination(3, c, sources, ours_), 0);
  N_VScale_Serial(c[0], x_, theirs_);
  N_VLinearSum_Serial(c[1], y_, 1.0, theirs_, theirs_);
  N_VLinearSum_Serial(c[2], w_, 1.0, theirs_, theirs_);
  for (sunindextype i = 0; i < kLength; ++i) EXPECT_NEAR(NV_Ith_S(ours_, i), NV_Ith_S(theirs_, i), 1e-15);
  // The first source may be the result: z = c0 z + c1 y.
  N_VScale_Serial(1.0, x_, ours_);
  N_Vector in_place[2] = {ours_, y_};
  ASSERT_EQ(ours_->ops->nvlinearcombination(2, c, in_place, ours_), 0);
  N_VLinearSum_Serial(c[0], x_, c[1], y_, theirs_);
  for (sunindextype i = 0; i < kLength; ++i) EXPECT_NEAR(NV_Ith_S(ours_, i), NV_Ith_S(theirs_, i), 1e-15);
  // Z_j = a_j x + Y_j.
  N_Vector targets[2] = {ours_, N_VClone(ours_)};
  N_Vector addends[2] = {y_, w_};
  ASSERT_EQ(ours_->ops->nvscaleaddmulti(2, c, x_, addends, targets), 0);
  N_VLinearSum_Serial(c[1], x_, 1.0, w_, theirs_);
  for (sunindextype i = 0; i < kLength; ++i) EXPECT_EQ(NV_Ith_S(targets[1], i), NV_Ith_S(theirs_, i));
  N_VLinearSum_Serial(c[0], x_, 1.0, y_, theirs_);
  ExpectSame("scale add multi");
  N_VDestroy(targets[1]);
}

TEST_F(SerialKernels, ReductionsAgreeToRounding) {
  const N_Vector_Ops ops = ours_->ops;
  const auto near = [](double ours, double theirs, const char* what) {
    EXPECT_NEAR(ours, theirs, 1e-13 * std::max(1.0, std::abs(theirs))) << what;
  };
  near(ops->nvdotprod(x_, y_), N_VDotProd_Serial(x_, y_), "dot");
  near(ops->nvwrmsnorm(x_, w_), N_VWrmsNorm_Serial(x_, w_), "wrms");
  near(ops->nvwrmsnormmask(x_, w_, id_), N_VWrmsNormMask_Serial(x_, w_, id_), "wrms mask");
  near(ops->nvwl2norm(x_, w_), N_VWL2Norm_Serial(x_, w_), "wl2");
  near(ops->nvl1norm(x_), N_VL1Norm_Serial(x_), "l1");
  near(ops->nvwsqrsumlocal(x_, w_), N_VWSqrSumLocal_Serial(x_, w_), "wsqrsum");
  near(ops->nvwsqrsummasklocal(x_, w_, id_), N_VWSqrSumMaskLocal_Serial(x_, w_, id_), "wsqrsum mask");
  EXPECT_EQ(ops->nvmaxnorm(x_), N_VMaxNorm_Serial(x_));
  EXPECT_EQ(ops->nvmin(x_), N_VMin_Serial(x_));
}

TEST_F(SerialKernels, ClonesInheritTheKernels) {
  N_Vector clone = N_VClone(ours_);
  EXPECT_EQ(clone->ops->nvwrmsnorm, ours_->ops->nvwrmsnorm);
  EXPECT_NE(clone->ops->nvwrmsnorm, theirs_->ops->nvwrmsnorm);
  N_VDestroy(clone);
}

}  // namespace
}  // namespace pdeode::simulation::detail
