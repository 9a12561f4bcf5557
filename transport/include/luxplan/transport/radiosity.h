// SPDX-License-Identifier: MIT
// Hierarchical radiosity (Hanrahan, Salzman & Aupperle 1991): light-independent links between
// hierarchy nodes with visibility from Embree rays, a gather / push-pull solver, and irradiance
// gathered at arbitrary points. Radiosity B and irradiance E in lm/m² (lx).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "luxplan/core/aside_file.h"
#include "luxplan/core/progress.h"
#include "luxplan/core/scene.h"
#include "luxplan/transport/hierarchy.h"
#include "luxplan/transport/patch_mesh.h"
#include "luxplan/transport/ray_caster.h"

namespace luxplan::transport {

/// The Gauss–Seidel sweeps move each region's radiosities this many times as far as a plain
/// sweep would (successive over-relaxation; see solveRadiosity()).
inline constexpr double kOverRelaxation = 1.3;

struct RadiositySettings {
  double patchSize = 0.3;   ///< target patch edge length, m
  double epsilon = 0.01;    ///< refine a link while A_i F_ij (m²) exceeds this
  double minArea = 0.005;   ///< nodes smaller than this (m²) are not split
  int visibilityRays = 8;   ///< stratified rays per link (and per point-to-node link)
  double tolerance = 1e-4;  ///< stop when total radiosity power changes less than this, relative
  int maxIterations = 1000;
  bool gaussSeidel = true;  ///< Gauss–Seidel over regions, over-relaxed (else Jacobi)
  int directSamples = 4;    ///< points per patch for its direct irradiance
  /// Refinement for one lighting (solveAndGatherForLight): passes in which links are refined
  /// again down to A_i F_ij ≤ lightEpsilon / s and points gathered with their oracle scaled
  /// the same way, s the share of interreflected light in the irradiance where they are seen.
  /// 0 passes: the light-independent links and gather alone.
  int lightPasses = 1;
  double lightEpsilon = 0.0015;
};

/// A link from node `a` to node `b`, both directions: `transfer` = A_a F_ab = A_b F_ba (m²),
/// visibility folded in. Single precision, as the adjacency: a form factor estimated with a
/// few rays is good to a per cent, and links are most of a building's memory (12 bytes here
/// and 2 × 8 in the adjacency instead of 16 and 2 × 16: a 99-room building's links 0.96 GB
/// in double).
struct Link {
  std::uint32_t a = 0;
  std::uint32_t b = 0;
  float transfer = 0;
};

struct RadiositySolution;

/// Links with the per-node adjacency the solver gathers over.
struct LinkGraph {
  std::vector<Link> links;
  std::vector<std::uint32_t> start;                        ///< per node, into adjacency
  std::vector<std::pair<std::uint32_t, float>> adjacency;  ///< (other node, F from this node to it)

  /// Sorts the links (a deterministic order) and builds the adjacency.
  static LinkGraph build(std::vector<Link> links, const Hierarchy& hierarchy);
  std::size_t memoryBytes() const;
};

/// What a light-dependent refinement added.
struct LightRefinementStats {
  int passes = 0;                    ///< passes that split links
  std::size_t splitLinks = 0;        ///< links replaced by their children's links
  std::size_t links = 0;             ///< links of the final graph
  std::uint64_t visibilityRays = 0;  ///< rays cast for the new links
  std::uint64_t candidatePairs = 0;
  double seconds = 0;  ///< refinement and re-solves
};

/// Work and size figures of a model.
struct RadiosityStats {
  std::size_t patches = 0, nodes = 0, regions = 0, links = 0;
  std::uint64_t visibilityRays = 0;  ///< rays cast while linking
  std::uint64_t candidatePairs = 0;  ///< node pairs the oracle looked at
  double meshSeconds = 0, linkSeconds = 0;
  std::size_t memoryBytes = 0;   ///< patches, nodes and links
  std::size_t outsideFaces = 0;  ///< scene faces facing no room, left out (PatchMesh::outsideFaces)
  double outsideArea = 0;        ///< their area, m²
  std::size_t smallRegions = 0;  ///< planar regions under the minimum patch area, left out
  double smallArea = 0;          ///< their area, m²
  std::size_t joinedFaces =
      0;                  ///< faces of no room that look into one: patches of it (facingRooms())
  double joinedArea = 0;  ///< their area, m²
  std::size_t exteriorFaces =
      0;                    ///< faces of a room that see only the sky, left out (facingRooms())
  double exteriorArea = 0;  ///< their area, m²
  std::size_t coincidentFaces =
      0;  ///< faces coinciding with a larger region's, left out (PatchMesh::coincidentFaces)
  double coincidentArea = 0;  ///< their area, m²
};

/// The light-independent part: patches, hierarchy and links. Built once per scene and
/// settings; every luminaire layout reuses it.
class RadiosityModel {
 public:
  /// Builds the patches, the hierarchy and, when `withLinks`, the links (else call
  /// buildLinks() before solving; what needs only the hierarchy, such as a cached transport
  /// operator, can skip them).
  RadiosityModel(const Scene& scene, const RayCaster& caster, const RadiositySettings& settings,
                 Progress& progress, bool withLinks = true);

