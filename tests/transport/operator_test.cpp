// SPDX-License-Identifier: MIT
// The transport operator against forward solves: the adjoint identity, columns against a forward
// analysis of one luminaire, the blocked storage, evaluation at arbitrary positions.
#include "luxplan/transport/operator.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <random>

#include "luxplan/compliance/grid.h"
#include "luxplan/io/plan_reader.h"
#include "luxplan/io/project.h"
#include "luxplan/transport/direct_light.h"
#include "luxplan/transport/operator_file.h"
#include "scene_builders.h"

namespace luxplan::transport {
namespace {

using luxplan::testing::kTwoRoomPlan;
using luxplan::testing::makeLuminaire;

// The furnished two-room plan (the second room lit through a doorway), work-plane samples on a
// 0.5 m grid in both rooms, candidates on a ceiling layer and a few free ones in each room.
class OperatorScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "luxplan" /
                                      ("OperatorScene-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "two_rooms.plan.json", std::ios::binary) << kTwoRoomPlan;
    Diagnostics diagnostics;
    s_scene = std::make_unique<Scene>(io::readPlan(dir / "two_rooms.plan.json", diagnostics));
    s_caster = std::make_unique<RayCaster>(*s_scene);
    RadiositySettings settings;
    settings.patchSize = 0.5;
    settings.tolerance = 1e-9;  // so that the solver's own error is below what is compared
    s_model = std::make_unique<RadiosityModel>(*s_scene, *s_caster, settings, Progress::none());
    for (std::int32_t r = 0; r < 2; ++r) {
      const double x0 = r == 0 ? 0.25 : 4.37;
      for (double x = x0; x < x0 + (r == 0 ? 4.0 : 3.0); x += 0.5)
        for (double y = 0.25; y < 3; y += 0.5) {
          if (r == 1 && x > 5.95 && y > 2.42) continue;  // the cupboard
          s_samples.push_back({Vec3(x, y, 0.8), Vec3(0, 0, 1), 1.0, r});
        }
    }
    for (std::int32_t r = 0; r < 2; ++r) {
      s_candidates.roomStart.push_back(s_candidates.size());
      const double x0 = r == 0 ? 0.3 : 4.42;
      for (double x = x0; x < x0 + (r == 0 ? 3.8 : 2.8); x += 0.6)
        for (double y = 0.3; y < 2.8; y += 0.6) {
          s_candidates.positions.emplace_back(x, y, 2.5);
          s_candidates.room.push_back(r);
        }
      s_candidates.positions.emplace_back(x0 + 0.5, 1.0, 1.6);  // free, below the ceiling
      s_candidates.room.push_back(r);
    }
    s_candidates.roomStart.push_back(s_candidates.size());
    s_candidates.spacing = 0.6;
    const auto ldt = std::filesystem::path(LUXPLAN_SHARED_DATA_DIR) / "ldt" / "sample_05.ldt";
    s_luminaire.photometry =
        std::make_shared<const photometry::Photometry>(photometry::readFile(ldt));
    s_luminaire.source = ldt.string();
  }
  static void TearDownTestSuite() {
    s_model.reset();
    s_caster.reset();
    s_scene.reset();
  }

  // `importanceTolerance` 0 keeps W dense: the identities below are exact for it.
  static TransportOperator build(
      double solidAngle, double importanceTolerance = OperatorSettings{}.importanceTolerance) {
    OperatorSettings settings;
    settings.solidAngle = solidAngle;
    settings.importanceTolerance = importanceTolerance;
    return TransportOperator(*s_model, s_samples, s_candidates, s_luminaire, settings,
                             Progress::none());
  }

  // A forward analysis of one luminaire: direct at the samples, patch direct, solve, gather.
  static Eigen::VectorXd forward(const Luminaire& luminaire, Eigen::VectorXd* direct = nullptr) {
    std::vector<SamplePoint> points;
    for (const GatherPoint& s : s_samples) points.push_back({s.position, s.normal});
    const std::vector<Luminaire> one{luminaire};
    const std::vector<double> d = directIlluminance(one, points, *s_caster, Progress::none());
    const RadiositySolution solution = solveRadiosity(
        *s_model, patchDirectIrradiance(*s_model, one, Progress::none()), Progress::none());
    const std::vector<double> indirect =
        gatherIrradiance(*s_model, solution, s_samples, Progress::none());
    Eigen::VectorXd total(static_cast<Eigen::Index>(points.size()));
    if (direct) direct->resize(total.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      total[static_cast<Eigen::Index>(k)] = d[k] + indirect[k];
      if (direct) (*direct)[static_cast<Eigen::Index>(k)] = d[k];
    }
    return total;
  }

