// SPDX-License-Identifier: MIT
// Solving hierarchical radiosity for a luminaire layout and gathering irradiance at points.
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "luxplan/core/error.h"
#include "luxplan/photometry/photometry.h"
#include "luxplan/transport/direct_light.h"
#include "luxplan/transport/radiosity.h"
#include "node_form_factor.h"

namespace luxplan::transport {
namespace {

using Clock = std::chrono::steady_clock;
// The progress stage of the walks from points to the nodes they see (a whole building's grid
// points took 20 s, reported as the radiosity solve before them).
constexpr const char* kGatherStage = "gather at grid points";
// Gauss–Seidel sweeps over regions with successive over-relaxation (kOverRelaxation): each
// region's new radiosities are taken 1.3 times as far from the old ones as the sweep moved them.
// Radiosity is a diagonally dominant system whose sweep error decays by about the mean
// reflectance; ω = 1.3 cut the apartment's sweeps from 16 to 7 (importance: 20 to 9), room
// results within 1.5e-4 of the plain sweeps' (which stop with about that much left), the
// ρ = 0.8 enclosure converging as well.
constexpr double kPi = std::numbers::pi;

// Push the gathered irradiance down the tree of one region, pull radiosity up; returns B(node).
double pushPull(const Hierarchy& h, std::uint32_t node, double irradianceAbove,
                const std::vector<double>& gathered, const std::vector<double>& leafDirect,
                std::vector<double>& radiosity) {
  const HierarchyNode& n = h.node(node);
  const double irradiance = irradianceAbove + gathered[node];
  double b = 0;
  if (n.isLeaf()) {
    const std::uint32_t patch = h.patchOrder()[n.firstPatch];
    b = n.reflectance * (leafDirect[patch] + irradiance);
  } else {
    for (std::int32_t c : n.children) {
      const auto child = static_cast<std::uint32_t>(c);
      b += h.node(child).area * pushPull(h, child, irradiance, gathered, leafDirect, radiosity);
    }
    b /= n.area;
  }
  radiosity[node] = b;
  return b;
}

// Irradiance gathered at `node` over its links from the current radiosities.
double gatherAt(const LinkGraph& graph, std::size_t node, const std::vector<double>& radiosity) {
  double e = 0;
  const auto& start = graph.start;
  const auto& adj = graph.adjacency;
  for (std::uint32_t k = start[node]; k < start[node + 1]; ++k)
    e += adj[k].second * radiosity[adj[k].first];
  return e;
}

double totalPower(const Hierarchy& h, const std::vector<double>& radiosity) {
  double p = 0;
  for (std::uint32_t r : h.roots())
    if (h.mesh().regions[h.node(r).region].patches.size() > 0) p += h.node(r).area * radiosity[r];
  return p;
}

// Per-thread scratch of the point gather.
struct GatherScratch {
  std::vector<Vec3> samples;
  std::vector<Segment> segments;
  std::vector<double> kernels;
  std::vector<std::uint8_t> blocked;
  detail::NodeKernel kernel;
  std::vector<std::uint32_t> stack;
  std::vector<std::uint32_t> nodes;  // a cached gather's chunk as it is walked
  std::vector<double> weights;
};

// One per worker thread, kept: made per task, the scratch's arrays were allocated and freed
// between the allocations of the gather's lasting results (a cached gather's chunks), which
// leaves holes the allocator holds.
GatherScratch& threadScratch() {
  thread_local GatherScratch scratch;
  return scratch;
}

// The frame of a parallel gather: walk(begin, end, scratch, rays) over ranges of about `grain`
// of `count` items (points, or a cached gather's chunks), each worker with its scratch, the
// items done reported as the gather stage. Returns the rays cast.
template <class Walk>
std::uint64_t parallelGather(std::size_t count, std::size_t grain, Progress& progress,
                             Walk&& walk) {
  tbb::combinable<std::uint64_t> rayCount([] { return std::uint64_t{0}; });
  std::atomic<std::size_t> walked{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, grain),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      progress.check();
                      walk(range.begin(), range.end(), threadScratch(), rayCount.local());
                      progress.report(kGatherStage, static_cast<double>(walked += range.size()) /
                                                        static_cast<double>(count));
                    });
  progress.check();
  return rayCount.combine(std::plus<>());
}

