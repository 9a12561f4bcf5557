// SPDX-License-Identifier: MIT
// The dense reference radiosity against closed form, and hierarchical radiosity against the
// reference on a furnished two-room plan whose second room is lit only through a doorway.
#include "luxplan/transport/reference_radiosity.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "../check_failure.h"
#include "luxplan/core/error.h"
#include "luxplan/io/plan_reader.h"
#include "luxplan/transport/direct_light.h"
#include "luxplan/transport/radiosity.h"
#include "scene_builders.h"

namespace luxplan::transport {
namespace {

using luxplan::testing::kCheckFailed;

using luxplan::testing::addQuad;
using luxplan::testing::boxRoom;
using luxplan::testing::kTwoRoomPlan;
using luxplan::testing::makeLuminaire;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double maximum(const std::vector<double>& v) {
  return v.empty() ? 0 : *std::max_element(v.begin(), v.end());
}

std::vector<double> scaled(std::vector<double> v, double f) {
  for (double& x : v) x *= f;
  return v;
}

void record(const std::string& key, double value) {
  ::testing::Test::RecordProperty(key, std::to_string(value));
  std::cout << "  " << key << " = " << value << "\n";
}

TEST(ReferenceRadiosity, RowsSumToOneInAClosedRoom) {
  const Scene scene = boxRoom(4, 3, 2.6, 0.5);
  const RayCaster caster(scene);
  const PatchMesh mesh = buildPatchMesh(scene, PatchMeshSettings{0.5}, Progress::none());
  const ReferenceRadiosity reference(mesh, caster, 16, Progress::none());
  const std::vector<double> sums = reference.rowSums();
  double worst = 0, mean = 0, area = 0;
  for (std::size_t p = 0; p < sums.size(); ++p) {
    worst = std::max(worst, std::abs(sums[p] - 1));
    mean += mesh.area(p) * sums[p];
    area += mesh.area(p);
  }
  mean /= area;
  record("patches", static_cast<double>(mesh.patchCount()));
  record("row_sum_area_mean", mean);
  record("row_sum_max_error", worst);
  // Nothing escapes a closed room, so Σ_j F_ij = 1 but for quadrature error: the closed-form
  // inner integral is exact, the outer one (16 samples, up to 256 on near pairs): measured
  // area mean 1.0002 and worst patch 2.4e-3 (1.00006 and 3.5e-4 with 64 samples).
  EXPECT_NEAR(mean, 1.0, 1e-3);
  EXPECT_LT(worst, 5e-3);
}

TEST(ReferenceRadiosity, OpposedParallelUnitSquares) {
  Scene scene;
  addQuad(scene, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, SurfaceRole::Floor);
  addQuad(scene, {0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}, SurfaceRole::Ceiling);
  const RayCaster caster(scene);
  const PatchMesh mesh = buildPatchMesh(scene, PatchMeshSettings{0.1}, Progress::none());
  const ReferenceRadiosity reference(mesh, caster, 64, Progress::none());
  // A_floor F_floor→ceiling, with A_floor = 1 m².
  double f = 0;
  for (std::size_t i = 0; i < mesh.patchCount(); ++i)
    for (std::size_t j = 0; j < mesh.patchCount(); ++j)
      if (mesh.regions[mesh.patchRegion[i]].role == SurfaceRole::Floor &&
          mesh.regions[mesh.patchRegion[j]].role == SurfaceRole::Ceiling)
        f += mesh.area(i) * reference.formFactor(i, j);
  record("form_factor", f);
  record("relative_error", f / 0.19982 - 1);
  // Closed form (Hottel): 0.19982 (to 5 digits). Patches of 0.1 m at 1 m: the point kernel is
  // within (0.06 m / 1 m)² of the closed form and the pairs average it out, far below 0.2 %.
  EXPECT_NEAR(f, 0.19982, 0.002 * 0.19982);
}

TEST(ReferenceRadiosity, RefusesLargeMeshesAndBadSampleCounts) {
  const Scene scene = boxRoom(4, 3, 2.6, 0.5);
  const RayCaster caster(scene);
  const PatchMesh mesh = buildPatchMesh(scene, PatchMeshSettings{0.5}, Progress::none());
  EXPECT_DEATH(ReferenceRadiosity(mesh, caster, 10, Progress::none()), kCheckFailed);
  PatchMesh large = mesh;
  while (large.patchCount() <= ReferenceRadiosity::kMaxPatches) {
    large.triangles.insert(large.triangles.end(), mesh.triangles.begin(), mesh.triangles.end());
    large.patchRegion.insert(large.patchRegion.end(), mesh.patchRegion.begin(),
                             mesh.patchRegion.end());
  }
  EXPECT_THROW(ReferenceRadiosity(large, caster, 4, Progress::none()), Error);
  const ReferenceCost cost = referenceCost(3000, 64);
  EXPECT_EQ(cost.pairs, 3000u * 2999u / 2);
  EXPECT_EQ(cost.maxRays, cost.pairs * 64);
}

constexpr double kProbeSpacing = 0.3;  // m
constexpr double kWorkPlane = 0.8;     // m
constexpr double kBorder = 0.5;        // m: EN 12464-1's border band, outside the evaluated area
constexpr int kReferencePairs = 16;    // outer samples (and rays) per patch pair
constexpr int kReferenceGatherSamples = 64;

// A reference solution on one patch mesh: the form factors, and the indirect irradiance at the
// probes for the luminaires (which depend on the mesh only).
struct ReferenceRun {
  std::unique_ptr<PatchMesh> mesh;
  std::unique_ptr<ReferenceRadiosity> reference;
  std::vector<double> indirect;  // lx, per probe
};

struct HrErrors {
  double indirectMax = 0, indirectMedian = 0, totalMax = 0, totalMedian = 0;
  double totalMaxInner = 0;   ///< over probes at least 0.5 m from the walls
  Vec3 worst = Vec3::Zero();  ///< the probe of totalMax
  double indirectMedianSecondRoom = 0;
  std::size_t links = 0, patches = 0;
};

class TwoRoomScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One directory per process: ctest -j runs this suite's tests in parallel processes, and a
    // shared file could be read while another process rewrites it.
    const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "luxplan" /
                                      ("TwoRoomScene-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "two_rooms.plan.json", std::ios::binary) << kTwoRoomPlan;
    Diagnostics diagnostics;
    s_scene = std::make_unique<Scene>(io::readPlan(dir / "two_rooms.plan.json", diagnostics));
    s_caster = std::make_unique<RayCaster>(*s_scene);
    const std::filesystem::path ldt =
        std::filesystem::path(LUXPLAN_SHARED_DATA_DIR) / "ldt" / "sample_05.ldt";
    s_luminaires = {makeLuminaire(photometry::readFile(ldt).scaled(3.0), {1.2, 1.5, 2.55}),
                    makeLuminaire(photometry::Photometry::isotropic(2500), {3.0, 1.6, 2.2})};
    // Work-plane probes on a 0.3 m grid in both rooms, outside the cupboard.
    s_probes.clear();
    for (std::size_t r = 0; r < s_scene->rooms.size(); ++r) {
      Eigen::AlignedBox2d box;
      for (const Vec2& p : s_scene->rooms[r].footprint) box.extend(p);
      const int nx = static_cast<int>(std::round(box.sizes().x() / kProbeSpacing));
      const int ny = static_cast<int>(std::round(box.sizes().y() / kProbeSpacing));
      for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
          const Vec2 p =
              box.min() + Vec2((i + 0.5) * box.sizes().x() / nx, (j + 0.5) * box.sizes().y() / ny);
          if (p.x() > 5.95 && p.y() > 2.42) continue;  // inside the cupboard
          GatherPoint probe;                           // the default oracle area
          probe.position = Vec3(p.x(), p.y(), kWorkPlane);
          probe.normal = Vec3(0, 0, 1);
          probe.room = static_cast<std::int32_t>(r);
          s_probes.push_back(probe);
        }
    }
    std::vector<SamplePoint> samples;
    for (const GatherPoint& g : s_probes) samples.push_back({g.position, g.normal});
    s_probeDirect = directIlluminance(s_luminaires, samples, *s_caster, Progress::none());
  }

