// SPDX-License-Identifier: MIT
// Building the light-independent part of hierarchical radiosity: patches, hierarchy, links.
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>

#include "luxplan/core/error.h"
#include "luxplan/transport/radiosity.h"
#include "node_form_factor.h"

namespace luxplan::transport {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = std::numbers::pi;

// Rays per facing region pair when looking for an opening between neighbouring rooms.
constexpr int kNeighbourRays = 128;

struct PairWork {
  std::vector<Link> links;
  std::uint64_t rays = 0;
  std::uint64_t pairs = 0;
  std::vector<Vec3> pointsA, pointsB;
  std::vector<Segment> segments;
  std::vector<double> kernels;
  std::vector<std::uint8_t> blocked;
  detail::NodeKernel kernel;
};

}  // namespace

double transferEstimate(const Vec3& ca, const Vec3& na, double areaA, const Vec3& cb,
                        const Vec3& nb, double areaB) {
  const Vec3 d = cb - ca;
  const double r2 = d.squaredNorm();
  if (r2 <= 0) return 0;
  const double r = std::sqrt(r2);
  const double cosA = na.dot(d) / r, cosB = -nb.dot(d) / r;
  if (cosA <= 0 || cosB <= 0) return 0;
  return areaA * areaB * cosA * cosB / (kPi * r2 + std::max(areaA, areaB));
}

RadiosityModel::RadiosityModel(const Scene& scene, const RayCaster& caster,
                               const RadiositySettings& settings, Progress& progress,
                               bool withLinks)
    : m_settings(settings), m_caster(&caster), m_rooms(scene.rooms) {
  const auto start = Clock::now();
  const FacingRooms facing = facingRooms(scene, caster);
  m_mesh = buildPatchMesh(
      scene, PatchMeshSettings{settings.patchSize, settings.minArea, &facing.rooms}, progress);
  m_stats.joinedFaces = facing.joined;
  m_stats.joinedArea = facing.joinedArea;
  m_stats.exteriorFaces = facing.exterior;
  m_stats.exteriorArea = facing.exteriorArea;
  m_stats.coincidentFaces = m_mesh.coincidentFaces;
  m_stats.coincidentArea = m_mesh.coincidentArea;
  m_hierarchy = std::make_unique<Hierarchy>(m_mesh);
  m_stats.meshSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  m_stats.patches = m_mesh.patchCount();
  m_stats.nodes = m_hierarchy->nodes().size();
  m_stats.regions = m_mesh.regions.size();
  m_stats.outsideFaces = m_mesh.outsideFaces;
  m_stats.outsideArea = m_mesh.outsideArea;
  m_stats.smallRegions = m_mesh.smallRegions;
  m_stats.smallArea = m_mesh.smallArea;

  // Rooms that may exchange light: the same room, rooms of one storey whose outlines lie
  // within a wall's thickness of each other (neighbours through a door or an opening), and
  // rooms one above the other across a slab (a gallery over a living room, a stairwell).
  const std::size_t rooms = scene.rooms.size();
  m_roomsMayInteract.assign(rooms, std::vector<char>(rooms, 0));
  constexpr double kMaxWall = 0.7;    // m
  constexpr double kStoreyGap = 0.5;  // m
  constexpr double kMaxSlab = 0.7;    // m
  for (std::size_t a = 0; a < rooms; ++a) {
    m_roomsMayInteract[a][a] = 1;
    for (std::size_t b = a + 1; b < rooms; ++b) {
      const Room& ra = scene.rooms[a];
      const Room& rb = scene.rooms[b];
      const double slab =
          std::max(ra.floorZ - (rb.floorZ + rb.height), rb.floorZ - (ra.floorZ + ra.height));
      if (std::abs(ra.floorZ - rb.floorZ) > kStoreyGap && slab > kMaxSlab) continue;
      double gap = std::numeric_limits<double>::infinity();
      for (const Vec2& p : ra.footprint)
        gap = std::min(gap, contains(rb.footprint, p) ? 0.0 : distanceToBoundary(rb.footprint, p));
      for (const Vec2& p : rb.footprint)
        gap = std::min(gap, contains(ra.footprint, p) ? 0.0 : distanceToBoundary(ra.footprint, p));
      if (gap <= kMaxWall) m_roomsMayInteract[a][b] = m_roomsMayInteract[b][a] = 1;
    }
  }
  cullHiddenNeighbours();
  // Regions seen from each room, so that points, luminaires and links of one room visit its
  // neighbours' regions, not the whole building's.
  m_regionsSeen.assign(rooms + 1, {});
  for (std::uint32_t r = 0; r < m_mesh.regions.size(); ++r) {
    const std::int32_t room = m_mesh.regions[r].room;
    if (m_mesh.regions[r].patches.empty()) continue;
    m_regionsSeen[0].push_back(r);
    for (std::size_t a = 0; a < rooms; ++a)
      if (room < 0 ? true : m_roomsMayInteract[a][static_cast<std::size_t>(room)])
        m_regionsSeen[a + 1].push_back(r);
  }
  if (withLinks) buildLinks(progress);
}