// The point-to-node links of one gather point, refined by the oracle with visibility: calls
// visit(node, F·V) for each accepted node, so that E = Σ F·V·B(node). Subtrees for which
// prune(node) holds are skipped (nodes of zero radiosity, whose children are zero too).
template <class Prune, class Visit>
void walkGatherPoint(const RadiosityModel& model, const GatherPoint& pt, GatherScratch& scratch,
                     std::uint64_t& rays, Prune prune, Visit visit) {
  const Hierarchy& h = model.hierarchy();
  const auto& regions = h.mesh().regions;
  const RadiositySettings& s = model.settings();
  const int visibilityRays = std::max(1, s.visibilityRays);
  std::vector<Vec3>& samples = scratch.samples;
  detail::NodeKernel& kernel = scratch.kernel;
  std::vector<std::uint32_t>& stack = scratch.stack;
  for (std::uint32_t r : model.regionsSeenFrom(pt.room)) {
    const PatchRegion& region = regions[r];
    // The point must lie in front of the region's plane.
    if (region.normal.dot(pt.position) - region.offset <= 1e-9) continue;
    stack.assign(1, h.roots()[r]);
    while (!stack.empty()) {
      const std::uint32_t q = stack.back();
      stack.pop_back();
      const HierarchyNode& node = h.node(q);
      if (prune(q)) continue;
      // Wholly behind the point's plane: no light from it or its subtree, whose nodes the
      // straddle test below split down to the leaves (a work-plane point walked the floor under
      // it patch by patch, each kernel giving 0).
      if (!detail::inFront(node.bounds, pt.normal, pt.position)) continue;
      const Vec3& nq = region.normal;
      const Vec3 d = node.centroid - pt.position;
      const double r2 = d.squaredNorm();
      const double dist = std::sqrt(r2);
      const double cosP = pt.normal.dot(d) / dist, cosQ = -nq.dot(d) / dist;
      const double estimate =
          cosP > 0 && cosQ > 0 ? cosP * cosQ * node.area / (kPi * r2 + node.area) : 0.0;
      const bool straddle = estimate == 0;
      const bool nearField = 0.5 * node.bounds.diagonal().norm() > detail::kNearField * dist;
      const bool splittable = !node.isLeaf() && node.area > s.minArea;
      if (splittable && (straddle || nearField || pt.oracleArea * estimate > s.epsilon)) {
        stack.push_back(static_cast<std::uint32_t>(node.children[0]));
        stack.push_back(static_cast<std::uint32_t>(node.children[1]));
        continue;
      }
      kernel.reset(h, q);
      const double formFactor = kernel(pt.position, pt.normal);
      if (formFactor <= 0) continue;
      // Visibility from `count` rays to stratified points on the node, each weighted by the
      // point kernel cos cos / r² there, so the visible part counts by its form factor.
      int cast = 0, visible = 0;
      auto visibilityFrom = [&](int count) {
        h.samplePoints(q, count, samples);
        cast = visible = 0;
        double weight = 0, seen = 0;
        scratch.segments.clear();
        scratch.kernels.clear();
        for (const Vec3& y : samples) {
          const Vec3 dy = y - pt.position;
          const double dy2 = dy.squaredNorm();
          const double cp = pt.normal.dot(dy), cq = -nq.dot(dy);
          if (cp <= 0 || cq <= 0) continue;
          scratch.kernels.push_back(cp * cq / (dy2 * dy2));
          scratch.segments.push_back({pt.position, y + detail::kSurfaceLift * nq});
        }
        cast = static_cast<int>(scratch.segments.size());
        scratch.blocked.resize(scratch.segments.size());
        model.caster().occludedBatch(scratch.segments, scratch.blocked);
        for (std::size_t k = 0; k < scratch.segments.size(); ++k) {
          weight += scratch.kernels[k];
          if (!scratch.blocked[k]) {
            ++visible;
            seen += scratch.kernels[k];
          }
        }
        rays += static_cast<std::uint64_t>(cast);
        return weight > 0 ? seen / weight : 1.0;
      };
      double visibility = visibilityFrom(visibilityRays);
      // Nodes not fully visible (past furniture) and nodes of another room (seen through its
      // door) are refined, as links are; 0 of n rays is no proof of invisibility for a
      // coarse node. A node of another room that none of 4n rays reaches is hidden (behind
      // the walls beside the door), as links between rooms are: refining it, most of the
      // building's gather (87 % of the nodes walked at 25 rooms), found nothing.
      const bool otherRoom = pt.room >= 0 && region.room != pt.room;
      bool confirmed = false;
      if (otherRoom && cast > 0 && visible == 0) {
        visibility = visibilityFrom(detail::kPartialRayFactor * visibilityRays);
        if (visible == 0) continue;
        confirmed = true;
      }
      const bool partial = visible < cast || (otherRoom && cast > 0);
      const double share = otherRoom ? detail::kOpeningShare : detail::kPartialShare;
      if (splittable && partial && pt.oracleArea * formFactor > share * s.epsilon) {
        stack.push_back(static_cast<std::uint32_t>(node.children[0]));
        stack.push_back(static_cast<std::uint32_t>(node.children[1]));
        continue;
      }
      // An accepted node seen in part gets four times the rays: its fraction of light
      // through a door must not jump in steps of an eighth.
      if (partial && !confirmed)
        visibility = visibilityFrom(detail::kPartialRayFactor * visibilityRays);
      visit(q, formFactor * visibility);
    }
  }
}