  static void TearDownTestSuite() {
    s_runs.clear();
    s_caster.reset();
    s_scene.reset();
  }

  // The reference on the model's own patch mesh, computed once per distinct mesh.
  static const ReferenceRun& referenceFor(const RadiosityModel& model,
                                          Progress& progress = Progress::none()) {
    const PatchMesh& m = model.mesh();
    for (const ReferenceRun& run : s_runs)
      if (run.mesh->vertices == m.vertices && run.mesh->triangles == m.triangles) return run;
    const auto start = Clock::now();
    ReferenceRun run;
    run.mesh = std::make_unique<PatchMesh>(m);
    run.reference =
        std::make_unique<ReferenceRadiosity>(*run.mesh, *s_caster, kReferencePairs, progress);
    const ReferenceSolution solution =
        run.reference->solve(patchDirectIrradiance(model, s_luminaires, progress));
    EXPECT_TRUE(solution.converged);
    const auto gatherStart = Clock::now();
    std::uint64_t gatherRays = 0;
    run.indirect = run.reference->gather(solution.radiosity, s_probes, kReferenceGatherSamples,
                                         progress, &gatherRays);
    std::cout << "  reference on " << m.patchCount() << " patches: form factors "
              << run.reference->rays() << " rays, " << run.reference->formFactorSeconds() << " s; "
              << solution.iterations << " sweeps; gather " << gatherRays << " rays, "
              << seconds(gatherStart) << " s; total " << seconds(start) << " s\n";
    s_runs.push_back(std::move(run));
    return s_runs.back();
  }

