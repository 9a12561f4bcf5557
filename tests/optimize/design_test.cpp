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

#include "../check_failure.h"
#include "../transport/scene_builders.h"
#include "luxplan/core/error.h"
#include "luxplan/core/setting.h"
#include "luxplan/io/plan_reader.h"
#include "luxplan/photometry/photometry.h"

namespace luxplan::optimize {
namespace {

using luxplan::testing::kCheckFailed;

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
    s_model =
        std::make_unique<transport::RadiosityModel>(*s_scene, *s_caster, rs, Progress::none());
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
    luminaire.photometry = std::make_shared<const photometry::Photometry>(photometry::readFile(
        std::filesystem::path(LUXPLAN_SHARED_DATA_DIR) / "ldt" / "sample_05.ldt"));
    s_op = std::make_unique<transport::TransportOperator>(*s_model, samples, std::move(candidates),
                                                          luminaire, transport::OperatorSettings{},
                                                          Progress::none());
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
    for (std::size_t j = 0; j < cells.size(); ++j)
      goal.target += scale[j] * s_op->matrix().denseColumn(cells[j]);
    goal.weight = Eigen::VectorXd::Constant(goal.target.size(), 0.25);
    return goal;
  }

  // The goal of three candidates: one in the archive (lit only by itself), two in the office.
  static std::vector<std::uint32_t> threeLights() {
    const std::size_t n = s_op->candidates().size();
    return {static_cast<std::uint32_t>(n / 5), static_cast<std::uint32_t>(n / 3),
            static_cast<std::uint32_t>(n - 4)};
  }
  static Goal threeLightGoal() { return goalOf(threeLights(), {1.0, 0.6, 1.5}); }

  // The same illuminance at every sample, as room targets ask.
  static Goal uniformGoal(double lx) {
    Goal goal;
    goal.target = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(s_op->samples().size()), lx);
    goal.weight = Eigen::VectorXd::Constant(goal.target.size(), 0.25);
    return goal;
  }

  // Annealing alone, one light in each room.
  static DesignSettings oneLightPerRoom() {
    DesignSettings settings;
    settings.lights = 2;
    settings.perRoom = {1, 1};
    settings.iterations = 300;
    settings.refine = false;
    return settings;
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
  const Goal goal = threeLightGoal();
  DesignSettings settings;
  settings.lights = 3;
  settings.iterations = 400;
  settings.refine = false;
  const DesignResult result = design(*s_op, goal, settings, Progress::none());
  std::cout << "  " << n << " candidates: coarse error " << result.coarseError << ", accepted "
            << result.acceptedMoves << " moves\n";
  // The goal lies in the span of three columns: the global minimum is 0 (float storage aside).
  EXPECT_LT(result.coarseError, 1e-3);
  EXPECT_EQ(result.curve.size(), 400u);
  for (std::size_t i = 1; i < result.curve.size(); ++i)
    EXPECT_LE(result.curve[i], result.curve[i - 1]);
}

TEST_F(DesignScene, RefinementNeverMakesADesignWorse) {
  const std::size_t n = s_op->candidates().size();
  const Goal goal =
      goalOf({static_cast<std::uint32_t>(n / 4), static_cast<std::uint32_t>(n - 10)}, {1.0, 1.0});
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
  const Goal goal = threeLightGoal();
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
  std::cout << "  uniform array error " << uniform.error << ", random-mutation annealing "
            << random.coarseError << "\n";
  EXPECT_GT(uniform.error, 0.01);  // three fixed array positions cannot match three free ones
  EXPECT_TRUE(std::isfinite(random.coarseError));
  settings.method = Method::Lin2013;
  const DesignResult lin = design(*s_op, goal, settings, Progress::none());
  std::cout << "  Lin et al. 2013 coarse-to-fine NNLS, clustered to 3: error " << lin.coarseError
            << "\n";
  EXPECT_LE(lin.positions.size(), 3u);
  EXPECT_GE(lin.positions.size(), 1u);
  EXPECT_LT(lin.coarseError, 1.0);  // better than no light at all
  try {
    parseMethod("lin");
    ADD_FAILURE() << "\"lin\" parsed";
  } catch (const luxplan::SettingError& e) {
    EXPECT_EQ(e.setting(), luxplan::Setting::Method);
    EXPECT_STREQ(
        e.what(),
        "design method: \"lin\" is not a method: use coverage-sa, random-sa, uniform or lin2013");
  }
}