// The factor by which `now` is `before` scaled, or NaN: the same place, aim and spin, and a
// photometry whose every intensity is the other's times one factor (Photometry::scaled).
double scaleOf(const Luminaire& now, const Luminaire& before) {
  constexpr double kNot = std::numeric_limits<double>::quiet_NaN();
  if (now.position != before.position || now.aim != before.aim || now.spinDeg != before.spinDeg)
    return kNot;
  if (now.photometry == before.photometry) return 1.0;
  const photometry::Photometry& a = *now.photometry;
  const photometry::Photometry& b = *before.photometry;
  if (!(b.flux() > 0) || a.symmetry() != b.symmetry() || a.cAngles() != b.cAngles() ||
      a.gammaAngles() != b.gammaAngles() || a.candela().size() != b.candela().size())
    return kNot;
  const double f = a.flux() / b.flux();
  for (std::size_t c = 0; c < a.candela().size(); ++c) {
    if (a.candela()[c].size() != b.candela()[c].size()) return kNot;
    for (std::size_t g = 0; g < a.candela()[c].size(); ++g)
      if (std::abs(a.candela()[c][g] - f * b.candela()[c][g]) >
          1e-12 * std::abs(f * b.candela()[c][g]))
        return kNot;
  }
  return std::isfinite(f) ? f : kNot;
}

}  // namespace

