// SPDX-License-Identifier: MIT
// Inverse design on the operator of a two-room plan: a goal made by three candidate luminaires is
// recovered exactly by the annealing, refinement never makes a design worse, and the baselines
// run on the same operator.
#include "luxplan/optimize/design.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "luxplan/core/error.h"
#include "luxplan/io/plan_reader.h"
#include "luxplan/photometry/photometry.h"
#include "../transport/scene_builders.h"

namespace luxplan::optimize {
namespace {

using luxplan::testing::kTwoRoomPlan;
using transport::CandidateSet;
using transport::GatherPoint;

class DesignScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "luxplan" /
                                      ("DesignScene-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "two_rooms.plan.json", std::ios::binary) << kTwoRoomPlan;
    Diagnostics diagnostics;
    s_scene = std::make_unique<Scene>(io::readPlan(dir / "two_rooms.plan.json", diagnostics));
    s_caster = std::make_unique<transport::RayCaster>(*s_scene);
    transport::RadiositySettings rs;
    rs.patchSize = 0.5;
    s_model = std::make_unique<transport::RadiosityModel>(*s_scene, *s_caster, rs, Progress::none());
    std::vector<GatherPoint> samples;
    for (std::int32_t r = 0; r < 2; ++r) {
      const double x0 = r == 0 ? 0.25 : 4.37;
      for (double x = x0; x < x0 + (r == 0 ? 4.0 : 3.0); x += 0.5)
        for (double y = 0.25; y < 3; y += 0.5) {
          if (r == 1 && x > 5.95 && y > 2.42) continue;  // the cupboard
          samples.push_back({Vec3(x, y, 0.8), Vec3(0, 0, 1), 1.0, r});
        }
    }
    transport::CandidateSettings cs;
    cs.spacing = 0.4;
    CandidateSet candidates = transport::makeCandidates(*s_scene, *s_caster, cs, Progress::none());
    transport::CandidateLuminaire luminaire;
    luminaire.photometry = std::make_shared<const photometry::Photometry>(
        photometry::readFile(std::filesystem::path(LUXPLAN_SHARED_DATA_DIR) / "ldt" / "sample_05.ldt"));
    s_op = std::make_unique<transport::TransportOperator>(*s_model, samples, std::move(candidates), luminaire,
                                                          transport::OperatorSettings{}, Progress::none());
  }
  static void TearDownTestSuite() {
    s_op.reset();
    s_model.reset();
    s_caster.reset();
    s_scene.reset();
  }

  // The goal that candidates `cells` give at outputs `scale`.
  static Goal goalOf(const std::vector<std::uint32_t>& cells, const std::vector<double>& scale) {
    Goal goal;
    goal.target = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s_op->samples().size()));
    for (std::size_t j = 0; j < cells.size(); ++j) goal.target += scale[j] * s_op->matrix().denseColumn(cells[j]);
    goal.weight = Eigen::VectorXd::Constant(goal.target.size(), 0.25);
    return goal;
  }

  static std::unique_ptr<Scene> s_scene;
  static std::unique_ptr<transport::RayCaster> s_caster;
  static std::unique_ptr<transport::RadiosityModel> s_model;
  static std::unique_ptr<transport::TransportOperator> s_op;
};

std::unique_ptr<Scene> DesignScene::s_scene;
std::unique_ptr<transport::RayCaster> DesignScene::s_caster;
std::unique_ptr<transport::RadiosityModel> DesignScene::s_model;
std::unique_ptr<transport::TransportOperator> DesignScene::s_op;