// Each room's lights are scaled to its own target: both rooms land on their Em (by the
// operator), with less light than one factor for all would need.
TEST_F(DesignScene, ScalingMeetsEveryRoomsTargetWithItsOwnLights) {
  const auto& room = s_op->candidates().room;
  const auto& start = s_op->candidates().roomStart;
  ASSERT_EQ(start.size(), 3u);
  // Two lights in the office, a quarter and three quarters along its cells, one in the archive.
  const std::vector<std::uint32_t> cells{
      static_cast<std::uint32_t>(start[0] + (start[1] - start[0]) / 4),
      static_cast<std::uint32_t>(start[0] + 3 * (start[1] - start[0]) / 4),
      static_cast<std::uint32_t>((start[1] + start[2]) / 2)};
  ASSERT_EQ(cells.size(), 3u);
  DesignSettings settings;
  settings.rooms = {{300.0, 0.0}, {100.0, 0.0}};
  settings.maintenanceFactor = 0.8;
  DesignResult result;
  for (std::uint32_t c : cells) {
    result.positions.push_back(s_op->candidates().positions[c]);
    result.rooms.push_back(room[c]);
  }
  result.emittance = Eigen::VectorXd::Ones(3);
  const int rounds = scaleToTargets(*s_op, result, settings);
  const RoomCompliance c = roomCompliance(*s_op, result.illuminance, settings);
  std::cout << "  " << rounds << " rounds: Em " << c.em[0] << " and " << c.em[1] << " lx\n";
  EXPECT_NEAR(c.em[0], 300.0, 300.0 * 1e-6);
  EXPECT_NEAR(c.em[1], 100.0, 100.0 * 1e-6);
  EXPECT_TRUE(c.all);
  EXPECT_LT(rounds, 50);
  // The office's two lights share one factor.
  EXPECT_NEAR(result.emittance[0], result.emittance[1], 1e-9 * result.emittance[0]);
  // One factor for all, from the room that needs most, gives the other room more than it needs.
  const Eigen::MatrixXd columns = s_op->evaluate(result.positions);
  const RoomCompliance unit = roomCompliance(*s_op, columns * Eigen::VectorXd::Ones(3), settings);
  const double common = std::max(300.0 / unit.em[0], 100.0 / unit.em[1]);
  EXPECT_LT(result.emittance.sum(), 3 * common);
  // Within the rating, a room that cannot reach its target stays short.
  settings.maxEmittance = 0.5 * result.emittance.minCoeff();
  scaleToTargets(*s_op, result, settings);
  EXPECT_LE(result.emittance.maxCoeff(), settings.maxEmittance);
  EXPECT_FALSE(roomCompliance(*s_op, result.illuminance, settings).all);
}

// With counts per room the annealing keeps them; counts a room cannot hold are refused.
TEST_F(DesignScene, AnnealingKeepsTheLightsOfEachRoom) {
  const Goal goal = threeLightGoal();
  DesignSettings settings;
  settings.lights = 3;
  settings.perRoom = {1, 2};  // the truth has two in the office and one in the archive
  settings.iterations = 200;
  settings.refine = false;
  const DesignResult result = design(*s_op, goal, settings, Progress::none());
  EXPECT_EQ(std::count(result.rooms.begin(), result.rooms.end(), 0), 1);
  EXPECT_EQ(std::count(result.rooms.begin(), result.rooms.end(), 1), 2);
  settings.perRoom = {2, 1};
  const DesignResult right = design(*s_op, goal, settings, Progress::none());
  std::cout << "  counts 1 + 2: error " << result.coarseError
            << "; counts 2 + 1 (the goal's): " << right.coarseError << "\n";
  EXPECT_LT(right.coarseError, 1e-3);
  EXPECT_GT(result.coarseError, 10 * right.coarseError);
  settings.perRoom = {2, 2};  // adds up to 4, not 3
  EXPECT_THROW(design(*s_op, goal, settings, Progress::none()), Error);
  settings.lights = 100000;
  settings.perRoom = {100000 - 1, 1};
  EXPECT_THROW(design(*s_op, goal, settings, Progress::none()), Error);
}