  static std::unique_ptr<Scene> s_scene;
  static std::unique_ptr<RayCaster> s_caster;
  static std::unique_ptr<RadiosityModel> s_model;
  static std::vector<GatherPoint> s_samples;
  static CandidateSet s_candidates;
  static CandidateLuminaire s_luminaire;
};

std::unique_ptr<Scene> OperatorScene::s_scene;
std::unique_ptr<RayCaster> OperatorScene::s_caster;
std::unique_ptr<RadiosityModel> OperatorScene::s_model;
std::vector<GatherPoint> OperatorScene::s_samples;
CandidateSet OperatorScene::s_candidates;
CandidateLuminaire OperatorScene::s_luminaire;

TEST_F(OperatorScene, AdjointEqualsTheForwardSolve) {
  // W(q, s) summed against any direct light on the patches is the forward solve's indirect
  // light at s: for random non-negative patch irradiances. Dense W, for the identity itself
  // (LowRankImportanceStaysWithinItsTolerance bounds what the low-rank blocks change).
  const TransportOperator op = build(0.02, 0.0);
  const Hierarchy& h = s_model->hierarchy();
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0;
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> e(s_model->mesh().patchCount());
    for (double& v : e) v = 100 * unit(random) * unit(random);
    const RadiositySolution solution = solveRadiosity(*s_model, e, Progress::none());
    const std::vector<double> reference =
        gatherIrradiance(*s_model, solution, s_samples, Progress::none());
    for (std::size_t s = 0; s < s_samples.size(); ++s) {
      const Eigen::VectorXd w = op.importance(s);
      double adjoint = 0;
      for (std::size_t p = 0; p < e.size(); ++p)
        adjoint +=
            w[h.leafOfPatch()[p]] / h.node(h.leafOfPatch()[p]).area * h.mesh().area(p) * e[p];
      worst = std::max(worst, std::abs(adjoint - reference[s]) / reference[s]);
    }
  }
  std::cout << "  adjoint against forward, worst relative difference " << worst << " over "
            << s_samples.size() << " samples\n";
  // Float storage of W (2^-24) and the solver tolerance (1e-9) bound what may differ.
  EXPECT_LT(worst, 1e-6);
}

TEST_F(OperatorScene, ColumnsEqualAForwardAnalysisOfOneLuminaire) {
  const TransportOperator exact =
      build(0.0, 0.0);  // every patch's own four points and dense W, as the forward
  const TransportOperator fast = build(0.02);
  double worstDirect = 0, worstExact = 0, worstFast = 0, sumFast = 0;
  std::size_t compared = 0;
  for (std::size_t c = 0; c < s_candidates.size(); c += 3) {
    Eigen::VectorXd direct;
    const Eigen::VectorXd reference = forward(s_luminaire.at(s_candidates.positions[c]), &direct);
    const Eigen::VectorXd columnExact = exact.matrix().denseColumn(c);
    const Eigen::VectorXd columnFast = fast.matrix().denseColumn(c);
    const Eigen::MatrixXd d = exact.evaluateDirect(std::span(&s_candidates.positions[c], 1));
    for (Eigen::Index s = 0; s < reference.size(); ++s) {
      const double scale = std::max(reference[s], 1e-3 * reference.maxCoeff());
      worstDirect = std::max(worstDirect, std::abs(d(s, 0) - direct[s]));
      worstExact = std::max(worstExact, std::abs(columnExact[s] - reference[s]) / scale);
      worstFast = std::max(worstFast, std::abs(columnFast[s] - reference[s]) / scale);
      sumFast += std::abs(columnFast[s] - reference[s]) / scale;
      ++compared;
    }
  }
  std::cout << "  " << compared << " (sample, candidate) pairs: direct worst |ΔE| " << worstDirect
            << " lx; column at solid angle 0 worst " << worstExact << "; at 0.02 sr worst "
            << worstFast << ", mean " << sumFast / static_cast<double>(compared)
            << " (relative); light-link rays " << fast.stats().lightLinkRays << "\n";
  EXPECT_EQ(worstDirect, 0.0);  // the same function, the same rays
  EXPECT_LT(worstExact, 1e-6);  // float storage and the solver tolerance
  // Light-to-node links coarser than patches, 4 points each: measured worst 3.9 %, mean 0.30 %
  // (8 points: 2.9 %, 0.16 % at 60 % more rays).
  EXPECT_LT(worstFast, 0.045);
  EXPECT_LT(sumFast / static_cast<double>(compared), 0.004);
}

TEST_F(OperatorScene, EvaluateAtCandidatesReproducesTheirColumns) {
  // At a candidate, evaluate() takes its stored column; a micrometre off one, it computes the
  // column from the light's links and W, as T was computed: the same within float storage and
  // the micrometre.
  const TransportOperator op = build(0.02);
  const std::vector<Vec3> at{s_candidates.positions[1], s_candidates.positions.back()};
  const std::vector<Vec3> off{at[0] + Vec3(1e-6, 0, 0), at[1] + Vec3(0, -1e-6, 0)};
  const Eigen::MatrixXd stored = op.evaluate(at), computed = op.evaluate(off);
  for (std::size_t j = 0; j < at.size(); ++j) {
    const std::size_t c = j == 0 ? 1 : s_candidates.size() - 1;
    const Eigen::VectorXd column = op.matrix().denseColumn(c);
    EXPECT_EQ(stored.col(static_cast<Eigen::Index>(j)), column);
    EXPECT_LT((computed.col(static_cast<Eigen::Index>(j)) - column).cwiseAbs().maxCoeff(),
              1e-4 * column.maxCoeff());
  }
}