  // HR (patch direct, solve, gather) against the reference on the same mesh, over all probes.
  static HrErrors compare(const RadiositySettings& settings) {
    const auto start = Clock::now();
    const RadiosityModel model(*s_scene, *s_caster, settings, Progress::none());
    const LightAdaptiveResult adaptive =
        solveAndGatherForLight(model, patchDirectIrradiance(model, s_luminaires, Progress::none()),
                               s_probes, s_probeDirect, Progress::none());
    EXPECT_TRUE(adaptive.solution.converged);
    const LightRefinementStats& refined = adaptive.refinement;
    const std::vector<double>& indirect = adaptive.irradiance;
    const double hrSeconds = seconds(start);
    const ReferenceRun& ref = referenceFor(model);
    std::vector<double> indirectError, totalError, innerError, secondRoom;
    std::size_t worst = 0;
    for (std::size_t k = 0; k < s_probes.size(); ++k) {
      const double difference = std::abs(indirect[k] - ref.indirect[k]);
      indirectError.push_back(difference / ref.indirect[k]);
      totalError.push_back(difference / (s_probeDirect[k] + ref.indirect[k]));
      if (totalError[k] > totalError[worst]) worst = k;
      if (s_probes[k].room == 1) secondRoom.push_back(indirectError.back());
      const Room& room = s_scene->rooms[static_cast<std::size_t>(s_probes[k].room)];
      if (distanceToBoundary(room.footprint, s_probes[k].position.head<2>()) >= kBorder)
        innerError.push_back(totalError[k]);
    }
    HrErrors e{maximum(indirectError), median(indirectError), maximum(totalError),
               median(totalError),     maximum(innerError),   s_probes[worst].position,
               median(secondRoom),     refined.links,         model.mesh().patchCount()};
    std::cout << "  HR patch " << settings.patchSize << " m, eps " << settings.epsilon << ": "
              << e.patches << " patches, " << model.links().size() << " links, " << e.links
              << " after " << refined.passes << " light passes (" << refined.splitLinks
              << " split), " << hrSeconds << " s; indirect error max " << e.indirectMax
              << " median " << e.indirectMedian << " (second room median "
              << e.indirectMedianSecondRoom << "), total error max " << e.totalMax << " (at "
              << e.worst.transpose() << ") median " << e.totalMedian << ", max at least " << kBorder
              << " m from the walls " << e.totalMaxInner << "\n";
    return e;
  }

  static std::unique_ptr<Scene> s_scene;
  static std::unique_ptr<RayCaster> s_caster;
  static std::vector<Luminaire> s_luminaires;
  static std::vector<GatherPoint> s_probes;
  static std::vector<double> s_probeDirect;
  static std::vector<ReferenceRun> s_runs;
};

std::unique_ptr<Scene> TwoRoomScene::s_scene;
std::unique_ptr<RayCaster> TwoRoomScene::s_caster;
std::vector<Luminaire> TwoRoomScene::s_luminaires;
std::vector<GatherPoint> TwoRoomScene::s_probes;
std::vector<double> TwoRoomScene::s_probeDirect;
std::vector<ReferenceRun> TwoRoomScene::s_runs;

constexpr double kKeyPatchSize = 0.4;  // m: about 1,800 patches

TEST_F(TwoRoomScene, RoomsExchangeLightOnlyThroughAnOpening) {
  const RadiositySettings settings{.patchSize = 0.8};
  const RadiosityModel withDoor(*s_scene, *s_caster, settings, Progress::none());
  EXPECT_TRUE(withDoor.roomsMayInteract(0, 1));
  // The same plan without the doorway: neighbours by outline, but no ray passes the wall.
  std::string plan = kTwoRoomPlan;
  const std::size_t from = plan.find("\"openings\"");
  const std::size_t to = plan.find("\"furniture\"");
  ASSERT_NE(from, std::string::npos);
  plan.erase(from, to - from);
  const std::filesystem::path file = std::filesystem::path(::testing::TempDir()) / "luxplan" /
                                     ("closed-wall-" + std::to_string(::getpid()) + ".plan.json");
  std::ofstream(file, std::ios::binary) << plan;
  Diagnostics diagnostics;
  const Scene closed = io::readPlan(file, diagnostics);
  const RayCaster caster(closed);
  const RadiosityModel model(closed, caster, settings, Progress::none());
  EXPECT_FALSE(model.roomsMayInteract(0, 1));
  for (const Link& link : model.links()) {
    const auto& regions = model.mesh().regions;
    EXPECT_EQ(regions[model.hierarchy().node(link.a).region].room,
              regions[model.hierarchy().node(link.b).region].room);
  }
  std::filesystem::remove(file);
}