std::int32_t RadiosityModel::roomAt(const Vec3& position) const {
  for (std::size_t r = 0; r < m_rooms.size(); ++r) {
    const Room& room = m_rooms[r];
    if (position.z() >= room.floorZ && position.z() <= room.floorZ + room.height &&
        contains(room.footprint, position.head<2>()))
      return static_cast<std::int32_t>(r);
  }
  return -1;
}

void RadiosityModel::buildLinks(Progress& progress) {
  if (m_linked) return;
  link(progress);
  m_linked = true;
}

void RadiosityModel::cullHiddenNeighbours() {
  // Neighbours by outline share a wall; light passes only where it has an opening. Rays
  // between stratified points of every facing region pair of the two rooms find one (an early
  // exit on the first ray that passes); rooms no ray connects are not linked, so the refinement
  // of partly visible pairs is spent on rooms that really exchange light.
  const Hierarchy& h = *m_hierarchy;
  const auto& regions = m_mesh.regions;
  const std::size_t rooms = m_roomsMayInteract.size();
  std::vector<std::vector<std::uint32_t>> regionsOf(rooms);
  for (std::uint32_t r = 0; r < regions.size(); ++r)
    if (regions[r].room >= 0 && !regions[r].patches.empty())
      regionsOf[static_cast<std::size_t>(regions[r].room)].push_back(r);
  std::vector<std::pair<std::size_t, std::size_t>> candidates;
  for (std::size_t a = 0; a < rooms; ++a)
    for (std::size_t b = a + 1; b < rooms; ++b)
      if (m_roomsMayInteract[a][b]) candidates.emplace_back(a, b);
  tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t c) {
    const auto [a, b] = candidates[c];
    std::vector<Vec3> xs, ys;
    bool seen = false;
    for (std::uint32_t ra : regionsOf[a]) {
      for (std::uint32_t rb : regionsOf[b]) {
        const std::uint32_t na = h.roots()[ra], nb = h.roots()[rb];
        if (!detail::inFront(h.node(nb).bounds, regions[ra].normal, h.node(na).centroid) ||
            !detail::inFront(h.node(na).bounds, regions[rb].normal, h.node(nb).centroid))
          continue;
        h.samplePoints(na, kNeighbourRays, xs);
        h.samplePoints(nb, kNeighbourRays, ys);
        for (int k = 0; k < kNeighbourRays && !seen; ++k) {
          const Vec3& x = xs[static_cast<std::size_t>(k)];
          const Vec3& y = ys[static_cast<std::size_t>((k * 37 + 11) % kNeighbourRays)];
          const Vec3 d = y - x;
          if (regions[ra].normal.dot(d) <= 0 || regions[rb].normal.dot(d) >= 0) continue;
          seen = !m_caster->occluded(x + detail::kSurfaceLift * regions[ra].normal,
                                     y + detail::kSurfaceLift * regions[rb].normal);
        }
        if (seen) break;
      }
      if (seen) break;
    }
    if (!seen) m_roomsMayInteract[a][b] = m_roomsMayInteract[b][a] = 0;
  });
}