TEST_F(OperatorScene, EvaluateOnARangeOfSamplesIsThoseRowsOfTheWhole) {
  // What a room's refinement evaluates at every step: its rows alone, equal to the same rows of
  // the whole evaluation (dense and low-rank importance; a range inside room 1, one across the
  // rooms, one empty). Off-grid positions, one in each room, and two candidates (stored columns).
  std::size_t firstOfRoom1 = 0;
  while (s_samples[firstOfRoom1].room == 0) ++firstOfRoom1;
  const std::vector<Vec3> positions{Vec3(1.17, 1.43, 2.4), Vec3(5.31, 0.87, 2.45),
                                    s_candidates.positions[3], s_candidates.positions.back()};
  for (double tolerance : {0.0, OperatorSettings{}.importanceTolerance}) {
    const TransportOperator op = build(0.02, tolerance);
    if (tolerance > 0) {
      ASSERT_GT(op.stats().lowRankBlocks, 0u);  // the clipped low-rank products too
    }
    const Eigen::MatrixXd whole = op.evaluate(positions);
    ASSERT_GT(whole.minCoeff(), 0.0);  // each light reaches every sample, directly or not
    for (const auto& [first, last] :
         std::vector<std::pair<std::size_t, std::size_t>>{{firstOfRoom1 + 3, s_samples.size() - 2},
                                                          {firstOfRoom1 - 5, firstOfRoom1 + 7},
                                                          {4, 4}}) {
      const Eigen::MatrixXd part = op.evaluate(positions, first, last);
      ASSERT_EQ(part.rows(), static_cast<Eigen::Index>(last - first));
      ASSERT_EQ(part.cols(), whole.cols());
      if (part.size() == 0) continue;
      const auto rows = static_cast<Eigen::Index>(last - first);
      EXPECT_LE(
          (part - whole.middleRows(static_cast<Eigen::Index>(first), rows)).cwiseAbs().maxCoeff(),
          1e-12 * whole.maxCoeff())
          << "tolerance " << tolerance << ", samples " << first << " to " << last;
      EXPECT_LE((op.evaluateDirect(positions, first, last) -
                 op.evaluateDirect(positions).middleRows(static_cast<Eigen::Index>(first), rows))
                    .cwiseAbs()
                    .maxCoeff(),
                0.0);
    }
  }
}

TEST_F(OperatorScene, RoomOfIsTheNearestCandidatesRoom) {
  // The sweep outward through the candidates sorted by x against every candidate tried: the
  // nearest's room, the first in candidate order among equally near ones (a position halfway
  // between two candidates of different rooms, one over the doorway wall).
  const TransportOperator op = build(0.02);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> x(-1, 8.5), y(-1, 4), z(0, 3.5);
  std::vector<Vec3> positions{s_candidates.positions[0], s_candidates.positions.back(),
                              0.5 * (s_candidates.positions[s_candidates.roomStart[1] - 2] +
                                     s_candidates.positions[s_candidates.roomStart[1]])};
  for (int k = 0; k < 500; ++k) positions.emplace_back(x(random), y(random), z(random));
  for (const Vec3& p : positions) {
    std::size_t nearest = 0;
    for (std::size_t c = 1; c < s_candidates.size(); ++c)
      if ((s_candidates.positions[c] - p).squaredNorm() <
          (s_candidates.positions[nearest] - p).squaredNorm())
        nearest = c;
    EXPECT_EQ(op.roomOf(p), s_candidates.room[nearest]) << p.transpose();
  }
}