TEST_F(DesignScene, CoverageAnnealingRecoversAnAchievableGoal) {
  const std::size_t n = s_op->candidates().size();
  ASSERT_GT(n, 50u);
  // One light in the archive (lit only by itself), two in the office.
  const std::vector<std::uint32_t> truth{static_cast<std::uint32_t>(n / 5), static_cast<std::uint32_t>(n / 3),
                                         static_cast<std::uint32_t>(n - 4)};
  const Goal goal = goalOf(truth, {1.0, 0.6, 1.5});
  DesignSettings settings;
  settings.lights = 3;
  settings.iterations = 400;
  settings.refine = false;
  const DesignResult result = design(*s_op, goal, settings, Progress::none());
  std::cout << "  " << n << " candidates: coarse error " << result.coarseError << ", accepted " << result.acceptedMoves
            << " moves\n";
  // The goal lies in the span of three columns: the global minimum is 0 (float storage aside).
  EXPECT_LT(result.coarseError, 1e-3);
  EXPECT_EQ(result.curve.size(), 400u);
  for (std::size_t i = 1; i < result.curve.size(); ++i) EXPECT_LE(result.curve[i], result.curve[i - 1]);
}

TEST_F(DesignScene, RefinementNeverMakesADesignWorse) {
  const std::size_t n = s_op->candidates().size();
  const Goal goal = goalOf({static_cast<std::uint32_t>(n / 4), static_cast<std::uint32_t>(n - 10)}, {1.0, 1.0});
  DesignSettings settings;
  settings.lights = 2;
  settings.iterations = 30;  // a rough coarse design leaves room for refinement
  settings.chains = 1;
  settings.refineEvaluations = 60;
  settings.allowed = [&](const Vec3& p, std::int32_t room) {
    const Room& r = s_scene->rooms[static_cast<std::size_t>(room)];
    return contains(r.footprint, p.head<2>()) && !s_caster->surfaceWithin(p, 0.1);
  };
  const DesignResult result = design(*s_op, goal, settings, Progress::none());
  std::cout << "  coarse " << result.coarseError << " → refined " << result.error << " in "
            << result.refineEvaluations << " evaluations\n";
  EXPECT_LE(result.error, result.coarseError + 1e-6);
  EXPECT_GT(result.refineEvaluations, 0);
  for (std::size_t j = 0; j < result.positions.size(); ++j)
    EXPECT_TRUE(settings.allowed(result.positions[j], result.rooms[j]));
  // The reported illuminance is the operator's at the final positions and outputs.
  EXPECT_NEAR(normalizedError(result.illuminance, goal), result.error, 1e-9);
}

TEST_F(DesignScene, BaselinesRunOnTheSameOperator) {
  const std::size_t n = s_op->candidates().size();
  const Goal goal = goalOf({static_cast<std::uint32_t>(n / 5), static_cast<std::uint32_t>(n / 3),
                            static_cast<std::uint32_t>(n - 4)},
                           {1.0, 0.6, 1.5});
  DesignSettings settings;
  settings.lights = 3;
  settings.iterations = 400;
  settings.refine = false;
  settings.method = Method::Uniform;
  const DesignResult uniform = design(*s_op, goal, settings, Progress::none());
  EXPECT_EQ(uniform.positions.size(), 3u);
  // Two rooms, three lights: the larger office gets two, the archive one.
  EXPECT_EQ(std::count(uniform.rooms.begin(), uniform.rooms.end(), 0), 2);
  EXPECT_EQ(std::count(uniform.rooms.begin(), uniform.rooms.end(), 1), 1);
  settings.method = Method::RandomSA;
  const DesignResult random = design(*s_op, goal, settings, Progress::none());
  std::cout << "  uniform array error " << uniform.error << ", random-mutation annealing " << random.coarseError << "\n";
  EXPECT_GT(uniform.error, 0.01);  // three fixed array positions cannot match three free ones
  EXPECT_TRUE(std::isfinite(random.coarseError));
  settings.method = Method::Lin2013;
  const DesignResult lin = design(*s_op, goal, settings, Progress::none());
  std::cout << "  Lin et al. 2013 coarse-to-fine NNLS, clustered to 3: error " << lin.coarseError << "\n";
  EXPECT_LE(lin.positions.size(), 3u);
  EXPECT_GE(lin.positions.size(), 1u);
  EXPECT_LT(lin.coarseError, 1.0);  // better than no light at all
  EXPECT_THROW(parseMethod("lin"), Error);
}

}  // namespace
}  // namespace luxplan::optimize