std::vector<double> patchDirectIrradiance(const RadiosityModel& model,
                                          std::span<const Luminaire> luminaires, Progress& progress,
                                          DirectLightCache* cache) {
  const auto samples = model.directSamplePoints();
  const std::size_t patches = model.mesh().patchCount();
  const std::size_t perPatch = samples.size() / std::max<std::size_t>(1, patches);
  // A patch is lit only by the luminaires of rooms that may exchange light with its own (as
  // links, gathers and the operator's light links are culled), so each room's patches are lit
  // by those alone: the work follows the rooms' neighbourhoods, not rooms × luminaires (a
  // 99-room building's 1,031 luminaires took 74 s over all patches).
  const auto& regions = model.mesh().regions;
  std::int32_t rooms = 0;
  for (const PatchRegion& r : regions) rooms = std::max(rooms, r.room + 1);
  std::vector<std::vector<std::size_t>> patchesOf(static_cast<std::size_t>(rooms) +
                                                  1);  // [room + 1]
  for (std::size_t p = 0; p < patches; ++p)
    patchesOf[static_cast<std::size_t>(regions[model.mesh().patchRegion[p]].room + 1)].push_back(p);
  std::vector<std::int32_t> luminaireRoom;
  for (const Luminaire& l : luminaires) luminaireRoom.push_back(model.roomAt(l.position));
  // With a cache: each luminaire's factor against the cached luminaire at its place (NaN: none,
  // or not a scaled copy), and how many of the cached ones each room had. Matched by place,
  // not by index: a design that gave one room more lights shifted every later room's, and its
  // next analysis cast all the direct light anew (16 s at 99 rooms).
  std::vector<double> factor(luminaires.size(), std::numeric_limits<double>::quiet_NaN());
  std::map<std::int32_t, std::size_t> cachedIn;
  if (cache) {
    std::map<std::array<double, 3>, std::vector<std::size_t>>
        at;  // place → cached luminaires there, last first
    for (std::size_t k = cache->luminaires.size(); k-- > 0;) {
      const Vec3& p = cache->luminaires[k].position;
      at[{p.x(), p.y(), p.z()}].push_back(k);
    }
    for (std::size_t j = 0; j < luminaires.size(); ++j) {
      const Vec3& p = luminaires[j].position;
      const auto found = at.find({p.x(), p.y(), p.z()});
      if (found == at.end() || found->second.empty()) continue;
      factor[j] = scaleOf(luminaires[j], cache->luminaires[found->second.back()]);
      found->second.pop_back();  // each cached luminaire matches one
    }
    for (std::int32_t r : cache->rooms) ++cachedIn[r];
  }
  std::map<std::pair<std::int32_t, std::int32_t>, std::vector<double>> parts;
  std::vector<double> patchDirect(patches, 0.0);
  std::size_t done = 0;
  // The direct light of the luminaires `of` (indices, in order) on the patches of group g,
  // averaged per patch.
  auto light = [&](std::size_t g, const std::vector<std::size_t>& of) {
    std::vector<Luminaire> lighting;
    for (std::size_t j : of) lighting.push_back(luminaires[j]);
    std::vector<SamplePoint> points;
    points.reserve(patchesOf[g].size() * perPatch);
    for (std::size_t p : patchesOf[g])
      for (std::size_t k = 0; k < perPatch; ++k)
        points.push_back({samples[p * perPatch + k].first, samples[p * perPatch + k].second});
    const std::vector<double> e =
        directIlluminance(lighting, points, model.caster(), Progress::none());
    std::vector<double> mean(patchesOf[g].size());
    for (std::size_t i = 0; i < patchesOf[g].size(); ++i) {
      double sum = 0;
      for (std::size_t k = 0; k < perPatch; ++k) sum += e[i * perPatch + k];
      mean[i] = sum / static_cast<double>(perPatch);
    }
    return mean;
  };
  for (std::size_t g = 0; g < patchesOf.size(); ++g) {
    if (patchesOf[g].empty()) continue;
    progress.check();
    const auto room = static_cast<std::int32_t>(g) - 1;
    std::vector<std::size_t> lit;  // the luminaires lighting it
    for (std::size_t j = 0; j < luminaires.size(); ++j)
      if (model.roomsMayInteract(luminaireRoom[j], room)) lit.push_back(j);
    if (!lit.empty() && !cache) {
      const std::vector<double> mean = light(g, lit);
      for (std::size_t i = 0; i < patchesOf[g].size(); ++i) patchDirect[patchesOf[g][i]] = mean[i];
    } else if (!lit.empty()) {
      // By the luminaires' room: a room's luminaires scaled by one factor scale its part.
      std::map<std::int32_t, std::vector<std::size_t>> byRoom;
      for (std::size_t j : lit) byRoom[luminaireRoom[j]].push_back(j);
      for (const auto& [r, of] : byRoom) {
        const std::pair<std::int32_t, std::int32_t> key{room, r};
        const double f = factor[of.front()];
        // The same luminaires: as many as the cached lighting had in that room, each a match.
        const auto had = cachedIn.find(r);
        bool scaled = std::isfinite(f) && had != cachedIn.end() && had->second == of.size();
        for (std::size_t j : of) scaled = scaled && std::abs(factor[j] - f) <= 1e-12 * std::abs(f);
        const auto kept = cache->parts.find(key);
        std::vector<double> part;
        if (scaled && kept != cache->parts.end() && kept->second.size() == patchesOf[g].size()) {
          part = kept->second;
          for (double& e : part) e *= f;
          ++cache->hits;
        } else {
          part = light(g, of);
        }
        for (std::size_t i = 0; i < patchesOf[g].size(); ++i)
          patchDirect[patchesOf[g][i]] += part[i];
        parts[key] = std::move(part);
      }
    }
    done += patchesOf[g].size();
    progress.report("direct light", static_cast<double>(done) / static_cast<double>(patches));
  }
  if (cache) {
    cache->luminaires.assign(luminaires.begin(), luminaires.end());
    cache->rooms = std::move(luminaireRoom);
    cache->parts = std::move(parts);
  }
  return patchDirect;
}