TEST_F(OperatorScene, NearCandidateColumnsInterpolateOnlyTheInterreflectedLight) {
  // What a room's refinement evaluates: at a candidate its column of T; inside a cell of the
  // ceiling layer the direct light exactly as evaluate() computes it and the interreflected
  // light within a few per cent of it; beside the layer's edge (a corner missing) the column
  // in full, as evaluate() gives it.
  const TransportOperator op = build(0.02);
  std::size_t firstOfRoom1 = 0;
  while (s_samples[firstOfRoom1].room == 0) ++firstOfRoom1;
  // All samples with lights in both rooms, and room 1's samples with its lights (a room's
  // refinement).
  for (const auto& [first, last] : std::vector<std::pair<std::size_t, std::size_t>>{
           {0, s_samples.size()}, {firstOfRoom1, s_samples.size()}}) {
    NearCandidateColumns near(op, first, last);
    const bool both = first == 0;
    const std::vector<Vec3> at{s_candidates.positions[2],
                               s_candidates.positions[s_candidates.roomStart[1] + 3]};
    EXPECT_LE((near.evaluate(at) - op.evaluate(at, first, last)).cwiseAbs().maxCoeff(),
              1e-12 * op.evaluate(at).maxCoeff());
    EXPECT_EQ(near.interpolated(), 2u);
    std::mt19937 random(11);
    std::uniform_real_distribution<double> unit(0, 1);
    std::vector<Vec3> inside;
    for (std::int32_t r = both ? 0 : 1; r < 2; ++r)
      for (int k = 0; k < 12; ++k) {
        // Within the room's ceiling layer: x0 + [0, 6 or 4) cells, y 0.3 + [0, 4) cells.
        const double x0 = r == 0 ? 0.3 : 4.42, cells = r == 0 ? 6 : 4;
        inside.emplace_back(x0 + 0.6 * cells * unit(random), 0.3 + 0.6 * 4 * unit(random), 2.5);
      }
    const Eigen::MatrixXd interpolated = near.evaluate(inside),
                          exact = op.evaluate(inside, first, last);
    const Eigen::MatrixXd direct = op.evaluateDirect(inside, first, last);
    EXPECT_EQ(near.interpolated(), 2u + inside.size());
    EXPECT_EQ(near.computed(), 0u);
    double worstIndirect = 0, worstColumn = 0;
    std::vector<double> columnErrors;
    for (Eigen::Index j = 0; j < exact.cols(); ++j) {
      const Eigen::VectorXd indirect = exact.col(j) - direct.col(j);
      const double difference = (interpolated.col(j) - exact.col(j)).cwiseAbs().maxCoeff();
      worstIndirect = std::max(worstIndirect, difference / indirect.maxCoeff());
      worstColumn = std::max(worstColumn, difference / exact.col(j).maxCoeff());
      columnErrors.push_back(difference / exact.col(j).maxCoeff());
    }
    std::nth_element(columnErrors.begin(), columnErrors.begin() + columnErrors.size() / 2,
                     columnErrors.end());
    const double median = columnErrors[columnErrors.size() / 2];
    std::cout << "  near-candidate columns, samples " << first << " to " << last
              << ": interreflected light within " << worstIndirect
              << " of its largest, columns within " << worstColumn << " of their peak (median "
              << median << ")\n";
    // Measured: columns within 0.87 % of their peak (median 0.16 %) with all samples, within
    // 3.7 % (median 0.19 %) on room 1's: the worst a light over the cupboard, whose column
    // peaks at 55 lx. The largest errors are where a light by a wall lights it brightly: the
    // corners, at other distances from the wall, give up to 22 % more or less of that part.
    EXPECT_LT(worstIndirect, 0.3);
    EXPECT_LT(worstColumn, 0.045);
    EXPECT_LT(median, 0.004);
    const std::vector<Vec3> edge{Vec3(0.2, 1.1, 2.5), Vec3(4.42 + 0.6 * 4 + 0.1, 1.5, 2.5)};
    EXPECT_LE((near.evaluate(edge) - op.evaluate(edge, first, last)).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(near.computed(), 2u);
  }
}

TEST_F(OperatorScene, BlockedProductsEqualDenseProducts) {
  const TransportOperator op = build(0.02);
  const Eigen::MatrixXd dense = op.matrix().dense();
  std::mt19937 random(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd x(static_cast<Eigen::Index>(s_candidates.size()));
  for (Eigen::Index k = 0; k < x.size(); ++k) x[k] = unit(random);
  const Eigen::VectorXd blocked = op.apply(x);
  EXPECT_LT((blocked - dense * x).cwiseAbs().maxCoeff(), 1e-5 * blocked.cwiseAbs().maxCoeff());
  EXPECT_EQ(op.stats().storedEntries,
            s_samples.size() * s_candidates.size());  // both rooms interact
}

TEST_F(OperatorScene, LowRankImportanceStaysWithinItsTolerance) {
  // The importance a sample has in the other room, kept as a basis of that room's nodes and the
  // sample's coefficients, against the dense W: per sample, the residual on the other room is at
  // most the tolerance times its norm there (area-weighted, W/√A), and T x moves by less than
  // the tolerance times its peak. At the default tolerance the ranks here reach the samples of
  // a room (48 and 34: every sample sees other surfaces through the doorway, and the blocks are
  // kept whole); 3e-2 truncates them to 43 and 33.
  const TransportOperator dense = build(0.02, 0.0);
  EXPECT_EQ(dense.stats().lowRankBlocks, 0u);
  const Hierarchy& h = s_model->hierarchy();
  for (const double tolerance : {OperatorSettings{}.importanceTolerance, 3e-2}) {
    const TransportOperator low = build(0.02, tolerance);
    EXPECT_GE(low.stats().lowRankBlocks, 2u);  // office → archive and archive → office, by clusters
    EXPECT_EQ(low.stats().importanceTolerance, tolerance);
    double worstShare = 0;
    for (std::size_t s = 0; s < s_samples.size(); ++s) {
      const Eigen::VectorXd wd = dense.importance(s), wl = low.importance(s);
      double norm2 = 0, residual2 = 0, within = 0;
      for (std::uint32_t q = 0; q < h.nodes().size(); ++q) {
        const double area = h.node(q).area;
        if (h.mesh().regions[h.node(q).region].room == s_samples[s].room) {
          within = std::max(within, std::abs(wl[q] - wd[q]));  // dense in both
          continue;
        }
        norm2 += wd[q] * wd[q] / area;
        residual2 += (wl[q] - wd[q]) * (wl[q] - wd[q]) / area;
      }
      EXPECT_EQ(within, 0.0) << "sample " << s;
      if (norm2 > 0) worstShare = std::max(worstShare, std::sqrt(residual2 / norm2));
    }
    // Float rounding of the basis and coefficients on top of the tolerance.
    EXPECT_LT(worstShare, tolerance * 1.01 + 1e-5);

    std::mt19937 random(5);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    double worstProduct = 0, worstColumn = 0;
    for (int trial = 0; trial < 4; ++trial) {
      Eigen::VectorXd x(static_cast<Eigen::Index>(s_candidates.size()));
      for (Eigen::Index k = 0; k < x.size(); ++k) x[k] = unit(random);
      const Eigen::VectorXd yd = dense.apply(x), yl = low.apply(x);
      worstProduct =
          std::max(worstProduct, (yl - yd).cwiseAbs().maxCoeff() / yd.cwiseAbs().maxCoeff());
    }
    for (std::size_t c = 0; c < s_candidates.size(); ++c) {
      const Eigen::VectorXd cd = dense.matrix().denseColumn(c), cl = low.matrix().denseColumn(c);
      for (Eigen::Index s = 0; s < cd.size(); ++s)
        worstColumn =
            std::max(worstColumn, std::abs(cl[s] - cd[s]) / std::max(cd[s], 1e-3 * cd.maxCoeff()));
    }
    std::cout << "  low-rank W at tolerance " << tolerance << ": ranks " << low.stats().lowRankTotal
              << " (at most " << low.stats().lowRankMost << "), W " << low.stats().importanceEntries
              << " entries, dense " << dense.stats().importanceEntries << "; worst residual share "
              << worstShare << "; T x worst " << worstProduct
              << " of its peak; columns worst relative " << worstColumn << "\n";
    // Measured: T x 2.9e-8 and 1.4e-5 of its peak; columns relative to max(E, 1e-3 × their
    // peak) 6.5e-7 and 0.96 %. (At 0.1 the columns reach 12 %: the bound is on norms, and a
    // column may fall on the part of a sample's importance that was cut.)
    EXPECT_LT(worstProduct, tolerance);
    EXPECT_LT(worstColumn, tolerance);
  }
}

}  // namespace
}  // namespace luxplan::transport