void RadiosityModel::link(Progress& progress) {
  const auto start = Clock::now();
  const Hierarchy& h = *m_hierarchy;
  const auto& regions = m_mesh.regions;

  // Region root pairs that can exchange light: facing each other and in rooms that may interact.
  std::vector<NodePair> rootPairs;
  for (std::uint32_t ra = 0; ra < regions.size(); ++ra) {
    if (regions[ra].patches.empty()) continue;
    const std::vector<std::uint32_t>& seen = regionsSeenFrom(regions[ra].room);
    for (auto it = std::upper_bound(seen.begin(), seen.end(), ra); it != seen.end(); ++it) {
      const std::uint32_t rb = *it;
      const HierarchyNode& a = h.node(h.roots()[ra]);
      const HierarchyNode& b = h.node(h.roots()[rb]);
      if (!detail::inFront(b.bounds, regions[ra].normal, a.centroid) ||
          !detail::inFront(a.bounds, regions[rb].normal, b.centroid))
        continue;
      rootPairs.push_back({h.roots()[ra], h.roots()[rb], m_settings.epsilon});
    }
  }

  std::uint64_t rays = 0, pairs = 0;
  std::vector<Link> links =
      walkPairs(std::move(rootPairs), "radiosity links", progress, rays, pairs);
  m_stats.visibilityRays += rays;
  m_stats.candidatePairs += pairs;
  m_graph = LinkGraph::build(std::move(links), h);

  const std::size_t nodes = h.nodes().size();
  m_stats.patches = m_mesh.patchCount();
  m_stats.nodes = nodes;
  m_stats.regions = regions.size();
  m_stats.links = m_graph.links.size();
  m_stats.linkSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  m_stats.memoryBytes = m_mesh.vertices.size() * sizeof(Vec3) + m_mesh.triangles.size() * (12 + 4) +
                        h.memoryBytes() + m_graph.memoryBytes();
}

