// SPDX-License-Identifier: MIT
#include "luxplan/study/operator_study.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>

#include "luxplan/core/error.h"
#include "luxplan/photometry/formats.h"
#include "luxplan/photometry/photometry.h"
#include "luxplan/study/analysis.h"

namespace luxplan::study {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

}  // namespace

std::filesystem::path cacheDirectory(const std::string& requested) {
  if (!requested.empty()) return requested;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "luxplan";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "luxplan";
  return std::filesystem::temp_directory_path() / "luxplan-cache";
}

OperatorStudy buildOperatorStudy(const io::Project& project, const std::string& sceneArgument,
                                 const OperatorRequest& request, Progress& progress,
                                 Diagnostics& diagnostics) {
  const auto start = Clock::now();
  const Scene& scene = project.scene;
  OperatorStudy st;
  transport::parseMountMode(request.mount, st.candidateSettings);
  if (request.resolution) st.candidateSettings.resolution = *request.resolution;
  if (request.spacing) st.candidateSettings.spacing = *request.spacing;
  st.candidateSettings.clearance = request.clearance;
  if (!request.rooms.empty()) {
    st.candidateSettings.rooms.assign(scene.rooms.size(), 0);
    for (std::int32_t r : request.rooms)
      st.candidateSettings.rooms.at(static_cast<std::size_t>(r)) = 1;
  }

  // The luminaire every candidate stands for: the request's photometry, else the project's first.
  if (!request.photometry.empty()) {
    st.luminaire.photometry =
        std::make_shared<const photometry::Photometry>(photometry::readFile(request.photometry));
    st.luminaire.source = request.photometry;
  } else if (!scene.luminaires.empty()) {
    st.luminaire.photometry = scene.luminaires.front().photometry;
    st.luminaire.source = scene.luminaires.front().photometrySource;
    st.luminaire.aim = scene.luminaires.front().aim;
    st.luminaire.spinDeg = scene.luminaires.front().spinDeg;
  } else {
    // Nothing named and none in the model (an IFC file without light fixtures): a general-
    // lighting luminaire, said so.
    st.luminaire.photometry =
        std::make_shared<const photometry::Photometry>(photometry::defaultLuminaire());
    st.luminaire.source = photometry::kDefaultLuminaire;
    const photometry::Metadata& m = st.luminaire.photometry->metadata();
    diagnostics.warn(fmt::format(
        "{}: no luminaire given and none in the model: placing the built-in luminaire "
        "\"{}\" ({} {}, a direct/indirect pendant, {:.0f} lm, {:.1f} W); choose a "
        "luminaire by its photometry file ({})",
        sceneArgument, photometry::kDefaultLuminaire,
        m.manufacturer.substr(0, m.manufacturer.find("  ")), m.name,
        st.luminaire.photometry->flux(), m.inputPowerW, photometry::extensionsInWords()));
  }

  st.caster = std::make_unique<transport::RayCaster>(scene);
  auto t = Clock::now();
  st.grids = roomGrids(project, *st.caster, diagnostics, request.rooms);
  st.samples = gridSamples(st.grids);
  transport::CandidateSet candidates =
      transport::makeCandidates(scene, *st.caster, st.candidateSettings, progress);
  st.candidateSeconds = since(t);
  if (candidates.size() == 0) {
    double highest = 0;
    for (const Room& room : scene.rooms) highest = std::max(highest, room.height);
    if (st.candidateSettings.mode == transport::MountMode::Pendant &&
        st.candidateSettings.pendantHeight >= highest)
      throw Error(sceneArgument,
                  fmt::format("no candidate cells: the pendant height {} m is not below any room's "
                              "ceiling (the highest room is {:.2f} m)",
                              st.candidateSettings.pendantHeight, highest));
    throw Error(
        sceneArgument,
        fmt::format("no candidate cells: every cell is within {} m of a surface (try a finer "
                    "candidate spacing or a smaller clearance)",
                    request.clearance));
  }

  t = Clock::now();
  st.model =
      std::make_unique<transport::RadiosityModel>(scene, *st.caster, request.radiosity, progress,
                                                  /*withLinks=*/false);
  st.meshSeconds = since(t);
  const std::uint64_t key = transport::TransportOperator::key(*st.model, st.samples, candidates,
                                                              st.luminaire, request.op);
  st.cacheFile = cacheDirectory(request.cache) / fmt::format("operator-{:016x}.luxop", key);
  if (!request.noCache) {
    t = Clock::now();
    std::string reason;
    st.op = transport::TransportOperator::load(st.cacheFile, *st.model, st.samples, candidates,
                                               st.luminaire, request.op, reason);
    st.loadSeconds = since(t);
    st.cacheState = st.op ? "hit" : "miss (" + reason + ")";
    if (!st.op && reason != "no such file")
      diagnostics.warn(st.cacheFile.string() + ": not used, recomputed: " + reason);
  }
  if (!st.op) {
    t = Clock::now();
    st.model->buildLinks(progress);
    st.linkSeconds = since(t);
    st.op.emplace(*st.model, st.samples, std::move(candidates), st.luminaire, request.op, progress);
    if (!request.noCache) {
      try {
        st.op->save(st.cacheFile);
      } catch (const Error& e) {
        diagnostics.warn(std::string("operator cache not written: ") + e.what());
      }
    }
  }
  st.totalSeconds = since(start);
  return st;
}

}  // namespace luxplan::study