// The uniformity term: among one-light-per-room designs, weighing the office's U0 shortfall
// gives the office a U0 at least that of the design for the illumination difference alone.
TEST_F(DesignScene, UniformityTermRaisesAFailingRoomsUniformity) {
  const Goal goal = uniformGoal(200.0);
  DesignSettings settings = oneLightPerRoom();
  settings.rooms = {{160.0, 0.9}, {160.0, 0.0}};
  const DesignResult plain = design(*s_op, goal, settings, Progress::none());
  settings.uniformityWeight = 10;
  const DesignResult weighted = design(*s_op, goal, settings, Progress::none());
  const RoomCompliance a = roomCompliance(*s_op, plain.illuminance, settings);
  const RoomCompliance b = roomCompliance(*s_op, weighted.illuminance, settings);
  std::cout << "  office U0 " << a.u0[0] << " (error " << plain.coarseError << ") → " << b.u0[0]
            << " (error " << weighted.coarseError << ")\n";
  EXPECT_GE(b.u0[0], a.u0[0] - 1e-9);
  EXPECT_GE(weighted.coarseError, plain.coarseError - 1e-9);  // bought with illumination difference
  EXPECT_GT(b.u0[0], a.u0[0] + 0.01);
}

// The power term: among one-light-per-room designs that each room's target is scaled to, weighing
// power finds a layout that needs no more light than the design for the difference alone.
TEST_F(DesignScene, PowerTermFindsALayoutThatNeedsLessLight) {
  const Goal goal = uniformGoal(200.0);
  DesignSettings settings = oneLightPerRoom();
  settings.rooms = {{160.0, 0.0}, {160.0, 0.0}};
  DesignResult plain = design(*s_op, goal, settings, Progress::none());
  settings.powerWeight = 10;
  settings.referenceEmittance = 1;
  DesignResult frugal = design(*s_op, goal, settings, Progress::none());
  scaleToTargets(*s_op, plain, settings);
  scaleToTargets(*s_op, frugal, settings);
  std::cout << "  total output " << plain.emittance.sum() << " (error " << plain.coarseError
            << ") → " << frugal.emittance.sum() << " (error " << frugal.coarseError << ")\n";
  EXPECT_LE(frugal.emittance.sum(), plain.emittance.sum() * (1 + 1e-6));
  EXPECT_GE(frugal.coarseError, plain.coarseError - 1e-9);
  EXPECT_TRUE(roomCompliance(*s_op, frugal.illuminance, settings).all);
  settings.referenceEmittance = 0;
  EXPECT_THROW(design(*s_op, goal, settings, Progress::none()), Error);
}

// One room's design against the light of the other room's lights: each room of the three-light
// goal is recovered from its own samples alone, with the other room's true lights as its
// background; the outputs are scaled so the room meets its Em with that background.
// A room's design started from an earlier one keeps its cells and fits their outputs to the
// new background (what a count search's refinement stage does with the design it chose):
// against no background the outputs of the design it starts from, against the other room's
// light less; refined, the positions move from those cells and the cost does not rise.
TEST_F(DesignScene, RoomDesignFromAnEarlierDesignKeepsItsCells) {
  const std::vector<std::uint32_t> truth = threeLights();
  const Goal goal = threeLightGoal();
  const auto& room = s_op->candidates().room;
  DesignSettings settings;
  settings.iterations = 300;
  settings.refine = false;
  const RoomCompliance goalRooms = roomCompliance(*s_op, goal.target, settings);
  settings.rooms = {{goalRooms.em[0], 0.0}, {goalRooms.em[1], 0.0}};
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(goal.target.size());
  const DesignResult chosen = designRoom(*s_op, goal, settings, 1, 2, none, Progress::none());
  const DesignResult again =
      designRoom(*s_op, goal, settings, 1, 2, none, Progress::none(), &chosen);
  EXPECT_EQ(again.cells, chosen.cells);
  EXPECT_EQ(again.positions, chosen.positions);
  EXPECT_LE((again.emittance - chosen.emittance).cwiseAbs().maxCoeff(),
            1e-9 * chosen.emittance.maxCoeff());
  Eigen::VectorXd background = none;
  for (std::uint32_t c : truth)
    if (room[c] == 0) background += s_op->matrix().denseColumn(c);
  const DesignResult lit =
      designRoom(*s_op, goal, settings, 1, 2, background, Progress::none(), &chosen);
  EXPECT_EQ(lit.cells, chosen.cells);
  EXPECT_LT(lit.emittance.sum(), chosen.emittance.sum());
  settings.refine = true;
  const DesignResult refined =
      designRoom(*s_op, goal, settings, 1, 2, none, Progress::none(), &chosen);
  EXPECT_EQ(refined.cells, chosen.cells);
  EXPECT_LE(refined.cost, again.cost + 1e-12);
  EXPECT_GT(refined.refineEvaluations, 0);
  EXPECT_THROW(designRoom(*s_op, goal, settings, 1, 3, none, Progress::none(), &chosen), Error);
}