std::vector<Link> RadiosityModel::walkPairs(std::vector<NodePair> pairs, std::string_view stage,
                                            Progress& progress, std::uint64_t& rayCount,
                                            std::uint64_t& pairCount) const {
  // Started here: the first round is most of the walk (a whole building's refinement for its
  // light, half a minute, was shown as the gather before it).
  progress.report(stage, 0);
  const Hierarchy& h = *m_hierarchy;
  const auto& regions = m_mesh.regions;
  const double minArea = m_settings.minArea;
  const int rays = std::max(1, m_settings.visibilityRays);

  // Refinement in rounds: every task walks its pairs depth first for a bounded number of steps
  // and hands what is left to the next round, so a few large region pairs (floor and ceiling
  // of a big room) do not keep one core busy while the other idles.
  constexpr int kStepsPerTask = 2048;
  tbb::combinable<PairWork> work;
  std::vector<NodePair> current = std::move(pairs);
  std::size_t round = 0;
  while (!current.empty()) {
    tbb::combinable<std::vector<NodePair>> next;
    tbb::parallel_for(std::size_t{0}, current.size(), [&](std::size_t pairIndex) {
      progress.check();
      PairWork& w = work.local();
      std::vector<NodePair> stack{current[pairIndex]};
      int steps = 0;
      while (!stack.empty()) {
        if (++steps > kStepsPerTask) {
          auto& left = next.local();
          left.insert(left.end(), stack.begin(), stack.end());
          break;
        }
        // Named copies, not a structured binding: the lambdas below capture them, which C++17
        // (and clang before 16) does not allow for structured bindings.
        const NodePair top = stack.back();
        stack.pop_back();
        const std::uint32_t i = top.a, j = top.b;
        const double eps = top.epsilon;
        ++w.pairs;
        const HierarchyNode& ni = h.node(i);
        const HierarchyNode& nj = h.node(j);
        const Vec3& normalI = h.normal(i);
        const Vec3& normalJ = h.normal(j);
        // Planar nodes: no light passes unless each has a part in front of the other.
        if (!detail::inFront(nj.bounds, normalI, ni.centroid) ||
            !detail::inFront(ni.bounds, normalJ, nj.centroid))
          continue;
        const bool splitI = !ni.isLeaf() && ni.area > minArea;
        const bool splitJ = !nj.isLeaf() && nj.area > minArea;
        const double estimate =
            transferEstimate(ni.centroid, normalI, ni.area, nj.centroid, normalJ, nj.area);
        // Nodes that straddle each other's planes have a misleading centroid estimate, and nodes
        // close for their size are beyond what the fixed quadrature integrates: refine both kinds.
        const bool straddle = estimate == 0;
        const bool nearField = 0.5 * (ni.bounds.diagonal().norm() + nj.bounds.diagonal().norm()) >
                               detail::kNearField * (ni.centroid - nj.centroid).norm();
        auto split = [&]() {
          const bool takeI = splitI && (!splitJ || ni.area >= nj.area);
          const HierarchyNode& parent = takeI ? ni : nj;
          for (std::int32_t child : parent.children)
            stack.push_back({takeI ? static_cast<std::uint32_t>(child) : i,
                             takeI ? j : static_cast<std::uint32_t>(child), eps});
        };
        if ((estimate > eps || straddle || nearField) && (splitI || splitJ)) {
          split();
          continue;
        }
        // A link: the transfer A_big F(big → small), integrating the point-to-node form factor
        // over points on the node with more patches (exact per patch for small nodes);
        // visibility from `rays` rays between points on both.
        const bool iBig = ni.patchCount >= nj.patchCount;
        const std::uint32_t big = iBig ? i : j, small = iBig ? j : i;
        const HierarchyNode& nb = h.node(big);
        const Vec3& normalBig = h.normal(big);
        const Vec3& normalSmall = h.normal(small);
        // Far pairs (radii under a quarter of the distance) vary little over the big node: a
        // quarter of the points integrates them as well.
        const bool far = 0.5 * (ni.bounds.diagonal().norm() + nj.bounds.diagonal().norm()) <
                         0.25 * (ni.centroid - nj.centroid).norm();
        const int points = far ? detail::kKernelPoints / 4 : detail::kKernelPoints;
        h.samplePoints(big, points, w.pointsA);
        // Lambert's closed form per patch only where the small node is near; far away the
        // quadrature over its points is as good and needs no trigonometry.
        w.kernel.reset(h, small, !far);
        double formFactor = 0;
        for (const Vec3& x : w.pointsA) formFactor += w.kernel(x, normalBig);
        formFactor /= points;
        if (formFactor <= 0) continue;
        // Visibility from `count` rays between stratified points on both nodes.
        auto visibilityFrom = [&](int count, int& cast) {
          h.samplePoints(small, count, w.pointsB);
          if (count > points) h.samplePoints(big, count, w.pointsA);
          const int available = std::max(count, points);
          // Each ray weighted by the kernel cos cos / r² of its pair, so the visible part counts
          // by its form factor.
          double weight = 0, seen = 0;
          w.segments.clear();
          w.kernels.clear();
          for (int k = 0; k < count; ++k) {
            const Vec3& x = w.pointsA[static_cast<std::size_t>((k * 7 + 3) % available)];
            const Vec3& y = w.pointsB[static_cast<std::size_t>(k)];
            const Vec3 d = y - x;
            const double cb = normalBig.dot(d), cs = -normalSmall.dot(d);
            if (cb <= 0 || cs <= 0) continue;
            const double r2 = d.squaredNorm();
            w.kernels.push_back(cb * cs / (r2 * r2));
            w.segments.push_back(
                {x + detail::kSurfaceLift * normalBig, y + detail::kSurfaceLift * normalSmall});
          }
          cast = static_cast<int>(w.segments.size());
          w.blocked.resize(w.segments.size());
          m_caster->occludedBatch(w.segments, w.blocked);
          for (std::size_t k = 0; k < w.segments.size(); ++k) {
            weight += w.kernels[k];
            if (!w.blocked[k]) seen += w.kernels[k];
          }
          w.rays += static_cast<std::uint64_t>(cast);
          // No facing ray pair (grazing geometry): the form factor is tiny, keep it unoccluded.
          return weight > 0 ? seen / weight : 1.0;
        };
        int castRays = 0;
        const double unoccluded = nb.area * formFactor;
        // Between rooms: refined to the opening's share of ε, then 4× the rays.
        const bool crossRoom = regions[ni.region].room != regions[nj.region].room;
        if (crossRoom && unoccluded > detail::kOpeningShare * eps && (splitI || splitJ)) {
          split();
          continue;
        }
        double visibility =
            visibilityFrom((crossRoom ? detail::kPartialRayFactor : 1) * rays, castRays);
        // Pairs of one room not fully visible are refined while they could carry light: a few
        // rays between coarse nodes cannot tell "hidden" from "seen past the table", so 0 of n
        // is partial too.
        const bool partial = visibility < 1 && !crossRoom;
        if (partial && unoccluded > detail::kPartialShare * eps && (splitI || splitJ)) {
          split();
          continue;
        }
        // An accepted pair seen in part gets four times the rays, so light past furniture does
        // not come in steps of an eighth.
        if (partial && castRays > 0)
          visibility = visibilityFrom(detail::kPartialRayFactor * rays, castRays);
        if (visibility == 0) continue;
        w.links.push_back({i, j, static_cast<float>(unoccluded * visibility)});
      }
    });
    progress.check();
    current.clear();
    next.combine_each([&](std::vector<NodePair>& left) {
      current.insert(current.end(), left.begin(), left.end());
    });
    // The number of rounds is not known beforehand; report a fraction that approaches 1.
    progress.report(stage, 1.0 - 1.0 / static_cast<double>(++round + 1));
  }

  // Gathered into one array of the final size, each worker's freed once copied: grown by
  // doubling, the copies held the links two or three times over at once.
  std::size_t total = 0;
  work.combine_each([&](const PairWork& w) { total += w.links.size(); });
  std::vector<Link> links;
  links.reserve(total);
  work.combine_each([&](PairWork& w) {
    links.insert(links.end(), w.links.begin(), w.links.end());
    std::vector<Link>().swap(w.links);
    rayCount += w.rays;
    pairCount += w.pairs;
  });
  return links;
}