RadiositySolution solveRadiosity(const RadiosityModel& model, std::vector<double> patchDirect,
                                 Progress& progress, const LinkGraph* links,
                                 const std::vector<double>* startRadiosity) {
  const auto start = Clock::now();
  const Hierarchy& h = model.hierarchy();
  LUXPLAN_CHECK(patchDirect.size() == model.mesh().patchCount());
  LUXPLAN_CHECK(links || model.hasLinks());
  const LinkGraph& graph = links ? *links : model.linkGraph();
  const std::size_t nodes = h.nodes().size();
  RadiositySolution solution;
  solution.leafDirect = std::move(patchDirect);
  solution.radiosity.assign(nodes, 0.0);
  std::vector<double> gathered(nodes, 0.0);
  const auto& roots = h.roots();
  const auto& regions = h.mesh().regions;

  // Nodes of each region, for the Gauss–Seidel sweep.
  std::vector<std::vector<std::uint32_t>> regionNodes(regions.size());
  for (std::uint32_t n = 0; n < nodes; ++n) regionNodes[h.node(n).region].push_back(n);

  // Start from the direct light alone, or from the given radiosities.
  if (startRadiosity) {
    LUXPLAN_CHECK(startRadiosity->size() == nodes);
    solution.radiosity = *startRadiosity;
  } else {
    for (std::uint32_t r = 0; r < regions.size(); ++r)
      if (!regions[r].patches.empty())
        pushPull(h, roots[r], 0, gathered, solution.leafDirect, solution.radiosity);
  }
  double power = totalPower(h, solution.radiosity);

  const RadiositySettings& s = model.settings();
  std::vector<double> previous;
  for (int it = 1; it <= s.maxIterations; ++it) {
    progress.check();
    if (s.gaussSeidel) {
      for (std::uint32_t r = 0; r < regions.size(); ++r) {
        if (regions[r].patches.empty()) continue;
        for (std::uint32_t n : regionNodes[r]) gathered[n] = gatherAt(graph, n, solution.radiosity);
        previous.clear();
        for (std::uint32_t n : regionNodes[r]) previous.push_back(solution.radiosity[n]);
        pushPull(h, roots[r], 0, gathered, solution.leafDirect, solution.radiosity);
        std::size_t k = 0;
        for (std::uint32_t n : regionNodes[r]) {
          solution.radiosity[n] =
              previous[k] + kOverRelaxation * (solution.radiosity[n] - previous[k]);
          ++k;
        }
      }
    } else {
      tbb::parallel_for(std::size_t{0}, nodes, [&](std::size_t n) {
        gathered[n] = gatherAt(graph, n, solution.radiosity);
      });
      for (std::uint32_t r = 0; r < regions.size(); ++r)
        if (!regions[r].patches.empty())
          pushPull(h, roots[r], 0, gathered, solution.leafDirect, solution.radiosity);
    }
    const double next = totalPower(h, solution.radiosity);
    solution.residual = next > 0 ? std::abs(next - power) / next : 0.0;
    solution.iterations = it;
    power = next;
    progress.report(
        "radiosity solve",
        std::min(1.0, std::log10(std::max(solution.residual, 1e-300)) / std::log10(s.tolerance)));
    if (solution.residual < s.tolerance) {
      solution.converged = true;
      break;
    }
  }
  solution.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return solution;
}

