// SPDX-License-Identifier: MIT
// The batched Gauss–Seidel solve on a room neighbourhood (transport/src/neighbourhood.h): sweeps
// stopped early and taken up again reach the solve's own fixed point, and what leaves a
// neighbourhood is counted over exactly the links that cross it. On the apartment.
#include "neighbourhood.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include "luxplan/core/diagnostics.h"
#include "luxplan/core/progress.h"
#include "luxplan/io/plan_reader.h"
#include "luxplan/transport/radiosity.h"
#include "luxplan/transport/ray_caster.h"

namespace luxplan::transport {
namespace {

class ApartmentNeighbourhood : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Diagnostics diagnostics;
    s_scene = std::make_unique<Scene>(io::readPlan(
        std::filesystem::path(LUXPLAN_SOURCE_DIR) / "data/apartment/apartment.plan.json",
        diagnostics));
    s_caster = std::make_unique<RayCaster>(*s_scene);
    s_model = std::make_unique<RadiosityModel>(*s_scene, *s_caster, RadiositySettings{},
                                               Progress::none());
    std::int32_t rooms = 0;
    for (const PatchRegion& r : s_model->mesh().regions) rooms = std::max(rooms, r.room + 1);
    s_index = std::make_unique<NeighbourhoodIndex>(*s_model, static_cast<std::size_t>(rooms) + 1);
  }
  static void TearDownTestSuite() {
    s_index.reset();
    s_model.reset();
    s_caster.reset();
    s_scene.reset();
  }

  // Four columns of direct light on the neighbourhood's leaves: 100 lx on the patches of one
  // region each (the first four regions it holds).
  static FloatRows directOn(const Neighbourhood& part) {
    const Hierarchy& h = s_model->hierarchy();
    FloatRows direct = FloatRows::Zero(static_cast<Eigen::Index>(part.size()), 4);
    for (std::size_t k = 0; k < 4 && k < part.regions().size(); ++k)
      for (std::size_t row = part.regionBegin(k); row < part.regionBegin(k + 1); ++row)
        if (h.node(part.global(row)).isLeaf())
          direct(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(k)) = 100;
    return direct;
  }

  // Σ A B over the leaves, per column.
  static Eigen::VectorXd power(const Neighbourhood& part, const FloatRows& B) {
    const Hierarchy& h = s_model->hierarchy();
    Eigen::VectorXd p = Eigen::VectorXd::Zero(B.cols());
    for (std::size_t row = 0; row < part.size(); ++row)
      if (h.node(part.global(row)).isLeaf())
        p += h.node(part.global(row)).area *
             B.row(static_cast<Eigen::Index>(row)).transpose().cast<double>();
    return p;
  }

  inline static std::unique_ptr<Scene> s_scene;
  inline static std::unique_ptr<RayCaster> s_caster;
  inline static std::unique_ptr<RadiosityModel> s_model;
  inline static std::unique_ptr<NeighbourhoodIndex> s_index;
};

TEST_F(ApartmentNeighbourhood, SweepsTakenUpFromALooseSolveReachTheConvergedSolution) {
  const Neighbourhood part(*s_index, std::vector<char>(s_index->groups(), 1));
  const FloatRows direct = directOn(part);
  const auto rows = static_cast<Eigen::Index>(part.size());
  NeighbourhoodBuffers buffers;
  // The reference: swept far past the model's tolerance.
  FloatRows exact(rows, 4);
  const NeighbourhoodSolve tight =
      solveOnNeighbourhood(part, direct, exact, buffers, Progress::none(), {1e-7, false});
  ASSERT_TRUE(tight.converged);
  FloatRows full(rows, 4);
  const NeighbourhoodSolve once =
      solveOnNeighbourhood(part, direct, full, buffers, Progress::none());
  FloatRows taken(rows, 4);
  const NeighbourhoodSolve loose =
      solveOnNeighbourhood(part, direct, taken, buffers, Progress::none(), {3e-3, false});
  const FloatRows looseOnly = taken;
  const NeighbourhoodSolve rest =
      solveOnNeighbourhood(part, direct, taken, buffers, Progress::none(), {0, true});
  ASSERT_TRUE(once.converged && loose.converged && rest.converged);
  EXPECT_LT(loose.iterations, once.iterations);
  EXPECT_GE(rest.iterations, 1);
  // Taken up, the sweeps cost what a solve from the start costs (here 5 + 3 against 8).
  EXPECT_LE(loose.iterations + rest.iterations, once.iterations + 1);

  const Eigen::VectorXd p = power(part, exact);
  const auto relative = [&](const FloatRows& B) {
    return ((power(part, B) - p).cwiseAbs().array() / p.array()).maxCoeff();
  };
  // Stopped at the model's tolerance (1e-4 of change in a sweep), the power is 1.1e-5 off; the
  // loose solve alone 2.1e-4, the resumed one as close as a solve from the start.
  EXPECT_LT(relative(full), 5e-5);
  EXPECT_LT(relative(taken), 5e-5);
  EXPECT_GT(relative(looseOnly), 5 * relative(taken));
  const float peak = exact.cwiseAbs().maxCoeff();
  EXPECT_LT((taken - exact).cwiseAbs().maxCoeff(), 2e-4f * peak);  // 4.8e-5 here
}

TEST_F(ApartmentNeighbourhood, WhatLeavesIsCountedOverEveryLinkToANodeOutside) {
  // One room's neighbourhood: its group alone.
  std::vector<char> included(s_index->groups(), 0);
  included[1] = 1;
  const Neighbourhood part(*s_index, included);
  ASSERT_GT(part.size(), 0u);
  const FloatRows direct = directOn(part);
  FloatRows B(static_cast<Eigen::Index>(part.size()), 4);
  NeighbourhoodBuffers buffers;
  solveOnNeighbourhood(part, direct, B, buffers, Progress::none());
  std::vector<char> watched(s_index->groups(), 0);
  watched[1] = 1;
  const Leaving leaving = measureLeaving(part, buffers.links, B, watched);

  // The same sums over the model's adjacency of every node inside.
  const Hierarchy& h = s_model->hierarchy();
  const auto& start = s_model->adjacencyStart();
  const auto& adjacency = s_model->adjacency();
  std::vector<double> expected(4, 0.0);
  std::size_t crossing = 0;
  for (std::size_t row = 0; row < part.size(); ++row) {
    const std::uint32_t n = part.global(row);
    for (std::uint32_t a = start[n]; a < start[n + 1]; ++a) {
      const std::uint32_t other = adjacency[a].first;
      if (part.contains(other)) continue;
      ++crossing;
      for (std::size_t j = 0; j < 4; ++j)
        expected[j] += h.node(n).area * adjacency[a].second * h.node(other).reflectance *
                       std::abs(B(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(j)));
    }
  }
  EXPECT_EQ(buffers.links.outside.size(), crossing);
  ASSERT_GT(crossing, 0u);  // the room has doors
  for (std::size_t j = 0; j < 4; ++j) {
    EXPECT_GT(expected[j], 0.0) << j;
    EXPECT_DOUBLE_EQ(leaving.leaving[j], expected[j]) << j;
  }
}

}  // namespace
}  // namespace luxplan::transport