  /// Builds the links if they are not built yet.
  void buildLinks(Progress& progress);
  bool hasLinks() const { return m_linked; }

  const PatchMesh& mesh() const { return m_mesh; }
  const Hierarchy& hierarchy() const { return *m_hierarchy; }
  const std::vector<Link>& links() const { return m_graph.links; }
  const LinkGraph& linkGraph() const { return m_graph; }
  const RadiositySettings& settings() const { return m_settings; }
  const RadiosityStats& stats() const { return m_stats; }
  const RayCaster& caster() const { return *m_caster; }

  /// Per node: the links touching it, as (other node, form factor from this node to it).
  const std::vector<std::uint32_t>& adjacencyStart() const { return m_graph.start; }
  const std::vector<std::pair<std::uint32_t, float>>& adjacency() const {
    return m_graph.adjacency;
  }

  /// `graph` with its links refined for one lighting: down to A_i F_ij ≤ lightEpsilon / s, s
  /// the larger `indirectShare` (per node: the share of interreflected light in the irradiance
  /// where the node is seen) of its two ends. The model itself stays light-independent.
  /// Nothing when no link needed refining (`graph` serves as it is).
  std::optional<LinkGraph> refineForLight(const LinkGraph& graph,
                                          std::span<const double> indirectShare, Progress& progress,
                                          LightRefinementStats& stats) const;

  /// True when light may pass between the two rooms (same room, or neighbours on one storey);
  /// a room of −1 (none) may interact with all.
  bool roomsMayInteract(std::int32_t a, std::int32_t b) const {
    return a < 0 || b < 0 ||
           m_roomsMayInteract[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)];
  }

  /// The room whose volume (footprint, floor to ceiling) holds `position`, −1 for none.
  std::int32_t roomAt(const Vec3& position) const;

  /// The regions holding patches whose room may interact with `room` (every one for −1),
  /// ascending: what a point, a luminaire or a region of that room can exchange light with.
  const std::vector<std::uint32_t>& regionsSeenFrom(std::int32_t room) const {
    return m_regionsSeen[room < 0 ? 0 : static_cast<std::size_t>(room) + 1];
  }

  /// Sample points and the normal of every patch for its direct irradiance
  /// (settings().directSamples per patch, offset a little off the surface), m.
  std::vector<std::pair<Vec3, Vec3>> directSamplePoints() const;

 private:
  /// Drops room pairs that are neighbours by outline but that no ray between them connects.
  void cullHiddenNeighbours();
  /// Two nodes to link, refined while the oracle's A·F exceeds `epsilon`.
  struct NodePair {
    std::uint32_t a, b;
    double epsilon;
  };
  void link(Progress& progress);
  /// Refines the node pairs by the light-independent oracle into links, reporting `stage`.
  std::vector<Link> walkPairs(std::vector<NodePair> pairs, std::string_view stage,
                              Progress& progress, std::uint64_t& rays,
                              std::uint64_t& candidatePairs) const;

  RadiositySettings m_settings;
  const RayCaster* m_caster;
  PatchMesh m_mesh;
  std::unique_ptr<Hierarchy> m_hierarchy;
  LinkGraph m_graph;
  std::vector<std::vector<char>> m_roomsMayInteract;
  std::vector<std::vector<std::uint32_t>> m_regionsSeen;  // [room + 1], see regionsSeenFrom()
  std::vector<Room> m_rooms;                              // the scene's, for roomAt()
  RadiosityStats m_stats;
  bool m_linked = false;
};