namespace luxplan::transport {
namespace {

TEST_F(OperatorScene, ImportanceSetAsideComesBackBitForBit) {
  // W (dense blocks and low-rank bases and coefficients: the default tolerance keeps both) goes
  // to an unnamed file and its memory is freed; T stays; read back, evaluate() and importance()
  // give exactly what they gave before.
  TransportOperator op = build(0.02);
  ASSERT_GE(op.stats().lowRankBlocks, 1u);
  const std::vector<Vec3> positions{Vec3(1.13, 1.41, 2.5), Vec3(5.02, 1.77, 2.5),
                                    Vec3(0.9, 1.0, 2.5)};
  const Eigen::MatrixXd before = op.evaluate(positions);
  const Eigen::VectorXd importanceBefore = op.importance(s_samples.size() - 1);
  const std::size_t bytes = op.importanceBytes();
  EXPECT_EQ(bytes, sizeof(float) * op.stats().importanceEntries);
  const Eigen::VectorXd x =
      Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(s_candidates.size()), 0.5, 1.5);
  const Eigen::VectorXd product = op.apply(x);

  // Where no file can be made (the directory would be below a file), W stays and says why.
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "luxplan" /
                                    ("ImportanceAside-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a-file") << "x";
  const std::filesystem::path nowhere = dir / "a-file" / "below";
  std::string reason;
  EXPECT_FALSE(op.setImportanceAside(nowhere, reason));
  EXPECT_NE(reason.find("a-file"), std::string::npos) << reason;
  EXPECT_FALSE(op.importanceAside());
  EXPECT_EQ(op.importanceBytes(), bytes);
  EXPECT_EQ(op.evaluate(positions), before);

  const std::filesystem::path place = dir / "aside";
  ASSERT_TRUE(op.setImportanceAside(place, reason)) << reason;
  EXPECT_TRUE(op.importanceAside());
  EXPECT_EQ(op.importanceBytes(), 0u);
  EXPECT_TRUE(std::filesystem::is_empty(place));  // unnamed: nothing is left if the process dies
  EXPECT_EQ(op.apply(x), product);                // T needs no W
  op.bringImportanceBack();
  EXPECT_FALSE(op.importanceAside());
  EXPECT_EQ(op.importanceBytes(), bytes);
  EXPECT_EQ(op.evaluate(positions), before);
  EXPECT_EQ(op.importance(s_samples.size() - 1), importanceBefore);

  // W does not change: the second time it is only freed, the file written the first time holds
  // it (so no directory is needed).
  ASSERT_TRUE(op.setImportanceAside(nowhere, reason)) << reason;
  EXPECT_EQ(op.importanceBytes(), 0u);
  op.bringImportanceBack();
  EXPECT_EQ(op.evaluate(positions), before);
  EXPECT_EQ(op.importance(s_samples.size() - 1), importanceBefore);
  std::filesystem::remove_all(dir);
}

TEST_F(OperatorScene, CacheHitInvalidationAndCorruption) {
  const TransportOperator op = build(0.02);
  const std::filesystem::path file = std::filesystem::path(::testing::TempDir()) / "luxplan" /
                                     ("operator-cache-" + std::to_string(::getpid())) / "T.luxop";
  op.save(file);
  OperatorSettings settings;
  settings.solidAngle = 0.02;
  std::string reason;
  // Hit: the same inputs load the same operator.
  const auto hit = TransportOperator::load(file, *s_model, s_samples, s_candidates, s_luminaire,
                                           settings, reason);
  ASSERT_TRUE(hit.has_value()) << reason;
  EXPECT_EQ(hit->matrix().data(), op.matrix().data());
  const Eigen::MatrixXd again = hit->evaluate(std::span(&s_candidates.positions[2], 1));
  EXPECT_LT((again.col(0) - op.matrix().denseColumn(2)).cwiseAbs().maxCoeff(),
            1e-4 * again.maxCoeff());

  // Any change of what T depends on misses.
  auto misses = [&](const RadiosityModel& model, std::vector<GatherPoint> samples,
                    CandidateSet candidates, CandidateLuminaire luminaire,
                    const OperatorSettings& s) {
    std::string why;
    const bool loaded = TransportOperator::load(file, model, std::move(samples),
                                                std::move(candidates), std::move(luminaire), s, why)
                            .has_value();
    return !loaded && why.find("key mismatch") != std::string::npos;
  };
  std::vector<GatherPoint> movedSample = s_samples;
  movedSample[5].position.x() += 0.01;
  EXPECT_TRUE(misses(*s_model, movedSample, s_candidates, s_luminaire, settings)) << "samples";
  CandidateSet movedCandidate = s_candidates;
  movedCandidate.positions[3].y() += 0.01;
  EXPECT_TRUE(misses(*s_model, s_samples, movedCandidate, s_luminaire, settings)) << "candidates";
  CandidateLuminaire brighter = s_luminaire;
  brighter.photometry =
      std::make_shared<const photometry::Photometry>(s_luminaire.photometry->scaled(1.01));
  EXPECT_TRUE(misses(*s_model, s_samples, s_candidates, brighter, settings)) << "photometry";
  CandidateLuminaire tilted = s_luminaire;
  tilted.aim = Vec3(0.1, 0, -1).normalized();
  EXPECT_TRUE(misses(*s_model, s_samples, s_candidates, tilted, settings)) << "aim";
  OperatorSettings coarser = settings;
  coarser.solidAngle = 0.05;
  EXPECT_TRUE(misses(*s_model, s_samples, s_candidates, s_luminaire, coarser))
      << "operator settings";
  {
    // Materials: the same plan with a darker floor.
    Scene darker = *s_scene;
    for (std::size_t t = 0; t < darker.triangleCount(); ++t)
      if (darker.faceRoles()[t] == SurfaceRole::Floor)
        darker.materials()[darker.faceMaterials()[t]].reflectance = 0.1;
    const RayCaster caster(darker);
    const RadiosityModel model(darker, caster, s_model->settings(), Progress::none());
    EXPECT_TRUE(misses(model, s_samples, s_candidates, s_luminaire, settings)) << "materials";
  }
  {
    // Geometry: the table moved by 5 cm.
    std::string plan = kTwoRoomPlan;
    const std::string table = "\"center\": [2.0, 1.4]";
    ASSERT_NE(plan.find(table), std::string::npos);
    plan.replace(plan.find(table), table.size(), "\"center\": [2.05, 1.4]");
    const auto planFile = file.parent_path() / "moved.plan.json";
    std::ofstream(planFile, std::ios::binary) << plan;
    Diagnostics diagnostics;
    const Scene moved = io::readPlan(planFile, diagnostics);
    const RayCaster caster(moved);
    const RadiosityModel model(moved, caster, s_model->settings(), Progress::none());
    EXPECT_TRUE(misses(model, s_samples, s_candidates, s_luminaire, settings)) << "geometry";
  }

  // A corrupt or truncated file is reported, never trusted.
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(std::filesystem::file_size(file) / 2));
    f.put('\x5a');
  }
  EXPECT_FALSE(TransportOperator::load(file, *s_model, s_samples, s_candidates, s_luminaire,
                                       settings, reason));
  EXPECT_NE(reason.find("checksum"), std::string::npos) << reason;
  std::filesystem::resize_file(file, std::filesystem::file_size(file) / 3);
  EXPECT_FALSE(TransportOperator::load(file, *s_model, s_samples, s_candidates, s_luminaire,
                                       settings, reason));
  EXPECT_NE(reason.find("truncated"), std::string::npos) << reason;
  std::filesystem::remove_all(file.parent_path());
}