TEST_F(TwoRoomScene, SecondRoomIsLitThroughTheDoorwayOnly) {
  ASSERT_EQ(s_scene->rooms.size(), 2u);
  double directFirst = 0, directSecond = 0;
  std::size_t first = 0, second = 0;
  for (std::size_t k = 0; k < s_probes.size(); ++k) {
    const bool inFirst = s_probes[k].room == 0;
    (inFirst ? directFirst : directSecond) += s_probeDirect[k];
    ++(inFirst ? first : second);
  }
  record("probes_first_room", static_cast<double>(first));
  record("probes_second_room", static_cast<double>(second));
  record("mean_direct_first_room_lx", directFirst / static_cast<double>(first));
  record("mean_direct_second_room_lx", directSecond / static_cast<double>(second));
  EXPECT_GT(first, 100u);
  EXPECT_GT(second, 60u);
  // Through the doorway a few probes of the second room see a luminaire, most see none.
  EXPECT_LT(directSecond / static_cast<double>(second),
            0.1 * directFirst / static_cast<double>(first));
}

TEST_F(TwoRoomScene, HierarchicalMatchesTheDenseReference) {
  RadiositySettings settings;
  settings.patchSize = kKeyPatchSize;
  const HrErrors e = compare(settings);
  record("patches", static_cast<double>(e.patches));
  record("links", static_cast<double>(e.links));
  record("indirect_error_max", e.indirectMax);
  record("indirect_error_median", e.indirectMedian);
  record("indirect_error_median_second_room", e.indirectMedianSecondRoom);
  record("total_error_max", e.totalMax);
  record("total_error_median", e.totalMedian);
  record("total_error_max_beyond_border", e.totalMaxInner);
  ASSERT_LE(e.patches, ReferenceRadiosity::kMaxPatches);
  // Issue 3 asks for HR within 2 % of the dense reference at every work-plane probe. Measured
  // at default settings (links and gather refined for this lighting, ε_light 0.0015 m²):
  // median 0.56 %, worst 1.91 % at (4.87, 0.75), 0.75 m into the room lit only through its
  // door, so beyond EN 12464-1's 0.5 m border band too. The reference's own error is below
  // 0.1 % on average and 0.7 % at the worst probe (16 → 256 outer samples, 64 → 256 gather
  // samples). Until the node kernel gave no light to a point behind its node (FZK-Haus's
  // rafters, see docs/radiosity.md) the worst was 1.73 % and 1.31 % beyond the band: that
  // light, which the reference never gives, had offset an underestimate elsewhere.
  EXPECT_LT(e.totalMedian, 0.006);
  EXPECT_LT(e.totalMaxInner, 0.02);
  EXPECT_LT(e.totalMax, 0.02);
}

TEST_F(TwoRoomScene, RefinementForTheLightReducesTheWorstError) {
  // Light-independent links alone (what the transport operator keeps for every candidate):
  // 3.6 % at worst, in the room lit through its door, whose light is all interreflected.
  RadiositySettings settings;
  settings.patchSize = kKeyPatchSize;
  settings.lightPasses = 0;
  const HrErrors independent = compare(settings);
  settings.lightPasses = 1;
  const HrErrors refined = compare(settings);
  record("light_independent_total_error_max", independent.totalMax);
  record("light_independent_links", static_cast<double>(independent.links));
  record("refined_links", static_cast<double>(refined.links));
  EXPECT_GT(independent.totalMax, 0.03);
  EXPECT_LT(refined.totalMax, 0.6 * independent.totalMax);
  EXPECT_GT(refined.links, independent.links);
}