LinkGraph LinkGraph::build(std::vector<Link> links, const Hierarchy& h) {
  LinkGraph g;
  g.links = std::move(links);
  // A deterministic order whatever the thread schedule was.
  std::sort(g.links.begin(), g.links.end(),
            [](const Link& x, const Link& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  const std::size_t nodes = h.nodes().size();
  g.start.assign(nodes + 1, 0);
  for (const Link& l : g.links) {
    ++g.start[l.a + 1];
    ++g.start[l.b + 1];
  }
  for (std::size_t n = 0; n < nodes; ++n) g.start[n + 1] += g.start[n];
  g.adjacency.assign(g.start.back(), {0, 0.0});
  std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
  for (const Link& l : g.links) {
    g.adjacency[fill[l.a]++] = {l.b, static_cast<float>(l.transfer / h.node(l.a).area)};
    g.adjacency[fill[l.b]++] = {l.a, static_cast<float>(l.transfer / h.node(l.b).area)};
  }
  return g;
}

std::size_t LinkGraph::memoryBytes() const {
  return links.size() * sizeof(Link) + adjacency.size() * sizeof(adjacency[0]) +
         start.size() * sizeof(start[0]);
}

std::optional<LinkGraph> RadiosityModel::refineForLight(const LinkGraph& graph,
                                                        std::span<const double> indirectShare,
                                                        Progress& progress,
                                                        LightRefinementStats& stats) const {
  // The light-independent oracle bounds every link's A·F by ε, which keeps the error of a
  // node's irradiance a small share of its interreflected light. Where that light is all a
  // room gets (a room lit only through its door), it is a share of all its light; where direct
  // light dominates, of little of it. So each link is refined again with ε_light / s, s the
  // share of interreflected light where its nodes are seen (the larger of its two ends).
  const Hierarchy& h = *m_hierarchy;
  const double lightEpsilon = m_settings.lightEpsilon;
  LUXPLAN_CHECK(indirectShare.size() == h.nodes().size());
  std::vector<Link> kept;
  std::vector<NodePair> split;
  kept.reserve(graph.links.size());
  for (const Link& l : graph.links) {
    const double s = std::max(indirectShare[l.a], indirectShare[l.b]);
    if (s <= 0) {
      kept.push_back(l);
      continue;
    }
    // The walk's own tests at the new ε, with the oracle's estimate for the unoccluded A·F: a
    // link is walked again only when the walk would split it.
    const double eps = lightEpsilon / s;
    const HierarchyNode& na = h.node(l.a);
    const HierarchyNode& nb = h.node(l.b);
    if ((na.isLeaf() || na.area <= m_settings.minArea) &&
        (nb.isLeaf() || nb.area <= m_settings.minArea)) {
      kept.push_back(l);
      continue;
    }
    const double estimate =
        transferEstimate(na.centroid, h.normal(l.a), na.area, nb.centroid, h.normal(l.b), nb.area);
    const bool crossRoom = m_mesh.regions[na.region].room != m_mesh.regions[nb.region].room;
    const bool partial = l.transfer < 0.98 * estimate;
    const bool refine = estimate > eps || (crossRoom && estimate > detail::kOpeningShare * eps) ||
                        (partial && !crossRoom && estimate > detail::kPartialShare * eps);
    if (!refine) {
      kept.push_back(l);
      continue;
    }
    split.push_back({l.a, l.b, eps});
    ++stats.splitLinks;
  }
  if (split.empty()) return std::nullopt;
  std::vector<Link> added = walkPairs(std::move(split), "radiosity links for this light", progress,
                                      stats.visibilityRays, stats.candidatePairs);
  kept.reserve(kept.size() + added.size());  // one move to the final size, not a doubling
  kept.insert(kept.end(), added.begin(), added.end());
  std::vector<Link>().swap(added);
  return LinkGraph::build(std::move(kept), h);
}

std::vector<std::pair<Vec3, Vec3>> RadiosityModel::directSamplePoints() const {
  const int samples = std::max(1, m_settings.directSamples);
  std::vector<std::pair<Vec3, Vec3>> points;
  points.reserve(m_mesh.patchCount() * static_cast<std::size_t>(samples));
  for (std::size_t p = 0; p < m_mesh.patchCount(); ++p) {
    const auto& t = m_mesh.triangles[p];
    const Vec3& a = m_mesh.vertices[t[0]];
    const Vec3& b = m_mesh.vertices[t[1]];
    const Vec3& c = m_mesh.vertices[t[2]];
    const Vec3& n = m_mesh.normal(p);
    if (samples < 4) {
      points.emplace_back((a + b + c) / 3 + detail::kSurfaceLift * n, n);
      continue;
    }
    // Centroids of the four midpoint sub-triangles: equal areas, so the plain mean is the integral.
    const Vec3 ab = (a + b) / 2, bc = (b + c) / 2, ca = (c + a) / 2;
    const Vec3 quarters[] = {(a + ab + ca) / 3, (ab + b + bc) / 3, (ca + bc + c) / 3,
                             (ab + bc + ca) / 3};
    for (const Vec3& q : quarters) points.emplace_back(q + detail::kSurfaceLift * n, n);
  }
  return points;
}

}  // namespace luxplan::transport