/// Radiosity of every node, lm/m².
struct RadiositySolution {
  std::vector<double> radiosity;   ///< per node
  std::vector<double> leafDirect;  ///< direct irradiance per patch, lx
  int iterations = 0;
  double residual = 0;  ///< last relative change of total radiosity power
  bool converged = false;
  double seconds = 0;
};

/// The patches' direct light of the last lighting, per pair (room of the patches, room of the
/// luminaires): a lighting of the same luminaires, each room's scaled by one factor (a design's
/// calibration), sums those parts scaled instead of casting the rays again.
struct DirectLightCache {
  std::vector<Luminaire> luminaires;  ///< of the last lighting (their photometries shared)
  std::vector<std::int32_t> rooms;    ///< the room of each (RadiosityModel::roomAt)
  std::map<std::pair<std::int32_t, std::int32_t>, std::vector<double>>
      parts;     ///< [patch room, luminaire room]
  int hits = 0;  ///< parts served scaled
};

/// Direct irradiance per patch in lx (average over its sample points) from the luminaires. With
/// `cache`, parts whose luminaires are the cached ones (matched by place, in any order) scaled by
/// one factor are taken from it.
std::vector<double> patchDirectIrradiance(const RadiosityModel& model,
                                          std::span<const Luminaire> luminaires, Progress& progress,
                                          DirectLightCache* cache = nullptr);

/// Solves B = ρ (E_direct + Σ F B) by gather and push-pull over the model's links, or over
/// `links` when given (a light-dependent refinement of them).
/// `startRadiosity`, when given, is the radiosity of every node to start the sweeps from (a
/// solution on other links of the same model): the same fixed point, in fewer sweeps.
RadiositySolution solveRadiosity(const RadiosityModel& model, std::vector<double> patchDirect,
                                 Progress& progress, const LinkGraph* links = nullptr,
                                 const std::vector<double>* startRadiosity = nullptr);

/// A point where the indirect irradiance is wanted.
struct GatherPoint {
  Vec3 position;
  Vec3 normal = Vec3(0, 0, 1);
  /// A_s of the oracle A_s F_sq > ε that refines the point's links, m². Points have no area
  /// of their own; 1 m² makes the point oracle refine every node that subtends F > ε / 1 m²,
  /// which keeps the gather within 1–2 % of the reference (see radiosity tests).
  double oracleArea = 1.0;
  std::int32_t room = -1;  ///< room of the point for culling (−1: no culling)
  /// A point of the work plane, where the standard judges Em and U0: solveAndGatherForLight
  /// probes these for the share of interreflected light that decides the refinement. Other
  /// points (a glare observer's eye) are gathered with the refinement of their room and do not
  /// move it: the work plane's numbers do not depend on where the observers stand.
  bool workPlane = true;
};

/// A point gather kept as weights, E_i = Σ weight · B(node) in the walk's order, in chunks of
/// consecutive points; with the points it was made at and the nodes it skipped as dark (B ≤ 0).
/// The walk depends on the points and on which nodes are dark alone, not on the links or the
/// light: a solution dark at least where this one was gathers the same sums from the weights,
/// bit for bit, without a ray (a dark node's subtree adds 0 either way: B ≥ 0, and a node's B
/// is its children's mean), chunk by chunk: a chunk whose points changed (their oracle, when a
/// room's share of interreflected light moved) is walked again, the others are summed. 12 bytes
/// a weight: the 99-room building's 11,113 grid points, 108 MB.
struct GatherCache {
  struct Chunk {
    std::vector<std::uint32_t> start;  ///< per point of the chunk, into node and weight; one more
    std::vector<std::uint32_t> node;
    std::vector<double> weight;
  };
  std::vector<GatherPoint> points;
  std::vector<Chunk> chunks;
  std::vector<bool> dark;
  int hits = 0;  ///< gathers served from the weights
};

/// Indirect irradiance in lx at each point from the solution, with point-to-node links refined by
/// the same oracle and visibility rays. Points are transparent. `rays` counts the rays cast.
/// With `cache`: from its weights where they serve (GatherCache), else walked and kept in it.
std::vector<double> gatherIrradiance(const RadiosityModel& model, const RadiositySolution& solution,
                                     std::span<const GatherPoint> points, Progress& progress,
                                     std::uint64_t* rays = nullptr, GatherCache* cache = nullptr);

