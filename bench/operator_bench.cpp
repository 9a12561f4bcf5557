// SPDX-License-Identifier: MIT
// Transport-operator build: sizes, rays, time per stage and peak memory for mounting modes of a
// model, and the operator's ray throughput against a bare Embree occlusion loop on the same
// scene. Usage: operator_bench [MODEL] [--mount M]... [--resolution N]. Prints a table and one
// JSON line. Each configuration builds from scratch (no cache).
#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <sys/resource.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "bare_embree.h"
#include "bench_support.h"
#include "luxplan/io/project.h"
#include "luxplan/transport/operator.h"

using namespace luxplan;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

double peakMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// Rays per second of the bare Embree loop over `segments` (from, to) on the scene.
double bareEmbreeRate(const Scene& s, const std::vector<std::pair<Vec3, Vec3>>& segments) {
  const bench::BareEmbree bare(s);
  std::vector<RTCRay> rays;
  rays.reserve(segments.size());
  for (const auto& [from, to] : segments) rays.push_back(bench::segmentRay(from, to));
  const auto start = Clock::now();
  bare.run(rays);
  return static_cast<double>(rays.size()) / since(start);
}

struct Row {
  std::string mount;
  transport::OperatorStats stats;
  double spacing = 0, candidateSeconds = 0, linkSeconds = 0, totalSeconds = 0, peak = 0,
         operatorRate = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string model = LUXPLAN_BENCH_DEFAULT_MODEL;
  std::vector<std::string> mounts;
  int resolution = 64;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mount" && i + 1 < argc)
      mounts.push_back(argv[++i]);
    else if (a == "--resolution" && i + 1 < argc)
      resolution = std::stoi(argv[++i]);
    else
      model = a;
  }
  if (mounts.empty()) mounts = {"ceiling", "free"};
  Diagnostics diagnostics;
  io::Project project = io::loadProject(model, io::LoadOptions{}, diagnostics);
  bench::ensureLuminaires(project.scene);
  const Scene& scene = project.scene;
  const transport::RayCaster caster(scene);
  const std::vector<transport::GatherPoint> samples =
      bench::gridSamples(project, caster, diagnostics);
  transport::CandidateLuminaire luminaire;
  luminaire.photometry = scene.luminaires.front().photometry;
  luminaire.source = scene.luminaires.front().photometrySource;

  std::vector<Row> rows;
  std::vector<Vec3> someCandidates, patchPoints;
  for (const std::string& mount : mounts) {
    Row row;
    row.mount = mount;
    const auto start = Clock::now();
    transport::CandidateSettings cs;
    transport::parseMountMode(mount, cs);
    cs.resolution = resolution;
    transport::CandidateSet candidates =
        transport::makeCandidates(scene, caster, cs, Progress::none());
    row.candidateSeconds = since(start);
    row.spacing = candidates.spacing;
    auto t = Clock::now();
    const transport::RadiosityModel radiosity(scene, caster, transport::RadiositySettings{},
                                              Progress::none());
    row.linkSeconds = since(t);
    // Candidates for the bare-Embree comparison, made after all rows so that its rays do not
    // count in their peak memory.
    if (someCandidates.empty())
      for (std::size_t k = 0; k < candidates.size();
           k += std::max<std::size_t>(1, candidates.size() / 10000))
        someCandidates.push_back(candidates.positions[k]);
    if (patchPoints.empty())
      for (std::size_t p = 0; p < radiosity.mesh().patchCount(); ++p)
        patchPoints.push_back(radiosity.mesh().centroid(p) + 1e-4 * radiosity.mesh().normal(p));
    const transport::TransportOperator op(radiosity, samples, std::move(candidates), luminaire,
                                          transport::OperatorSettings{}, Progress::none());
    row.stats = op.stats();
    row.totalSeconds = since(start);
    row.peak = peakMiB();
    const double raySeconds = row.stats.directSeconds + row.stats.lightLinkSeconds;
    row.operatorRate =
        raySeconds > 0
            ? static_cast<double>(row.stats.directRays + row.stats.lightLinkRays) / raySeconds
            : 0;
    rows.push_back(row);
  }
  // Segments like the light links': candidates to points on patches.
  std::vector<std::pair<Vec3, Vec3>> segments;
  std::mt19937 random(1);
  std::uniform_int_distribution<std::size_t> pickCandidate(0, someCandidates.size() - 1);
  std::uniform_int_distribution<std::size_t> pickPatch(0, patchPoints.size() - 1);
  for (int k = 0; k < 4'000'000; ++k)
    segments.emplace_back(someCandidates[pickCandidate(random)], patchPoints[pickPatch(random)]);
  const double bare = bareEmbreeRate(scene, segments);

  fmt::print("operator benchmark: {} ({} triangles, {} rooms, {} samples), resolution {}\n", model,
             scene.triangleCount(), scene.rooms.size(), samples.size(), resolution);
  fmt::print("{:<12}{:>8}{:>10}{:>12}{:>9}{:>9}{:>8}{:>8}{:>8}{:>8}{:>8}{:>8}{:>9}{:>9}{:>10}\n",
             "mount", "cell m", "cands", "entries", "T+W MiB", "Mrays", "cand s", "links s",
             "gath s", "imp s", "light s", "prod s", "direct s", "total s", "peak MiB");
  for (const Row& r : rows)
    fmt::print(
        "{:<12}{:>8.3f}{:>10}{:>12}{:>9.1f}{:>9.1f}{:>8.2f}{:>8.2f}{:>8.2f}{:>8.2f}{:>8.2f}{:>8.2f}"
        "{:>9.2f}{:>9.2f}{:>10.0f}\n",
        r.mount, r.spacing, r.stats.candidates, r.stats.storedEntries,
        static_cast<double>(r.stats.memoryBytes) / (1 << 20),
        static_cast<double>(r.stats.directRays + r.stats.lightLinkRays + r.stats.gatherRays) / 1e6,
        r.candidateSeconds, r.linkSeconds, r.stats.gatherSeconds, r.stats.importanceSeconds,
        r.stats.lightLinkSeconds, r.stats.productSeconds, r.stats.directSeconds, r.totalSeconds,
        r.peak);
  fmt::print(
      "ray throughput: bare rtcOccluded1 + TBB {:.2f} Mrays/s on {} candidate-to-patch segments\n",
      bare / 1e6, segments.size());
  for (const Row& r : rows)
    fmt::print(
        "  {:<10} operator direct + light links {:.2f} Mrays/s ({:.0f} % of bare; includes "
        "photometry and "
        "bookkeeping)\n",
        r.mount, r.operatorRate / 1e6, 100 * r.operatorRate / bare);
  std::string json = fmt::format(
      "{{\"benchmark\":\"operator\",\"model\":\"{}\",\"samples\":{},\"resolution\":{},"
      "\"bare_embree_rays_per_s\":{:.0f},\"rows\":[",
      model, samples.size(), resolution, bare);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Row& r = rows[k];
    json += fmt::format(
        "{}{{\"mount\":\"{}\",\"spacing_m\":{:.4f},\"candidates\":{},\"stored_entries\":{},"
        "\"memory_bytes\":{},"
        "\"direct_rays\":{},\"light_link_rays\":{},\"gather_rays\":{},\"light_links\":{},"
        "\"candidate_s\":{:.3f},"
        "\"radiosity_model_s\":{:.3f},\"gather_s\":{:.3f},\"importance_s\":{:.3f},\"light_link_s\":"
        "{:.3f},"
        "\"product_s\":{:.3f},\"direct_s\":{:.3f},\"total_s\":{:.3f},\"peak_rss_mib\":{:.1f},"
        "\"operator_rays_per_s\":{:.0f},\"ratio_to_bare\":{:.4f}}}",
        k ? "," : "", r.mount, r.spacing, r.stats.candidates, r.stats.storedEntries,
        r.stats.memoryBytes, r.stats.directRays, r.stats.lightLinkRays, r.stats.gatherRays,
        r.stats.lightLinks, r.candidateSeconds, r.linkSeconds, r.stats.gatherSeconds,
        r.stats.importanceSeconds, r.stats.lightLinkSeconds, r.stats.productSeconds,
        r.stats.directSeconds, r.totalSeconds, r.peak, r.operatorRate, r.operatorRate / bare);
  }
  fmt::print("{}]}}\n", json);
  return 0;
}