TEST_F(DesignScene, RoomDesignRecoversEachRoomAgainstItsNeighboursLight) {
  const std::vector<std::uint32_t> truth = threeLights();
  const std::vector<double> scale{1.0, 0.6, 1.5};
  const Goal goal = threeLightGoal();
  const auto& room = s_op->candidates().room;
  DesignSettings settings;
  settings.iterations = 300;
  settings.refine = false;
  settings.maintenanceFactor = 0.8;
  // Each room's Em target is what the goal gives it, so scaling keeps the true outputs.
  const RoomCompliance goalRooms = roomCompliance(*s_op, goal.target, settings);
  settings.rooms = {{goalRooms.em[0], 0.0}, {goalRooms.em[1], 0.0}};
  for (std::size_t r = 0; r < 2; ++r) {
    SCOPED_TRACE(r);
    Eigen::VectorXd background = Eigen::VectorXd::Zero(goal.target.size());
    int lights = 0;
    for (std::size_t j = 0; j < truth.size(); ++j) {
      if (static_cast<std::size_t>(room[truth[j]]) == r)
        ++lights;
      else
        background += scale[j] * s_op->matrix().denseColumn(truth[j]);
    }
    const DesignResult d =
        designRoom(*s_op, goal, settings, r, lights, background, Progress::none());
    ASSERT_EQ(d.positions.size(), static_cast<std::size_t>(lights));
    for (std::size_t j = 0; j < d.cells.size(); ++j) {
      EXPECT_EQ(room[d.cells[j]], static_cast<std::int32_t>(r));
      EXPECT_EQ(d.rooms[j], static_cast<std::int32_t>(r));
    }
    // The room's own error, by its definition, from the result's illuminance.
    double difference = 0, norm = 0;
    for (std::size_t smp = 0; smp < s_op->samples().size(); ++smp) {
      if (static_cast<std::size_t>(s_op->samples()[smp].room) != r) continue;
      const auto k = static_cast<Eigen::Index>(smp);
      difference += goal.weight[k] * std::pow(d.illuminance[k] + background[k] - goal.target[k], 2);
      norm += goal.weight[k] * goal.target[k] * goal.target[k];
    }
    EXPECT_NEAR(d.error, std::sqrt(difference / norm), 1e-12);
    const RoomCompliance with = roomCompliance(*s_op, d.illuminance + background, settings);
    const RoomCompliance own = roomCompliance(*s_op, d.illuminance, settings);
    const RoomCompliance neighbours = roomCompliance(*s_op, background, settings);
    std::cout << "  room " << r << ": " << lights << " light(s), error " << d.error << ", Em "
              << with.em[r] << " lx of which " << neighbours.em[r] << " from the other room\n";
    EXPECT_LT(d.error, 1e-3);
    EXPECT_NEAR(with.em[r], settings.rooms[r].em, 1e-6 * settings.rooms[r].em);
    EXPECT_NEAR(own.em[r] + neighbours.em[r], with.em[r], 1e-9 * with.em[r]);
    // The true outputs, to the precision of the recovered illuminance.
    std::vector<double> expected, got(d.emittance.data(), d.emittance.data() + d.emittance.size());
    for (std::size_t j = 0; j < truth.size(); ++j)
      if (static_cast<std::size_t>(room[truth[j]]) == r) expected.push_back(scale[j]);
    std::sort(expected.begin(), expected.end());
    std::sort(got.begin(), got.end());
    for (std::size_t j = 0; j < expected.size(); ++j)
      EXPECT_NEAR(got[j], expected[j], 1e-3 * expected[j]);
  }
  // The uniform array: equal outputs, all in the room; Lin et al. 2013 keeps to the room too.
  settings.method = Method::Uniform;
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(goal.target.size());
  const DesignResult uniform = designRoom(*s_op, goal, settings, 0, 4, none, Progress::none());
  ASSERT_EQ(uniform.emittance.size(), 4);
  EXPECT_NEAR(uniform.emittance.minCoeff(), uniform.emittance.maxCoeff(), 1e-12);
  EXPECT_EQ(std::count(uniform.rooms.begin(), uniform.rooms.end(), 0), 4);
  settings.method = Method::Lin2013;
  const DesignResult lin = designRoom(*s_op, goal, settings, 0, 2, none, Progress::none());
  EXPECT_GE(lin.positions.size(), 1u);
  EXPECT_EQ(std::count(lin.rooms.begin(), lin.rooms.end(), 0), static_cast<long>(lin.rooms.size()));
  // What a room cannot hold is refused; a background of the wrong size is a caller's bug.
  const auto cells = s_op->candidates().roomStart[2] - s_op->candidates().roomStart[1];
  EXPECT_THROW(
      designRoom(*s_op, goal, settings, 1, static_cast<int>(cells) + 1, none, Progress::none()),
      Error);
  EXPECT_THROW(designRoom(*s_op, goal, settings, 1, 0, none, Progress::none()), Error);
  EXPECT_DEATH(designRoom(*s_op, goal, settings, 0, 1, Eigen::VectorXd::Zero(3), Progress::none()),
               "internal error: check failed at .*[.]cpp:[0-9]+: .*background.size.*samples");
  EXPECT_THROW(designRoom(*s_op, goal, settings, 7, 1, none, Progress::none()), Error);
}