/// Interreflected light at points for one lighting, with the links and the gather refined for
/// it (RadiositySettings::lightEpsilon).
struct LightAdaptiveResult {
  RadiositySolution solution;       ///< on the refined links
  std::vector<double> irradiance;   ///< indirect, lx, per point
  std::vector<GatherPoint> points;  ///< the points with the oracle areas they were gathered with
  LightRefinementStats refinement;
  std::uint64_t gatherRays = 0;
  double gatherSeconds = 0;
};

/// The links of the last lighting solveAndGatherForLight refined them for, with the shares they
/// were refined by. A lighting whose rounded shares are each at most these and at least these
/// over √2 (the same luminaires, their outputs scaled by a design's calibration) reuses them,
/// and their shares for the gather's oracle: links at least as fine as a fresh refinement would
/// make, without the walk. Holds one refined graph; belongs to one model.
struct LightRefinementCache {
  const LinkGraph* base = nullptr;  ///< the graph that was refined (the model's)
  std::vector<double> shares;  ///< the rounded shares it was refined by: per room, then the largest
  int passes = 0;
  std::optional<LinkGraph> links;   ///< nullopt: the refinement split nothing
  LightRefinementStats refinement;  ///< of the refinement that made `links`
  int hits = 0;                     ///< refinements saved

  GatherCache gather;       ///< of the last final gather
  DirectLightCache direct;  ///< the patches' direct light of the last lighting

  /// Sets the refined links, the gather's weights and the direct light's parts aside in an
  /// unnamed temporary file in `directory` and frees them, for work between lightings that
  /// needs the memory (a design's search between its forward analyses: about 1 GB of the 100-room
  /// building's). False, keeping them, with why in `reason`, when the file cannot be written.
  /// Meanwhile solveAndGatherForLight() must not be given the cache (it checks).
  bool setAside(const std::filesystem::path& directory, std::string& reason);
  /// Reads them back, bit for bit; throws luxplan::Error when they cannot be.
  void bringBack();
  bool isAside() const { return asideFile.isOpen(); }
  /// Bytes of what setAside() writes, while in memory.
  std::size_t largeBytes() const;

  AsideFile asideFile;                   ///< while set aside
  std::vector<std::size_t> asideCounts;  ///< the arrays' lengths, in the order written
};

/// Solves on the model's links; from a first gather at up to 64 work-plane points per room, the
/// share s of interreflected light in each room (90th percentile; `pointDirect` is each point's
/// direct irradiance, lx), rounded up to a quarter octave; refines the links
/// (RadiosityModel::refineForLight), solves again and gathers at all points with their oracle
/// area scaled by their room's s ε / ε_light. What `analyze` reports. With `cache`, a
/// refinement that serves these shares (LightRefinementCache) is taken from it, else a new one
/// is stored in it.
LightAdaptiveResult solveAndGatherForLight(const RadiosityModel& model,
                                           std::vector<double> patchDirect,
                                           std::span<const GatherPoint> points,
                                           std::span<const double> pointDirect, Progress& progress,
                                           LightRefinementCache* cache = nullptr);

/// The gather as a linear map: for point i, E_i = Σ_k weight[k] · B(node[k]) over
/// k in [start[i], start[i+1]). Independent of the light, so the adjoint solve can use it.
struct GatherWeights {
  std::vector<std::size_t> start;
  std::vector<std::uint32_t> node;
  std::vector<double> weight;  ///< form factor × visibility
};

/// The point-to-node links that gatherIrradiance() uses, as weights (without its pruning of
/// dark nodes, which changes no result).
GatherWeights gatherWeights(const RadiosityModel& model, std::span<const GatherPoint> points,
                            Progress& progress, std::uint64_t* rays = nullptr);

/// Unoccluded form factor estimate between two node-like areas: centroids, normals, areas.
/// G = A_a A_b cos_a cos_b / (π r² + max(A_a, A_b)), the disk-regularised kernel (m²).
double transferEstimate(const Vec3& ca, const Vec3& na, double areaA, const Vec3& cb,
                        const Vec3& nb, double areaB);

}  // namespace luxplan::transport