TEST_F(TwoRoomScene, LinksRefinedForALightingServeItsScaledCopyAndLightingsHalfAnOctaveCoarser) {
  RadiositySettings settings;
  settings.patchSize = kKeyPatchSize;
  const RadiosityModel model(*s_scene, *s_caster, settings, Progress::none());
  const std::vector<double> direct = patchDirectIrradiance(model, s_luminaires, Progress::none());
  LightRefinementCache cache;
  const LightAdaptiveResult first =
      solveAndGatherForLight(model, direct, s_probes, s_probeDirect, Progress::none(), &cache);
  EXPECT_EQ(cache.hits, 0);
  ASSERT_TRUE(cache.links.has_value());
  EXPECT_EQ(cache.links->links.size(), first.refinement.links);

  // The same lamps 5 % brighter, as a design's calibration makes them: the same rounded shares,
  // so the links come from the cache; a fresh refinement makes the same ones, and the light is
  // 5 % more at every probe (the solve is linear, its stop relative).
  const std::vector<double> brighterProbes = scaled(s_probeDirect, 1.05);
  const LightAdaptiveResult again = solveAndGatherForLight(
      model, scaled(direct, 1.05), s_probes, brighterProbes, Progress::none(), &cache);
  EXPECT_EQ(cache.hits, 1);
  EXPECT_EQ(cache.gather.hits, 1);  // the final gather's weights served too
  EXPECT_LT(again.gatherRays, first.gatherRays);
  const LightAdaptiveResult fresh = solveAndGatherForLight(model, scaled(direct, 1.05), s_probes,
                                                           brighterProbes, Progress::none());
  EXPECT_EQ(again.refinement.links, fresh.refinement.links);
  EXPECT_EQ(again.refinement.splitLinks, fresh.refinement.splitLinks);
  for (std::size_t k = 0; k < s_probes.size(); ++k) {
    EXPECT_NEAR(again.irradiance[k], 1.05 * first.irradiance[k], 1e-9 * first.irradiance[k]) << k;
    EXPECT_NEAR(again.irradiance[k], fresh.irradiance[k], 1e-5 * fresh.irradiance[k]) << k;
  }

  // More direct light at the probes lowers their share of interreflected light. The first factor
  // whose own refinement rounds a share down, by at most half an octave in every room:
  const std::vector<double> shares = cache.shares;
  double factor = 0;
  for (double f : {1.1, 1.2, 1.3, 1.4, 1.5, 1.6}) {
    LightRefinementCache own;
    solveAndGatherForLight(model, direct, s_probes, scaled(s_probeDirect, f), Progress::none(),
                           &own);
    bool within = own.shares.size() == shares.size() && own.shares != shares;
    for (std::size_t k = 0; within && k < shares.size(); ++k)
      within = own.shares[k] <= shares[k] && shares[k] <= std::sqrt(2.0) * own.shares[k];
    if (within) {
      factor = f;
      break;
    }
  }
  ASSERT_GT(factor, 0);
  // Served by the kept links, and by the gather's weights at the kept shares' oracle: the first
  // lighting's interreflected light, bit for bit (the same solution gathered the same way).
  const LightAdaptiveResult served = solveAndGatherForLight(
      model, direct, s_probes, scaled(s_probeDirect, factor), Progress::none(), &cache);
  EXPECT_EQ(cache.hits, 2);
  EXPECT_EQ(cache.shares, shares);
  EXPECT_EQ(cache.gather.hits, 2);
  EXPECT_EQ(served.refinement.links, first.refinement.links);
  EXPECT_EQ(served.irradiance, first.irradiance);
  // A fresh refinement for it is coarser where the share fell: the light differs by what the
  // finer links resolve.
  const LightAdaptiveResult coarser = solveAndGatherForLight(
      model, direct, s_probes, scaled(s_probeDirect, factor), Progress::none());
  EXPECT_LT(coarser.refinement.links, served.refinement.links);
  double worst = 0;
  for (std::size_t k = 0; k < s_probes.size(); ++k)
    worst = std::max(
        worst, std::abs(served.irradiance[k] - coarser.irradiance[k]) / coarser.irradiance[k]);
  record("kept_links_coarser_lighting_factor", factor);
  record("kept_links_coarser_lighting_difference_max", worst);
  EXPECT_LT(worst, 0.01);

  // Direct light 8 times stronger at the probes leaves under an eighth of the share of
  // interreflected light, more than half an octave less: other rounded shares, refined anew and
  // stored.
  solveAndGatherForLight(model, direct, s_probes, scaled(s_probeDirect, 8.0), Progress::none(),
                         &cache);
  EXPECT_EQ(cache.hits, 2);
  EXPECT_NE(cache.shares, shares);
}