TEST_F(OperatorScene, CorruptLowRankCacheIsRejected) {
  // Files whose checksum is right but whose low-rank blocks do not fit together (as a bug in
  // a writer would leave them) are rejected with a reason; so are files without them.
  const TransportOperator op = build(0.02);
  ASSERT_GT(op.stats().lowRankBlocks, 0u);
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "luxplan" /
                                    ("operator-low-rank-" + std::to_string(::getpid()));
  const std::filesystem::path file = dir / "T.luxop";
  op.save(file);
  OperatorSettings settings;
  const std::uint64_t key =
      TransportOperator::key(*s_model, s_samples, s_candidates, s_luminaire, settings);
  std::string reason;
  ASSERT_TRUE(TransportOperator::load(file, *s_model, s_samples, s_candidates, s_luminaire,
                                      settings, reason))
      << reason;
  const std::vector<std::string> names{
      "T.row_start",     "T.col_start",   "T.block_groups",  "T.block_offsets",  "T.data",
      "WT.row_start",    "WT.col_start",  "WT.block_groups", "WT.block_offsets", "WT.data",
      "WL.block_groups", "WL.block_rows", "WL.ranks",        "WL.basis",         "WL.coefficients",
      "node_order",      "stats"};
  // Rewrites the file with `edit` applied to copies of its arrays (all kept as raw bytes).
  auto rewritten = [&](const std::string& name, auto edit) {
    std::map<std::string, std::pair<ArrayType, std::vector<std::uint64_t>>> copies;
    {
      std::string why;
      const std::optional<OperatorFile> in = OperatorFile::open(file, key, why);
      EXPECT_TRUE(in.has_value()) << why;
      auto copy = [&](const std::string& n, ArrayType type, auto span) {
        std::vector<std::uint64_t> words((span.size_bytes() + 7) / 8);
        std::memcpy(words.data(), span.data(), span.size_bytes());
        words.push_back(span.size());
        copies[n] = {type, std::move(words)};
      };
      for (const std::string& n : names) {
        if (n.ends_with("data") || n == "WL.basis" || n == "WL.coefficients")
          copy(n, ArrayType::Float32, in->array<float>(n));
        else if (n == "stats")
          copy(n, ArrayType::Float64, in->array<double>(n));
        else if (n.ends_with("groups") || n == "node_order")
          copy(n, ArrayType::UInt32, in->array<std::uint32_t>(n));
        else
          copy(n, ArrayType::UInt64, in->array<std::uint64_t>(n));
      }
    }
    edit(copies);
    std::vector<ArrayView> arrays;
    for (auto& [n, c] : copies) {
      const std::uint64_t count = c.second.back();
      arrays.push_back({n, c.first, c.second.data(), count});
    }
    const std::filesystem::path out = dir / (name + ".luxop");
    writeOperatorFile(out, key, arrays);
    std::string why;
    const bool loaded =
        TransportOperator::load(out, *s_model, s_samples, s_candidates, s_luminaire, settings, why)
            .has_value();
    return loaded ? std::string("loaded") : why;
  };
  using Copies = std::map<std::string, std::pair<ArrayType, std::vector<std::uint64_t>>>;
  EXPECT_EQ(rewritten("same", [](Copies&) {}), "loaded");
  const std::string lowerRank = rewritten("rank", [](Copies& c) { c["WL.ranks"].second[0] -= 1; });
  EXPECT_NE(lowerRank.find("do not match the ranks"), std::string::npos) << lowerRank;
  const std::string tooHigh =
      rewritten("high", [](Copies& c) { c["WL.ranks"].second[0] = 1u << 20; });
  EXPECT_NE(tooHigh.find("above the block's size"), std::string::npos) << tooHigh;
  const std::string shorter =
      rewritten("short", [](Copies& c) { c["WL.basis"].second.back() -= 1; });
  EXPECT_NE(shorter.find("do not match the ranks"), std::string::npos) << shorter;
  const std::string shifted =
      rewritten("shifted", [](Copies& c) { c["WL.block_rows"].second[0] += 1; });
  EXPECT_NE(shifted.find("do not cover the nodes"), std::string::npos) << shifted;
  const std::string otherRoom = rewritten("other", [](Copies& c) {
    auto& groups = c["WL.block_groups"].second;  // two uint32 per block, packed in the words
    std::uint32_t pair[2];
    std::memcpy(pair, groups.data(), sizeof pair);
    std::swap(pair[0], pair[1]);  // the block's rows now lie outside its node group
    std::memcpy(groups.data(), pair, sizeof pair);
  });
  EXPECT_NE(otherRoom.find("do not cover the nodes"), std::string::npos) << otherRoom;
  const std::string dropped = rewritten("dropped", [](Copies& c) {
    c["WL.ranks"].second.back() =
        0;  // no low-rank blocks at all: importance between the rooms lost
    c["WL.block_groups"].second.back() = 0;
    c["WL.block_rows"].second.back() = 0;
    c["WL.basis"].second.back() = 0;
    c["WL.coefficients"].second.back() = 0;
  });
  EXPECT_NE(dropped.find("do not match the rooms"), std::string::npos) << dropped;
  const std::string absent = rewritten("absent", [](Copies& c) { c.erase("WL.basis"); });
  EXPECT_NE(absent.find("WL.basis"), std::string::npos) << absent;
  // The tolerance is part of the key.
  OperatorSettings looser = settings;
  looser.importanceTolerance = 1e-2;
  EXPECT_FALSE(TransportOperator::load(file, *s_model, s_samples, s_candidates, s_luminaire, looser,
                                       reason));
  EXPECT_NE(reason.find("key mismatch"), std::string::npos) << reason;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace luxplan::transport

namespace luxplan::transport {
namespace {

// On the apartment sample (nine rooms): random ceiling candidates against forward solves of one
// luminaire each. The operator keeps the samples of the candidate's room and its neighbours and
// the importance of nodes within neighbouring rooms, so what it drops is light that crosses two
// rooms: measured here.
TEST(OperatorApartment, RandomCandidatesMatchForwardSolves) {
  Diagnostics diagnostics;
  const io::Project project = io::loadProject(
      std::string(LUXPLAN_SOURCE_DIR) + "/data/apartment/apartment.luxplan.json", {}, diagnostics);
  const Scene& scene = project.scene;
  const RayCaster caster(scene);
  RadiositySettings rs;
  rs.tolerance = 1e-7;
  const RadiosityModel model(scene, caster, rs, Progress::none());
  std::vector<GatherPoint> samples;
  for (std::size_t r = 0; r < scene.rooms.size(); ++r)
    for (const Vec3& p :
         compliance::makeGrid(scene, static_cast<int>(r), project.settings, diagnostics).points)
      samples.push_back({p, Vec3(0, 0, 1), 1.0, static_cast<std::int32_t>(r)});
  const CandidateSet all = makeCandidates(scene, caster, CandidateSettings{}, Progress::none());
  // Eight random candidates, kept sorted by room.
  std::mt19937 random(11);
  std::vector<std::size_t> picks;
  std::uniform_int_distribution<std::size_t> pick(0, all.size() - 1);
  while (picks.size() < 8) picks.push_back(pick(random));
  std::sort(picks.begin(), picks.end());
  CandidateSet chosen;
  for (std::size_t r = 0; r <= scene.rooms.size(); ++r) {
    chosen.roomStart.push_back(chosen.size());
    if (r == scene.rooms.size()) break;
    for (std::size_t c : picks)
      if (all.room[c] == static_cast<std::int32_t>(r)) {
        chosen.positions.push_back(all.positions[c]);
        chosen.room.push_back(all.room[c]);
      }
  }
  CandidateLuminaire luminaire;
  luminaire.photometry = scene.luminaires.front().photometry;
  OperatorSettings exactLinks;
  exactLinks.solidAngle = 0;  // patch by patch, as the forward solve
  const TransportOperator op(model, samples, chosen, luminaire, exactLinks, Progress::none());

  std::vector<SamplePoint> points;
  for (const GatherPoint& s : samples) points.push_back({s.position, s.normal});
  double worstDirect = 0, worstTotal = 0, lostOutside = 0, total = 0;
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    const std::vector<Luminaire> one{luminaire.at(chosen.positions[c])};
    const std::vector<double> direct = directIlluminance(one, points, caster, Progress::none());
    const RadiositySolution solution = solveRadiosity(
        model, patchDirectIrradiance(model, one, Progress::none()), Progress::none());
    const std::vector<double> indirect =
        gatherIrradiance(model, solution, samples, Progress::none());
    const Eigen::VectorXd column = op.matrix().denseColumn(c);
    const Eigen::MatrixXd d = op.evaluateDirect(std::span(&chosen.positions[c], 1));
    double peak = 0;
    for (std::size_t s = 0; s < samples.size(); ++s) peak = std::max(peak, direct[s] + indirect[s]);
    for (std::size_t s = 0; s < samples.size(); ++s) {
      const double forward = direct[s] + indirect[s];
      total += forward;
      if (column[static_cast<Eigen::Index>(s)] == 0 && d(static_cast<Eigen::Index>(s), 0) == 0) {
        lostOutside += forward;  // a sample outside the stored blocks
        continue;
      }
      worstDirect = std::max(worstDirect, std::abs(d(static_cast<Eigen::Index>(s), 0) - direct[s]));
      worstTotal = std::max(worstTotal, std::abs(column[static_cast<Eigen::Index>(s)] - forward) /
                                            std::max(forward, 1e-3 * peak));
    }
  }
  std::cout << "  apartment, " << chosen.size() << " candidates × " << samples.size()
            << " samples: direct worst |ΔE| " << worstDirect
            << " lx; stored columns worst relative " << worstTotal
            << "; light at samples outside the stored blocks " << lostOutside / total
            << " of all\n";
  // Measured: 0.33 % at worst on the stored samples (light that crossed a second room), and
  // 0.41 % of the light lands on samples outside the stored blocks.
  EXPECT_EQ(worstDirect, 0.0);
  EXPECT_LT(worstTotal, 0.005);
  EXPECT_LT(lostOutside / total, 0.006);
}

}  // namespace
}  // namespace luxplan::transport

