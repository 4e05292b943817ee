// The interconnection (simulation/closed_loop.h) checks a realization against the cascade instead
// of assuming it fits: a realization read from a file is data, and a wrong one used to abort the
// process (PDEODE_DEMAND) instead of being refused.
#include "pdeode/simulation/closed_loop.h"

#include <gtest/gtest.h>

#include "pdeode/core/error.h"

namespace pdeode::simulation {
namespace {

using synthesis::ControllerRealization;

/// w' = w + u (one state, one input, one output), no PDE: the smallest cascade.
synthesis::DiscreteCascade Scalar() {
  synthesis::DiscreteCascade cascade;
  cascade.A = synthesis::ToSparse(Eigen::MatrixXd::Ones(1, 1));
  cascade.B = synthesis::ToSparse(Eigen::MatrixXd::Ones(1, 1));
  cascade.C = synthesis::ToSparse(Eigen::MatrixXd::Ones(1, 1));
  cascade.plant_states = 1;
  return cascade;
}

/// A static law u = -k w through a one-state realization with `outputs` outputs.
ControllerRealization Law(Eigen::Index outputs, ControllerRealization::Output kind) {
  ControllerRealization r;
  r.output = kind;
  r.law = "test law";
  r.A = numerics::SparsePlusLowRank(synthesis::ToSparse(-Eigen::MatrixXd::Ones(1, 1)));
  r.C = synthesis::ToSparse(Eigen::MatrixXd::Ones(outputs, 1));
  synthesis::RealizationInput port;
  port.signal = synthesis::Signal::kCascadeState;
  port.B = synthesis::ToSparse(Eigen::MatrixXd::Ones(1, 1));
  port.D = synthesis::ToSparse(-2.0 * Eigen::MatrixXd::Ones(outputs, 1));
  r.inputs.push_back(port);
  r.blocks.push_back({"controller_w", 0, 1});
  return r;
}

TEST(ClosedLoop, ARealizationThatDoesNotFitIsRefusedNotAborted) {
  const auto cascade = Scalar();
  const Eigen::VectorXd x0 = Eigen::VectorXd::Ones(1);
  const auto fits = Law(1, ControllerRealization::Output::kControl);
  const ClosedLoop loop = AssembleClosedLoop(cascade, &fits, x0);
  EXPECT_EQ(loop.A.rows(), 2);
  EXPECT_EQ(loop.Block("controller_w").offset, 1);
  // A block the run looks up but the (stored) realization does not list.
  try {
    loop.Block("w_hat");
    ADD_FAILURE() << "found";
  } catch (const DesignError& error) {
    EXPECT_NE(std::string(error.what()).find("no state block 'w_hat'"), std::string::npos) << error.what();
  }
  // Two control outputs for a cascade with one input; an estimate of two states of a plant of one.
  const auto wide = Law(2, ControllerRealization::Output::kControl);
  EXPECT_THROW(AssembleClosedLoop(cascade, &wide, x0), DesignError);
  const auto estimate = Law(2, ControllerRealization::Output::kPlantEstimate);
  EXPECT_THROW(AssembleClosedLoop(cascade, &estimate, x0), DesignError);
  // A controller that reads the input it produces.
  auto reads_u = Law(1, ControllerRealization::Output::kControl);
  reads_u.inputs.front().signal = synthesis::Signal::kPlantInput;
  EXPECT_THROW(AssembleClosedLoop(cascade, &reads_u, x0), DesignError);
}

}  // namespace
}  // namespace pdeode::simulation