// A room of more than 16 lights is designed in zones: its lights spread over the whole room,
// each on a cell of its own, and the room reaches its target with them. A room given every one
// of its cells gets them all (annealing once looked forever for a free cell there).
TEST_F(DesignScene, LargeRoomsAreDesignedInZonesAndFullRoomsTakeEveryCell) {
  DesignSettings settings;
  settings.iterations = 200;
  settings.refine = false;
  settings.maintenanceFactor = 0.8;
  settings.rooms = {{400.0, 0.0}, {200.0, 0.0}};
  const Goal goal = uniformGoal(400.0 / 0.8);
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(goal.target.size());
  const auto& start = s_op->candidates().roomStart;
  ASSERT_GT(start[1] - start[0], 40u);
  const DesignResult zoned = designRoom(*s_op, goal, settings, 0, 24, none, Progress::none());
  ASSERT_EQ(zoned.positions.size(), 24u);
  std::vector<std::uint32_t> cells = zoned.cells;
  std::sort(cells.begin(), cells.end());
  EXPECT_EQ(std::unique(cells.begin(), cells.end()), cells.end());
  int west = 0;
  for (std::size_t j = 0; j < zoned.positions.size(); ++j) {
    EXPECT_EQ(zoned.rooms[j], 0);
    west += zoned.positions[j].x() < 2.0 ? 1 : 0;
  }
  // Two zones of 12, cut across the 4 m side: each half of the office holds about half.
  std::cout << "  24 lights in zones: " << west << " in the west half, error " << zoned.error
            << "\n";
  EXPECT_GE(west, 8);
  EXPECT_LE(west, 16);
  const RoomCompliance c = roomCompliance(*s_op, zoned.illuminance, settings);
  EXPECT_NEAR(c.em[0], 400.0, 400.0 * 1e-6);

  const int all = static_cast<int>(start[2] - start[1]);
  settings.method = Method::RandomSA;  // every mutation draws a random cell
  const DesignResult full = designRoom(*s_op, goal, settings, 1, all, none, Progress::none());
  EXPECT_EQ(full.positions.size(), static_cast<std::size_t>(all));
}

// Grid points that count in no statistics (no candidate can light them): a point left dark
// sets a room's U0 to 0 unless it is excluded, and then the room's Em and U0 are those of the
// other points.
TEST_F(DesignScene, ExcludedSamplesCountInNoRoomStatistics) {
  DesignSettings settings;
  settings.maintenanceFactor = 0.8;
  settings.rooms = {{100.0, 0.4}, {100.0, 0.4}};
  const std::size_t n = s_op->samples().size();
  Eigen::VectorXd e = Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(n), 150.0, 250.0);
  std::size_t dark = 0;
  while (s_op->samples()[dark].room != 0) ++dark;
  e[static_cast<Eigen::Index>(dark)] = 0;
  EXPECT_EQ(roomCompliance(*s_op, e, settings).u0[0], 0.0);
  settings.excludedSamples.assign(n, 0);
  settings.excludedSamples[dark] = 1;
  double sum = 0, least = 1e300;
  std::size_t count = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (s_op->samples()[k].room == 0 && k != dark) {
      sum += 0.8 * e[static_cast<Eigen::Index>(k)];
      least = std::min(least, 0.8 * e[static_cast<Eigen::Index>(k)]);
      ++count;
    }
  const RoomCompliance c = roomCompliance(*s_op, e, settings);
  EXPECT_NEAR(c.em[0], sum / static_cast<double>(count), 1e-9);
  EXPECT_NEAR(c.u0[0], least / (sum / static_cast<double>(count)), 1e-12);
  EXPECT_TRUE(c.pass[0]);
}

}  // namespace
}  // namespace luxplan::optimize