namespace {

bool samePoints(std::span<const GatherPoint> a, std::span<const GatherPoint> b) {
  return std::equal(
      a.begin(), a.end(), b.begin(), b.end(), [](const GatherPoint& p, const GatherPoint& q) {
        return p.position == q.position && p.normal == q.normal && p.oracleArea == q.oracleArea &&
               p.room == q.room && p.workPlane == q.workPlane;
      });
}

// The gather from the cache's weights where they were made at these points and every node they
// skipped as dark is dark in `solution` too; else walked, its weights kept in the cache.
std::vector<double> cachedGather(const RadiosityModel& model, const RadiositySolution& solution,
                                 std::span<const GatherPoint> points, Progress& progress,
                                 GatherCache& cache, std::uint64_t& rays) {
  constexpr std::size_t kChunk = 256;
  const std::vector<double>& b = solution.radiosity;
  const std::size_t chunks = (points.size() + kChunk - 1) / kChunk;
  std::vector<double> irradiance(points.size(), 0.0);
  // Chunk by chunk: a chunk whose points are the kept ones (the same places, normals, rooms and
  // oracle) is summed from its weights, the others are walked. A lighting whose share of
  // interreflected light moved in some rooms re-gathers only the chunks of those rooms.
  bool usable = cache.dark.size() == b.size() && cache.chunks.size() == chunks &&
                cache.points.size() == points.size();
  for (std::size_t q = 0; usable && q < b.size(); ++q) usable = !cache.dark[q] || b[q] <= 0;
  const auto chunkOf = [&](std::span<const GatherPoint> all, std::size_t c) {
    return all.subspan(c * kChunk, std::min(kChunk, all.size() - c * kChunk));
  };
  std::vector<char> kept(chunks, 0);
  for (std::size_t c = 0; usable && c < chunks; ++c)
    kept[c] = samePoints(chunkOf(cache.points, c), chunkOf(points, c));
  const auto sum = [&](std::size_t c) {
    const GatherCache::Chunk& chunk = cache.chunks[c];
    for (std::size_t i = 0; i + 1 < chunk.start.size(); ++i) {
      double e = 0;
      for (std::uint32_t k = chunk.start[i]; k < chunk.start[i + 1]; ++k)
        e += chunk.weight[k] * b[chunk.node[k]];
      irradiance[c * kChunk + i] = e;
    }
  };
  if (std::all_of(kept.begin(), kept.end(), [](char k) { return k != 0; })) {
    ++cache.hits;
    tbb::parallel_for(std::size_t{0}, chunks, sum);
    progress.check();
    return irradiance;
  }
  if (!usable) cache.chunks.assign(chunks, {});
  std::vector<std::size_t> summed, walk;
  for (std::size_t c = 0; c < chunks; ++c) (kept[c] ? summed : walk).push_back(c);
  tbb::parallel_for(std::size_t{0}, summed.size(), [&](std::size_t k) { sum(summed[k]); });
  rays += parallelGather(
      walk.size(), 1, progress,
      [&](std::size_t begin, std::size_t end, GatherScratch& scratch, std::uint64_t& localRays) {
        for (std::size_t w = begin; w != end; ++w) {
          const std::size_t c = walk[w];
          GatherCache::Chunk chunk;
          chunk.start.reserve(kChunk + 1);
          chunk.start.push_back(0);
          scratch.nodes.clear();
          scratch.weights.clear();
          for (std::size_t i = c * kChunk; i < std::min(points.size(), (c + 1) * kChunk); ++i) {
            double e = 0;
            walkGatherPoint(
                model, points[i], scratch, localRays, [&](std::uint32_t q) { return b[q] <= 0; },
                [&](std::uint32_t q, double weight) {
                  e += weight * b[q];
                  scratch.nodes.push_back(q);
                  scratch.weights.push_back(weight);
                });
            irradiance[i] = e;
            chunk.start.push_back(static_cast<std::uint32_t>(scratch.nodes.size()));
          }
          // Allocated once at their sizes.
          chunk.node.assign(scratch.nodes.begin(), scratch.nodes.end());
          chunk.weight.assign(scratch.weights.begin(), scratch.weights.end());
          cache.chunks[c] = std::move(chunk);
        }
      });
  cache.points.assign(points.begin(), points.end());
  // Dark where this solution is dark: the kept chunks skipped nodes dark before, all of them dark
  // now, so a solution dark at least here serves every chunk.
  cache.dark.assign(b.size(), false);
  for (std::size_t q = 0; q < b.size(); ++q) cache.dark[q] = b[q] <= 0;
  return irradiance;
}

}  // namespace

std::vector<double> gatherIrradiance(const RadiosityModel& model, const RadiositySolution& solution,
                                     std::span<const GatherPoint> points, Progress& progress,
                                     std::uint64_t* rays, GatherCache* cache) {
  if (cache) {
    std::uint64_t cast = 0;
    std::vector<double> e = cachedGather(model, solution, points, progress, *cache, cast);
    if (rays) *rays = cast;
    return e;
  }
  std::vector<double> irradiance(points.size(), 0.0);
  const std::uint64_t cast = parallelGather(
      points.size(), 16, progress,
      [&](std::size_t begin, std::size_t end, GatherScratch& scratch, std::uint64_t& localRays) {
        for (std::size_t i = begin; i != end; ++i) {
          double e = 0;
          walkGatherPoint(
              model, points[i], scratch, localRays,
              [&](std::uint32_t q) { return solution.radiosity[q] <= 0; },
              [&](std::uint32_t q, double weight) { e += weight * solution.radiosity[q]; });
          irradiance[i] = e;
        }
      });
  if (rays) *rays = cast;
  return irradiance;
}

