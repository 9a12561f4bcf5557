// SPDX-License-Identifier: MIT
// A study of one building as the GUI holds it: the project opened, its current luminaires and
// room targets, edits of them, and the latest analysis or design. Analysis and design call the
// same functions as `luxplan analyze` and `luxplan design`, so the numbers are the CLI's.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "luxplan/io/project.h"
#include "luxplan/report/model.h"
#include "luxplan/study/analysis.h"
#include "luxplan/study/design.h"

namespace luxplan::study {

/// Intensity of a photometry along one C-plane pair, for polar plots: `gammaDeg` from 0 (nadir)
/// to 180 in steps, intensity in cd on the C plane (`front`) and on the opposite one (`back`).
struct PolarCurve {
  double cPlaneDeg = 0;
  std::vector<double> gammaDeg;
  std::vector<double> front;  ///< cd on C = cPlaneDeg
  std::vector<double> back;   ///< cd on C = cPlaneDeg + 180
};
PolarCurve polarCurve(const photometry::Photometry& photometry, double cPlaneDeg, int steps = 72);

class Study {
 public:
  /// Opens an IFC, OBJ, floor plan or *.luxplan.json project; throws luxplan::Error naming the
  /// file and place on bad input. Warnings of the import are in diagnostics().
  static std::unique_ptr<Study> open(const std::filesystem::path& file,
                                     const io::LoadOptions& options = {});

  const io::Project& project() const { return m_project; }
  const Scene& scene() const { return m_project.scene; }
  /// Warnings of the import and of the latest analysis or design (not of earlier ones).
  const Diagnostics& diagnostics() const { return m_diagnostics; }

  /// Runs the analysis of the current luminaires with the CLI's defaults (direct light and
  /// interreflections, room surfaces) and keeps it. Throws Cancelled.
  std::shared_ptr<const AnalysisResult> analyze(Progress& progress);
  /// Whether analyze() adds interreflections (hierarchical radiosity; the default) or computes
  /// direct light only, as `luxplan analyze --direct-only`. Part of the state analysis() answers
  /// for.
  void setInterreflections(bool on) { m_interreflections = on; }
  bool interreflections() const { return m_interreflections; }
  /// The analysis of the current state (luminaires, targets, settings), if one was run for this
  /// state, or for one that differs only in room targets (then judged against the current
  /// targets: the light is the same); an edit and its undo find the earlier analysis again.
  std::shared_ptr<const AnalysisResult> analysis() const;

  /// Runs a design on the current project (luminaires are not changed: apply the outcome's
  /// layout with setLuminaires()). Its forward analysis is kept for the layout's state.
  std::shared_ptr<const DesignOutcome> design(const DesignRequest& request, Progress& progress);

  // Edits. Each changes the state; analysis() then answers for the new state.
  /// Moves luminaire `index` (its photometric centre, m).
  void moveLuminaire(std::size_t index, const Vec3& position);
  /// Inserts `luminaire` at `index` (≤ count); throws luxplan::Error when its id is taken.
  void insertLuminaire(std::size_t index, Luminaire luminaire);
  /// Removes and returns luminaire `index`.
  Luminaire removeLuminaire(std::size_t index);
  /// Replaces all luminaires (a design's layout, or its undo).
  void setLuminaires(std::vector<Luminaire> luminaires);
  /// Sets room `room`'s required maintained Em (lx) and U0; empty: the requirements table's.
  void setRoomTarget(std::size_t room, std::optional<double> illuminance,
                     std::optional<double> uniformity);
  /// A luminaire id not used yet: the prefix and the count after the last ("L11" when there are
  /// ten).
  std::string freeLuminaireId(const std::string& prefix = "L") const;
  /// Reads a luminaire from an .ies or .ldt file, pointing down at `position` (m).
  static Luminaire luminaireFromFile(const std::filesystem::path& file, const Vec3& position,
                                     const std::string& id);

  /// Writes the study as a *.luxplan.json project at `file` (atomically: a temporary file, then a
  /// rename); later saves go to the same file. Throws luxplan::Error on I/O errors.
  void save(const std::filesystem::path& file);
  /// The project file saves go to (empty until saved, or the project opened).
  const std::filesystem::path& projectFile() const { return m_projectFile; }
  /// True when edits were made since it was opened or saved.
  bool modified() const { return m_savedKey != stateKey(true, false); }

  /// The compliance report of the current analysis (analysis() must be set).
  report::Report report() const;

 private:
  Study() = default;
  /// Hash of the state an analysis depends on; without targets, of what the light depends on;
  /// without the transport (interreflections or not), of what a project file holds.
  std::uint64_t stateKey(bool withTargets = true, bool withTransport = true) const;
  /// Keeps `result` as the analysis of state `key`, with the warnings of the run that made it.
  void keep(std::uint64_t key, std::uint64_t lightKey, std::shared_ptr<const AnalysisResult> result,
            const Diagnostics& run);

  io::Project m_project;
  Diagnostics m_diagnostics;
  std::vector<std::string> m_importWarnings;
  bool m_interreflections = true;
  std::set<std::string> m_declaredRooms;
  std::filesystem::path m_projectFile;
  std::uint64_t m_savedKey = 0;
  /// By stateKey(); analysis() adds the rejudged ones.
  mutable std::map<std::uint64_t, std::shared_ptr<const AnalysisResult>> m_analyses;
  std::map<std::uint64_t, std::shared_ptr<const AnalysisResult>> m_byLight;  ///< by stateKey(false)
};

}  // namespace luxplan::study