namespace luxplan::transport {
namespace {

// Six 3 m rooms in a row, each open to the next by a doorway: light from one end reaches the
// other only through five openings.
std::string roomRowPlan() {
  std::string rooms, openings;
  for (int k = 0; k < 6; ++k) {
    const double x = 3.12 * k;
    rooms += fmt::format(
        "{}{{\"name\": \"R{}\", \"type\": \"office\", \"polygon\": [[{}, 0], [{}, 0], [{}, 3], "
        "[{}, 3]]}}",
        k ? ",\n" : "", k, x, x + 3, x + 3, x);
    if (k > 0)
      openings += fmt::format(
          "{}{{\"type\": \"doorway\", \"rooms\": [\"R{}\", \"R{}\"], \"at\": [{}, 1.5], "
          "\"width\": 0.9, \"height\": 2.1}}",
          k > 1 ? ",\n" : "", k - 1, k, x - 0.06);
  }
  return fmt::format(
      R"({{"format": "luxplan-plan", "version": 1, "name": "Rooms in a row", "unit": "m",
  "defaults": {{"wall_thickness": 0.12, "room_height": 2.6}},
  "storeys": [{{"name": "Ground floor", "rooms": [{}], "openings": [{}]}}]}})",
      rooms, openings);
}

// The importance of each room's samples solved on its neighbourhood, grown until at most the
// bound of a stored room's importance leaves it, against the whole-model solve: the operator's
// entries agree to a few times the bound, and the far rooms are left out.
TEST(OperatorRoomRow, RoomLocalImportanceMatchesTheWholeModel) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "luxplan" /
                                    ("OperatorRoomRow-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "row.plan.json", std::ios::binary) << roomRowPlan();
  Diagnostics diagnostics;
  const Scene scene = io::readPlan(dir / "row.plan.json", diagnostics);
  ASSERT_EQ(scene.rooms.size(), 6u);
  const RayCaster caster(scene);
  RadiositySettings rs;
  rs.patchSize = 0.5;
  rs.tolerance = 1e-7;  // the solver's own error well below what is compared
  const RadiosityModel model(scene, caster, rs, Progress::none());
  std::vector<GatherPoint> samples;
  CandidateSet candidates;
  for (std::int32_t r = 0; r < 6; ++r) {
    candidates.roomStart.push_back(candidates.size());
    const double x0 = 3.12 * r;
    for (double x = x0 + 0.25; x < x0 + 3; x += 0.5)
      for (double y = 0.25; y < 3; y += 0.5)
        samples.push_back({Vec3(x, y, 0.8), Vec3(0, 0, 1), 1.0, r});
    for (double x = x0 + 0.5; x < x0 + 3; x += 1.0)
      for (double y = 0.5; y < 3; y += 1.0) {
        candidates.positions.emplace_back(x, y, 2.5);
        candidates.room.push_back(r);
      }
  }
  candidates.roomStart.push_back(candidates.size());
  candidates.spacing = 1.0;
  CandidateLuminaire luminaire;
  luminaire.photometry =
      std::make_shared<const photometry::Photometry>(photometry::Photometry::lambertian(1000));
  OperatorSettings whole, local;
  whole.neighbourhoodBound = 0;
  whole.importanceTolerance = local.importanceTolerance =
      0;  // dense W: the neighbourhood is all that differs
  local.neighbourhoodBound = 1e-3;
  const TransportOperator reference(model, samples, candidates, luminaire, whole, Progress::none());
  const TransportOperator op(model, samples, candidates, luminaire, local, Progress::none());
  EXPECT_EQ(reference.stats().neighbourhoodRoomsMost, 6u);
  EXPECT_DOUBLE_EQ(reference.stats().leavingImportance, 0.0);
  // Every room's batch reaches past its stored neighbours, but no batch needs the whole row.
  EXPECT_GT(op.stats().neighbourhoodRoomsMean, 3.0);
  EXPECT_LT(op.stats().neighbourhoodRoomsMost, 6u);
  EXPECT_LE(op.stats().leavingStoredMost, local.neighbourhoodBound);
  const Eigen::MatrixXd exact = reference.matrix().dense(), T = op.matrix().dense();
  double worst = 0;
  for (Eigen::Index c = 0; c < T.cols(); ++c) {
    const double peak = exact.col(c).maxCoeff();
    for (Eigen::Index s = 0; s < T.rows(); ++s)
      worst = std::max(worst, std::abs(T(s, c) - exact(s, c)) / std::max(exact(s, c), 1e-3 * peak));
  }
  std::cout << "  room row: rooms per neighbourhood " << op.stats().neighbourhoodRoomsMean
            << " (at most " << op.stats().neighbourhoodRoomsMost
            << "), stored room's share left at most " << op.stats().leavingStoredMost
            << ", entries against the whole model worst relative " << worst << "\n";
  // Measured: 4 rooms per neighbourhood (5 at most), entries within 2.0e-6. The error is what
  // left the rooms past the stored ones and would have come back; on the office floor sample,
  // whose corridor opens into every room, it is 2.4 times the bound (bench/locality_bench).
  EXPECT_LT(worst, 5 * local.neighbourhoodBound);
}

}  // namespace
}  // namespace luxplan::transport