LightAdaptiveResult solveAndGatherForLight(const RadiosityModel& model,
                                           std::vector<double> patchDirect,
                                           std::span<const GatherPoint> points,
                                           std::span<const double> pointDirect, Progress& progress,
                                           LightRefinementCache* cache) {
  LUXPLAN_CHECK(pointDirect.size() == points.size());
  LUXPLAN_CHECK(!cache || !cache->isAside());
  LightAdaptiveResult result;
  const RadiositySettings& s = model.settings();
  const std::vector<double> direct = patchDirect;
  result.solution = solveRadiosity(model, std::move(patchDirect), progress);
  result.refinement.links = model.links().size();
  auto gather = [&](std::span<const GatherPoint> at, GatherCache* kept = nullptr) {
    const auto start = Clock::now();
    std::uint64_t rays = 0;
    std::vector<double> e = gatherIrradiance(model, result.solution, at, progress, &rays, kept);
    result.gatherRays += rays;
    result.gatherSeconds += std::chrono::duration<double>(Clock::now() - start).count();
    return e;
  };
  if (s.lightPasses <= 0 || s.lightEpsilon <= 0 || s.lightEpsilon >= s.epsilon) {
    result.irradiance = gather(points);
    result.points.assign(points.begin(), points.end());
    return result;
  }

  // The share of interreflected light per room where it is seen, from a first gather at up to
  // kSharePoints of the room's points: their 90th percentile (a dark corner counts, one outlier
  // does not). Nodes of rooms without points, and points of no room, take the largest.
  constexpr std::size_t kSharePoints = 64;
  const double kReuseSpan = std::sqrt(2.0);  // how much finer a kept refinement may be
  const auto start = Clock::now();
  const Hierarchy& h = model.hierarchy();
  const auto& regions = h.mesh().regions;
  std::int32_t rooms = 0;
  for (const PatchRegion& r : regions) rooms = std::max(rooms, r.room + 1);
  for (const GatherPoint& p : points) rooms = std::max(rooms, p.room + 1);
  std::vector<std::vector<std::size_t>> pointsOf(static_cast<std::size_t>(rooms) +
                                                 1);  // last: no room
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].workPlane)
      pointsOf[points[i].room >= 0 ? static_cast<std::size_t>(points[i].room)
                                   : static_cast<std::size_t>(rooms)]
          .push_back(i);
  std::vector<GatherPoint> probe;
  std::vector<std::size_t> probeRoom, probeIndex;
  for (std::size_t r = 0; r < pointsOf.size(); ++r) {
    const std::size_t n = pointsOf[r].size();
    // Rounded up, so at most kSharePoints (rounded down, a room of 127 points probed every one:
    // 6,433 probes of the 99-room building's 11,113 points, now 4,252).
    const std::size_t stride = std::max<std::size_t>(1, (n + kSharePoints - 1) / kSharePoints);
    for (std::size_t k = 0; k < n; k += stride) {
      probe.push_back(points[pointsOf[r][k]]);
      probeRoom.push_back(r);
      probeIndex.push_back(pointsOf[r][k]);
    }
  }
  const std::vector<double> first = gather(probe);
  std::vector<std::vector<double>> shares(pointsOf.size());
  for (std::size_t k = 0; k < probe.size(); ++k) {
    const double total = pointDirect[probeIndex[k]] + first[k];
    shares[probeRoom[k]].push_back(total > 0 ? first[k] / total : 0.0);
  }
  std::vector<double> roomShare(pointsOf.size(), -1.0);
  double largest = 0;
  for (std::size_t r = 0; r < shares.size(); ++r) {
    if (shares[r].empty()) continue;
    auto q = shares[r].begin() +
             static_cast<std::ptrdiff_t>(0.9 * static_cast<double>(shares[r].size() - 1));
    std::nth_element(shares[r].begin(), q, shares[r].end());
    roomShare[r] = *q;
    largest = std::max(largest, *q);
  }
  if (roomShare.back() < 0) roomShare.back() = largest;
  // Rounded up to a quarter octave (at most 19 % finer than the share asks for): a lighting
  // whose shares moved a little, as a design's calibration moves them, refines the same links.
  const auto roundUp = [](double share) {
    return share > 0 ? std::min(1.0, std::exp2(std::ceil(4 * std::log2(share)) / 4)) : share;
  };
  for (double& share : roomShare) share = roundUp(share);
  largest = roundUp(largest);
  std::vector<double> nodeShare(h.nodes().size(), largest);
  for (std::uint32_t n = 0; n < nodeShare.size(); ++n) {
    const std::int32_t room = regions[h.node(n).region].room;
    if (room >= 0 && roomShare[static_cast<std::size_t>(room)] >= 0)
      nodeShare[n] = roomShare[static_cast<std::size_t>(room)];
  }

  // The first pass refines the model's own links, not a copy of them: the copy was a third
  // graph beside the model's and the refined one, at the peak of a whole building's design.
  LinkGraph graph;
  const LinkGraph* current = &model.linkGraph();
  // The shares of every room and the largest (nodes of rooms without points) decide the links.
  std::vector<double> key = roomShare;
  key.push_back(largest);
  // A kept refinement serves a lighting for which it is at least as fine in every room, and at
  // most half an octave finer: a design's calibration scales its lights by a few per cent, and
  // one room's share rounding up a quarter octave less walked the links and every point's
  // gather again (two minutes at 99 rooms). Its shares then set the gather's oracle too, so the
  // gather's weights serve as well.
  bool cached = cache && cache->base == current && cache->passes == s.lightPasses &&
                cache->shares.size() == key.size();
  for (std::size_t k = 0; cached && k < key.size();
       ++k)  // −1: a room without points, on both sides
    cached = key[k] < 0 ? cache->shares[k] == key[k]
                        : key[k] <= cache->shares[k] && cache->shares[k] <= kReuseSpan * key[k];
  if (cached) {
    ++cache->hits;
    key = cache->shares;
    std::copy(key.begin(), key.end() - 1, roomShare.begin());
    result.refinement = cache->refinement;
    if (cache->links) current = &*cache->links;
  } else {
    // The cache's graph goes before the new one is walked: the miss holds no third graph.
    if (cache) {
      cache->base = nullptr;
      cache->links.reset();
    }
    for (int pass = 0; pass < s.lightPasses; ++pass) {
      std::optional<LinkGraph> refined =
          model.refineForLight(*current, nodeShare, progress, result.refinement);
      if (!refined) break;
      graph = std::move(*refined);
      current = &graph;
      ++result.refinement.passes;
    }
  }
  if (current != &model.linkGraph()) {
    // The refined links have the same nodes: the solution on the coarser links is close, and
    // starts the sweeps (the office floor: 3 sweeps instead of 7).
    const std::vector<double> coarse = std::move(result.solution.radiosity);
    result.solution = solveRadiosity(model, direct, progress, current, &coarse);
  }
  result.refinement.links = current->links.size();
  result.refinement.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (cache && !cached) {
    cache->base = &model.linkGraph();
    cache->shares = std::move(key);
    cache->passes = s.lightPasses;
    cache->refinement = result.refinement;
    if (current != &model.linkGraph()) cache->links = std::move(graph);
  }
  // The gather's oracle refined the same way: A_s scaled by s ε / ε_light, for every point by
  // its room's share (a glare observer's too: at the base oracle a bedroom's L_b came out 14 %
  // low, its UGR 0.5 high).
  std::vector<GatherPoint> refined(points.begin(), points.end());
  for (GatherPoint& p : refined) {
    const std::size_t r = p.room >= 0 && p.room < rooms ? static_cast<std::size_t>(p.room)
                                                        : static_cast<std::size_t>(rooms);
    p.oracleArea *= std::max(1.0, roomShare[r] * s.epsilon / s.lightEpsilon);
  }
  result.irradiance = gather(refined, cache ? &cache->gather : nullptr);
  result.points = std::move(refined);
  return result;
}

GatherWeights gatherWeights(const RadiosityModel& model, std::span<const GatherPoint> points,
                            Progress& progress, std::uint64_t* rays) {
  std::vector<std::vector<std::pair<std::uint32_t, double>>> perPoint(points.size());
  const std::uint64_t cast = parallelGather(
      points.size(), 16, progress,
      [&](std::size_t begin, std::size_t end, GatherScratch& scratch, std::uint64_t& localRays) {
        for (std::size_t i = begin; i != end; ++i)
          walkGatherPoint(
              model, points[i], scratch, localRays, [](std::uint32_t) { return false; },
              [&](std::uint32_t q, double weight) { perPoint[i].emplace_back(q, weight); });
      });
  GatherWeights w;
  w.start.reserve(points.size() + 1);
  w.start.push_back(0);
  for (const auto& list : perPoint) {
    for (const auto& [q, weight] : list) {
      w.node.push_back(q);
      w.weight.push_back(weight);
    }
    w.start.push_back(w.node.size());
  }
  if (rays) *rays = cast;
  return w;
}

}  // namespace luxplan::transport