TEST_F(TwoRoomScene, LightCacheSetAsideComesBackBitForBit) {
  // Two caches of the same lighting (the refined links, the final gather's weights and the
  // patches' direct light); one is set aside in a file and read back, as a design does around
  // its search. Both then serve the lighting 5 % brighter, with the same light to the bit.
  RadiositySettings settings;
  settings.patchSize = kKeyPatchSize;
  const RadiosityModel model(*s_scene, *s_caster, settings, Progress::none());
  LightRefinementCache kept, aside;
  for (LightRefinementCache* cache : {&kept, &aside})
    solveAndGatherForLight(
        model, patchDirectIrradiance(model, s_luminaires, Progress::none(), &cache->direct),
        s_probes, s_probeDirect, Progress::none(), cache);
  ASSERT_TRUE(aside.links.has_value());
  ASSERT_FALSE(aside.gather.chunks.empty());
  ASSERT_FALSE(aside.direct.parts.empty());
  const std::size_t bytes = aside.largeBytes();
  EXPECT_GT(bytes, aside.links->links.size() * sizeof(Link));

  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "luxplan" /
                                    ("LightCacheAside-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::string reason;
  ASSERT_TRUE(aside.setAside(dir, reason)) << reason;
  EXPECT_TRUE(aside.isAside());
  EXPECT_EQ(aside.largeBytes(), 0u);
  EXPECT_TRUE(std::filesystem::is_empty(dir));  // an unnamed file
  aside.bringBack();
  EXPECT_FALSE(aside.isAside());
  EXPECT_EQ(aside.largeBytes(), bytes);

  std::vector<Luminaire> brighter = s_luminaires;
  for (Luminaire& l : brighter)
    l.photometry = std::make_shared<const photometry::Photometry>(l.photometry->scaled(1.05));
  std::vector<std::vector<double>> light;
  for (LightRefinementCache* cache : {&kept, &aside}) {
    const std::vector<double> direct =
        patchDirectIrradiance(model, brighter, Progress::none(), &cache->direct);
    light.push_back(direct);
    light.push_back(solveAndGatherForLight(model, direct, s_probes, scaled(s_probeDirect, 1.05),
                                           Progress::none(), cache)
                        .irradiance);
  }
  EXPECT_EQ(aside.hits, 1);
  EXPECT_EQ(aside.gather.hits, 1);
  EXPECT_EQ(aside.direct.hits, kept.direct.hits);
  EXPECT_GT(aside.direct.hits, 0);
  EXPECT_EQ(light[2], light[0]);  // the patches' direct light
  EXPECT_EQ(light[3], light[1]);  // the probes' interreflected light

  // Where no file can be made, everything stays and says why.
  std::ofstream(dir / "a-file") << "x";
  EXPECT_FALSE(aside.setAside(dir / "a-file" / "below", reason));
  EXPECT_NE(reason.find("a-file"), std::string::npos) << reason;
  EXPECT_FALSE(aside.isAside());
  EXPECT_EQ(aside.largeBytes(), bytes);
  std::filesystem::remove_all(dir);
}

TEST_F(TwoRoomScene, DirectLightOfScaledLuminairesComesFromTheKeptParts) {
  RadiositySettings settings;
  settings.patchSize = kKeyPatchSize;
  const RadiosityModel model(*s_scene, *s_caster, settings, Progress::none());
  auto near = [](const std::vector<double>& a, const std::vector<double>& b) {
    double most = 0, worst = 0;
    for (std::size_t p = 0; p < a.size(); ++p) {
      most = std::max(most, std::abs(b[p]));
      worst = std::max(worst, std::abs(a[p] - b[p]));
    }
    return a.size() == b.size() && most > 0 && worst <= 1e-12 * most;
  };
  auto scaled = [](std::vector<Luminaire> lamps, std::vector<double> f) {
    for (std::size_t j = 0; j < lamps.size(); ++j)
      lamps[j].photometry =
          std::make_shared<const photometry::Photometry>(lamps[j].photometry->scaled(f[j]));
    return lamps;
  };
  DirectLightCache cache;
  EXPECT_TRUE(near(patchDirectIrradiance(model, s_luminaires, Progress::none(), &cache),
                   patchDirectIrradiance(model, s_luminaires, Progress::none())));
  EXPECT_EQ(cache.hits, 0);
  ASSERT_FALSE(cache.parts.empty());

  // Both lamps 5 % brighter, as a design's calibration scales them: every part scaled, no ray.
  const std::vector<Luminaire> brighter = scaled(s_luminaires, {1.05, 1.05});
  const int parts = static_cast<int>(cache.parts.size());
  EXPECT_TRUE(near(patchDirectIrradiance(model, brighter, Progress::none(), &cache),
                   patchDirectIrradiance(model, brighter, Progress::none())));
  EXPECT_EQ(cache.hits, parts);

  // Each lamp by another factor, one lamp moved, one lamp turned: whatever is served, the light
  // is a fresh computation's.
  const std::vector<Luminaire> uneven = scaled(brighter, {1.1, 0.9});
  EXPECT_TRUE(near(patchDirectIrradiance(model, uneven, Progress::none(), &cache),
                   patchDirectIrradiance(model, uneven, Progress::none())));
  std::vector<Luminaire> moved = uneven;
  moved[0].position += Vec3(0.3, 0, 0);
  EXPECT_TRUE(near(patchDirectIrradiance(model, moved, Progress::none(), &cache),
                   patchDirectIrradiance(model, moved, Progress::none())));
  std::vector<Luminaire> turned = moved;
  turned[0].spinDeg += 30;
  turned[0].aim = Vec3(0.3, 0, -1).normalized();
  EXPECT_TRUE(near(patchDirectIrradiance(model, turned, Progress::none(), &cache),
                   patchDirectIrradiance(model, turned, Progress::none())));

  // A lamp added in the archive, first in the list, as a design gives a room more lights: the
  // office lamps' parts are served (matched by place, not index), the new lamp's are cast.
  std::vector<Luminaire> added = turned;
  added.insert(added.begin(),
               makeLuminaire(photometry::Photometry::isotropic(1500), {5.6, 1.5, 2.2}));
  const int before = cache.hits;
  EXPECT_TRUE(near(patchDirectIrradiance(model, added, Progress::none(), &cache),
                   patchDirectIrradiance(model, added, Progress::none())));
  EXPECT_GT(cache.hits, before);
  // The archive's lamp taken out again: the office lamps alone, served.
  const int withAdded = cache.hits;
  EXPECT_TRUE(near(patchDirectIrradiance(model, turned, Progress::none(), &cache),
                   patchDirectIrradiance(model, turned, Progress::none())));
  EXPECT_GT(cache.hits, withAdded);
}

TEST_F(TwoRoomScene, AGatherKeptAsWeightsServesASolutionDarkWhereItWasDark) {
  RadiositySettings settings;
  settings.patchSize = kKeyPatchSize;
  const RadiosityModel model(*s_scene, *s_caster, settings, Progress::none());
  const RadiositySolution lit = solveRadiosity(
      model, patchDirectIrradiance(model, s_luminaires, Progress::none()), Progress::none());
  const std::vector<GatherPoint> points(s_probes.begin(), s_probes.end());
  const std::vector<double> walked = gatherIrradiance(model, lit, points, Progress::none());
  GatherCache cache;
  std::uint64_t rays = 0;
  EXPECT_EQ(gatherIrradiance(model, lit, points, Progress::none(), &rays, &cache), walked);
  EXPECT_GT(rays, 0u);
  EXPECT_EQ(cache.hits, 0);

  // 5 % brighter: from the weights, without a ray, bit for bit what the walk gives.
  RadiositySolution brighter = lit;
  for (double& b : brighter.radiosity) b *= 1.05;
  EXPECT_EQ(gatherIrradiance(model, brighter, points, Progress::none(), &rays, &cache),
            gatherIrradiance(model, brighter, points, Progress::none()));
  EXPECT_EQ(rays, 0u);
  EXPECT_EQ(cache.hits, 1);

  // Every other surface dark (its nodes' radiosity 0): dark where the lit one was dark, so
  // served, and the dark surfaces add nothing.
  RadiositySolution half = lit;
  const Hierarchy& h = model.hierarchy();
  for (std::uint32_t n = 0; n < h.nodes().size(); ++n)
    if (h.node(n).region % 2 == 0) half.radiosity[n] = 0;
  const std::vector<double> halfWalked = gatherIrradiance(model, half, points, Progress::none());
  EXPECT_EQ(gatherIrradiance(model, half, points, Progress::none(), &rays, &cache), halfWalked);
  EXPECT_EQ(cache.hits, 2);
  double lost = 0;
  for (std::size_t k = 0; k < points.size(); ++k) lost += walked[k] - halfWalked[k];
  EXPECT_GT(lost, 0.1 * std::accumulate(walked.begin(), walked.end(), 0.0));

  // Stored from the half-dark solution, the weights skip those surfaces: the lit one is walked.
  GatherCache halfCache;
  gatherIrradiance(model, half, points, Progress::none(), nullptr, &halfCache);
  EXPECT_EQ(gatherIrradiance(model, lit, points, Progress::none(), &rays, &halfCache), walked);
  EXPECT_GT(rays, 0u);
  EXPECT_EQ(halfCache.hits, 0);

  // Other points (one oracle area doubled) are walked too.
  std::vector<GatherPoint> other = points;
  other.front().oracleArea *= 2;
  EXPECT_EQ(gatherIrradiance(model, lit, other, Progress::none(), &rays, &cache),
            gatherIrradiance(model, lit, other, Progress::none()));
  EXPECT_GT(rays, 0u);
  EXPECT_EQ(cache.hits, 2);
}

TEST_F(TwoRoomScene, AGatherKeptAsWeightsWalksOnlyTheChunksWhosePointsChanged) {
  RadiositySettings settings;
  settings.patchSize = kKeyPatchSize;
  const RadiosityModel model(*s_scene, *s_caster, settings, Progress::none());
  const RadiositySolution lit = solveRadiosity(
      model, patchDirectIrradiance(model, s_luminaires, Progress::none()), Progress::none());
  // The probes four times over: more than three chunks of 256 points.
  std::vector<GatherPoint> points;
  for (int copy = 0; copy < 4; ++copy)
    points.insert(points.end(), s_probes.begin(), s_probes.end());
  ASSERT_GT(points.size(), 3 * 256u);
  GatherCache cache;
  std::uint64_t all = 0, rays = 0;
  gatherIrradiance(model, lit, points, Progress::none(), &all, &cache);

  // The last point's oracle doubled: its chunk is walked, the others summed from their weights;
  // every point as a plain walk gives it.
  std::vector<GatherPoint> other = points;
  other.back().oracleArea *= 2;
  EXPECT_EQ(gatherIrradiance(model, lit, other, Progress::none(), &rays, &cache),
            gatherIrradiance(model, lit, other, Progress::none()));
  EXPECT_GT(rays, 0u);
  EXPECT_LT(rays, all / 2);
  EXPECT_EQ(cache.hits, 0);
  // Kept with the changed chunk: served whole.
  EXPECT_EQ(gatherIrradiance(model, lit, other, Progress::none(), &rays, &cache),
            gatherIrradiance(model, lit, other, Progress::none()));
  EXPECT_EQ(rays, 0u);
  EXPECT_EQ(cache.hits, 1);
}

TEST_F(TwoRoomScene, ErrorSplitsIntoSolveAndGather) {
  // Where the error of the worst probes comes from: the solve (the reference's gather over HR's
  // patch radiosities) or the gather (HR's gather over the reference's radiosities, averaged up
  // the hierarchy). The gather stays within 1 %; the solve alone reaches 2.015 % at the worst
  // probe (the whole: 1.91 %), measured since the node kernel gives no light to a point behind
  // its node.
  RadiositySettings settings;
  settings.patchSize = kKeyPatchSize;
  const RadiosityModel model(*s_scene, *s_caster, settings, Progress::none());
  const std::vector<double> direct = patchDirectIrradiance(model, s_luminaires, Progress::none());
  const LightAdaptiveResult adaptive =
      solveAndGatherForLight(model, direct, s_probes, s_probeDirect, Progress::none());
  const ReferenceRun& ref = referenceFor(model);
  const ReferenceSolution rs = ref.reference->solve(direct);
  const Hierarchy& h = model.hierarchy();
  RadiositySolution exact = adaptive.solution;
  std::function<double(std::uint32_t)> pull = [&](std::uint32_t n) {
    const HierarchyNode& node = h.node(n);
    double b = 0;
    if (node.isLeaf()) {
      b = rs.radiosity[h.patchOrder()[node.firstPatch]];
    } else {
      for (std::int32_t c : node.children)
        b += h.node(static_cast<std::uint32_t>(c)).area * pull(static_cast<std::uint32_t>(c));
      b /= node.area;
    }
    exact.radiosity[n] = b;
    return b;
  };
  for (std::uint32_t r : h.roots())
    if (!model.mesh().regions[h.node(r).region].patches.empty()) pull(r);
  const std::vector<double> gatherOnly =
      gatherIrradiance(model, exact, adaptive.points, Progress::none());
  std::vector<double> leaf(model.mesh().patchCount());
  for (std::size_t p = 0; p < leaf.size(); ++p)
    leaf[p] = adaptive.solution.radiosity[h.leafOfPatch()[p]];
  const std::vector<double> solveOnly =
      ref.reference->gather(leaf, s_probes, kReferenceGatherSamples, Progress::none());
  double worstGather = 0, worstSolve = 0;
  for (std::size_t k = 0; k < s_probes.size(); ++k) {
    const double total = s_probeDirect[k] + ref.indirect[k];
    worstGather = std::max(worstGather, std::abs(gatherOnly[k] - ref.indirect[k]) / total);
    worstSolve = std::max(worstSolve, std::abs(solveOnly[k] - ref.indirect[k]) / total);
  }
  record("gather_only_error_max", worstGather);
  record("solve_only_error_max", worstSolve);
  EXPECT_LT(worstGather, 0.01);
  EXPECT_LT(worstSolve, 0.021);
}

TEST_F(TwoRoomScene, ErrorShrinksWithEpsilon) {
  std::vector<double> medians;
  for (double epsilon : {0.04, 0.01, 0.0025}) {
    RadiositySettings settings;
    settings.patchSize = kKeyPatchSize;
    settings.epsilon = epsilon;
    settings.lightPasses = 0;  // the light-independent oracle's own convergence
    const HrErrors e = compare(settings);
    record("eps_" + std::to_string(epsilon) + "_indirect_median", e.indirectMedian);
    record("eps_" + std::to_string(epsilon) + "_indirect_max", e.indirectMax);
    medians.push_back(e.indirectMedian);
  }
  // Finer links approximate the same discretisation better: the median error falls.
  EXPECT_LT(medians[1], medians[0]);
  EXPECT_LT(medians[2], medians[1]);
}

TEST_F(TwoRoomScene, ErrorAgainstPatchSize) {
  // Reported, not asserted: each patch size has its own reference, and at a fixed ε the
  // oracle refines by transfer, not by leaf size, so the error need not fall monotonically.
  for (double patch : {0.8, 0.6, kKeyPatchSize}) {
    RadiositySettings settings;
    settings.patchSize = patch;
    const HrErrors e = compare(settings);
    record("patch_" + std::to_string(patch) + "_indirect_median", e.indirectMedian);
    record("patch_" + std::to_string(patch) + "_indirect_max", e.indirectMax);
    record("patch_" + std::to_string(patch) + "_total_max", e.totalMax);
    EXPECT_TRUE(std::isfinite(e.indirectMedian));
  }
}

}  // namespace
}  // namespace luxplan::transport
