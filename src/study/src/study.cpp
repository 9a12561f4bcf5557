// SPDX-License-Identifier: MIT
#include "luxplan/study/study.h"

#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <utility>

#include "luxplan/compliance/statistics.h"
#include "luxplan/core/error.h"
#include "luxplan/io/atomic_file.h"
#include "luxplan/photometry/photometry.h"
#include "luxplan/study/project_writer.h"
#include "luxplan/study/report_builder.h"

namespace luxplan::study {

PolarCurve polarCurve(const photometry::Photometry& photometry, double cPlaneDeg, int steps) {
  PolarCurve curve;
  curve.cPlaneDeg = cPlaneDeg;
  for (int k = 0; k <= steps; ++k) {
    const double gamma = 180.0 * k / steps;
    curve.gammaDeg.push_back(gamma);
    curve.front.push_back(photometry.intensity(cPlaneDeg, gamma));
    curve.back.push_back(photometry.intensity(cPlaneDeg + 180, gamma));
  }
  return curve;
}

std::unique_ptr<Study> Study::open(const std::filesystem::path& file,
                                   const io::LoadOptions& options) {
  std::unique_ptr<Study> study(new Study());
  study->m_project = io::loadProject(file, options, study->m_diagnostics);
  study->m_importWarnings = study->m_diagnostics.warnings;
  study->m_declaredRooms = declaredRooms(file);
  // Rooms the loader made for a model without any are declared by a saved project.
  if (io::inputKind(file) != io::InputKind::Project && io::inputKind(file) != io::InputKind::Plan)
    for (const Room& room : study->m_project.scene.rooms)
      if (room.guid.empty() && room.name == study->m_project.name)
        study->m_declaredRooms.insert(room.name);
  if (io::inputKind(file) == io::InputKind::Project) study->m_projectFile = file;
  study->m_savedKey = study->stateKey(true, false);
  return study;
}

// The state an analysis depends on, as the project file would hold it (geometry aside).
std::uint64_t Study::stateKey(bool withTargets, bool withTransport) const {
  const std::string transport = !withTransport ? "" : m_interreflections ? "radiosity" : "direct";
  return std::hash<std::string>{}(
      projectJson(m_project, "study.luxplan.json", m_declaredRooms, withTargets) + transport);
}

std::shared_ptr<const AnalysisResult> Study::analyze(Progress& progress) {
  Diagnostics diagnostics;
  AnalysisOptions options;  // the CLI's defaults
  options.interreflections = m_interreflections;
  auto result = std::make_shared<const AnalysisResult>(
      study::analyze(m_project, {}, options, progress, diagnostics));
  keep(stateKey(), stateKey(false), result, diagnostics);
  return result;
}

std::shared_ptr<const AnalysisResult> Study::analysis() const {
  const std::uint64_t key = stateKey();
  if (const auto it = m_analyses.find(key); it != m_analyses.end()) return it->second;
  // The same light with other targets: the statistics hold, the verdicts are judged again.
  const auto same = m_byLight.find(stateKey(false));
  if (same == m_byLight.end()) return nullptr;
  auto judged = std::make_shared<AnalysisResult>(*same->second);
  for (compliance::RoomResult& room : judged->rooms)
    compliance::rejudgeRoom(room, m_project.scene.rooms[static_cast<std::size_t>(room.room)],
                            m_project.settings);
  m_analyses[key] = judged;
  return judged;
}

std::shared_ptr<const DesignOutcome> Study::design(const DesignRequest& request,
                                                   Progress& progress) {
  Diagnostics diagnostics;
  std::shared_ptr<DesignOutcome> outcome =
      study::design(m_project, m_project.file.string(), request, progress, diagnostics);
  // The forward analysis belongs to the state with the layout applied.
  std::vector<Luminaire> current = std::exchange(m_project.scene.luminaires, outcome->layout);
  const std::uint64_t key = stateKey(), lightKey = stateKey(false);
  m_project.scene.luminaires = std::move(current);
  keep(key, lightKey, std::shared_ptr<const AnalysisResult>(outcome, &outcome->analysis),
       diagnostics);
  return outcome;
}

void Study::keep(std::uint64_t key, std::uint64_t lightKey,
                 std::shared_ptr<const AnalysisResult> result, const Diagnostics& run) {
  m_diagnostics.warnings = m_importWarnings;
  m_diagnostics.warnings.insert(m_diagnostics.warnings.end(), run.warnings.begin(),
                                run.warnings.end());
  // An analysis holds every grid and wall point (a few MB for an apartment): past kKeptAnalyses
  // the older ones are dropped, and an undo that far back analyses again.
  constexpr std::size_t kKeptAnalyses = 32;
  if (m_byLight.size() >= kKeptAnalyses) {
    m_byLight.clear();
    m_analyses.clear();
  }
  m_byLight[lightKey] = result;
  m_analyses[key] = std::move(result);
}

void Study::moveLuminaire(std::size_t index, const Vec3& position) {
  LUXPLAN_CHECK(index < m_project.scene.luminaires.size());
  m_project.scene.luminaires[index].position = position;
}

void Study::insertLuminaire(std::size_t index, Luminaire luminaire) {
  auto& all = m_project.scene.luminaires;
  LUXPLAN_CHECK(index <= all.size());
  for (const Luminaire& l : all)
    if (l.id == luminaire.id) throw Error(luminaire.id, "a luminaire with this id exists");
  all.insert(all.begin() + static_cast<std::ptrdiff_t>(index), std::move(luminaire));
}

Luminaire Study::removeLuminaire(std::size_t index) {
  auto& all = m_project.scene.luminaires;
  LUXPLAN_CHECK(index < all.size());
  Luminaire removed = std::move(all[index]);
  all.erase(all.begin() + static_cast<std::ptrdiff_t>(index));
  return removed;
}

void Study::setLuminaires(std::vector<Luminaire> luminaires) {
  m_project.scene.luminaires = std::move(luminaires);
}

void Study::setRoomTarget(std::size_t room, std::optional<double> illuminance,
                          std::optional<double> uniformity) {
  LUXPLAN_CHECK(room < m_project.scene.rooms.size());
  RoomCalculation& c = m_project.scene.rooms[room].calculation;
  c.targetIlluminance = illuminance;
  c.targetUniformity = uniformity;
}

std::string Study::freeLuminaireId(const std::string& prefix) const {
  // Numbered after the luminaires there are ("L11" for the eleventh), the first free number on.
  for (auto n = m_project.scene.luminaires.size() + 1;; ++n) {
    const std::string id = fmt::format("{}{:02}", prefix, n);
    if (std::none_of(m_project.scene.luminaires.begin(), m_project.scene.luminaires.end(),
                     [&](const Luminaire& l) { return l.id == id; }))
      return id;
  }
}

Luminaire Study::luminaireFromFile(const std::filesystem::path& file, const Vec3& position,
                                   const std::string& id) {
  Luminaire l;
  l.id = id;
  l.position = position;
  l.photometry = std::make_shared<const photometry::Photometry>(photometry::readFile(file));
  l.photometrySource = file.lexically_normal().string();
  l.powerW = l.photometry->metadata().inputPowerW;
  return l;
}

void Study::save(const std::filesystem::path& file) {
  if (io::inputKind(file) != io::InputKind::Project)
    throw Error(file.string(), "a project file name ends in .luxplan.json");
  io::writeFileAtomically(file, projectJson(m_project, file, m_declaredRooms));
  m_projectFile = file;
  m_savedKey = stateKey(true, false);
}

report::Report Study::report() const {
  const auto result = analysis();
  if (!result)
    throw Error(m_project.file.string(), "no analysis of the current layout: analyse it first");
  return buildReport(m_project, *result,
                     {"analyze", m_interreflections, transport::RadiositySettings{}, {}},
                     m_diagnostics);
}

}  // namespace luxplan::study
