// SPDX-License-Identifier: MIT
#include "luxplan/study/design.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/parallel_for.h>

#include <Eigen/SparseCore>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <tuple>

#include "count_search.h"
#include "glare_estimate.h"
#include "luxplan/compliance/statistics.h"
#include "luxplan/core/error.h"
#include "luxplan/core/memory.h"
#include "luxplan/core/setting.h"
#include "luxplan/io/json_file.h"
#include "luxplan/photometry/photometry.h"
#include "luxplan/study/room_selection.h"
#include "luxplan/transport/direct_light.h"

namespace luxplan::study {
namespace {

using Clock = std::chrono::steady_clock;

// Weights of the annealing cost's room terms for room targets (DesignSettings). Power: a layout
// that needs 10 % more light than the lumen method's estimate costs 0.05 more, what the
// illumination difference of a ten-light design changes by with one light misplaced. U0: a room
// with a tenth of the grid 5 % short of its U0 costs 0.05, as much as saving a tenth of the
// power: uniformity is not traded for power.
constexpr double kPowerWeight = 0.5;
constexpr double kUniformityWeight = 10.0;
// What designs aim at, × the required U0 (operator against forward analysis: up to 0.02 apart
// at U0 ≈ 0.4 on FZK-Haus).
constexpr double kUniformityMargin = 1.05;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Computed illuminance (no maintenance factor) of `luminaires` at the samples: direct plus
// interreflections on the study's radiosity model, as `analyze` computes them.
Eigen::VectorXd forwardIlluminance(OperatorStudy& study, const std::vector<Luminaire>& luminaires,
                                   Progress& progress) {
  std::vector<transport::SamplePoint> points;
  for (const auto& s : study.samples) points.push_back({s.position, s.normal});
  const std::vector<double> direct =
      transport::directIlluminance(luminaires, points, *study.caster, progress);
  study.model->buildLinks(progress);
  const std::vector<double> indirect =
      transport::solveAndGatherForLight(
          *study.model, transport::patchDirectIrradiance(*study.model, luminaires, progress),
          study.samples, direct, progress)
          .irradiance;
  Eigen::VectorXd e(static_cast<Eigen::Index>(points.size()));
  for (std::size_t k = 0; k < points.size(); ++k)
    e[static_cast<Eigen::Index>(k)] = direct[k] + indirect[k];
  return e;
}

// A painted goal: {"regions": [{"polygon": [[x, y], ...], "E_lx": maintained lx}], "outside":
// "ignore" | "dark"}. Samples inside a region take its value (the last region listed wins);
// outside them they are left out of the cost ("ignore", the default) or asked to be dark.
void paintGoal(const std::filesystem::path& file, const OperatorStudy& study, double mf,
               optimize::Goal& goal, Diagnostics& diagnostics) {
  const nlohmann::json root = io::readJsonFile(file);
  const io::JsonObject doc(root, file.string(), "");
  const std::string outside = doc.optionalString("outside").value_or("ignore");
  doc.optionalString("format");  // "luxplan-goal-paint", informative
  if (const auto unit = doc.optionalString("unit"); unit && *unit != "m")
    throw Error(file.string(),
                doc.pointer("unit") + ": \"" + *unit + "\": painted regions are in m");
  if (outside != "ignore" && outside != "dark")
    throw Error(file.string(),
                doc.pointer("outside") + ": \"" + outside + "\" is not ignore or dark");
  std::vector<std::pair<Polygon2, double>> regions;
  doc.forEachObject("regions", [&](const io::JsonObject& region) {
    region.optionalString("name");
    const Polygon2 polygon = region.polygon("polygon");
    const double e = region.numberIn("E_lx", 0.0, 1e6);
    regions.emplace_back(polygon, e);
    region.finish(diagnostics);
  });
  doc.finish(diagnostics);
  if (regions.empty()) throw Error(file.string(), "/regions: no region to paint");
  std::size_t painted = 0;
  for (std::size_t s = 0; s < study.samples.size(); ++s) {
    const auto k = static_cast<Eigen::Index>(s);
    std::optional<double> value;
    for (const auto& [polygon, e] : regions)
      if (contains(polygon, study.samples[s].position.head<2>())) value = e;
    if (value) {
      goal.target[k] = *value / mf;
      ++painted;
    } else {
      goal.target[k] = 0;
      if (outside == "ignore") goal.weight[k] = 0;
    }
  }
  if (painted == 0) throw Error(file.string(), "/regions: no grid point lies inside any region");
}

// The candidate luminaire at every position of `d` that its output leaves on, at that output.
std::vector<Luminaire> lightsOf(const OperatorStudy& study, const optimize::DesignResult& d) {
  std::vector<Luminaire> lights;
  for (std::size_t j = 0; j < d.positions.size(); ++j) {
    const double scale = d.emittance[static_cast<Eigen::Index>(j)];
    if (!(scale > 0)) continue;  // NNLS switched it off
    Luminaire l = study.luminaire.at(d.positions[j]);
    l.photometry =
        std::make_shared<const photometry::Photometry>(study.luminaire.photometry->scaled(scale));
    l.powerW = l.photometry->metadata().inputPowerW;
    lights.push_back(std::move(l));
  }
  return lights;
}

// The layout: lightsOf(d), with ids D01, D02, ... that none of `kept` has.
std::vector<Luminaire> layoutOf(const OperatorStudy& study, const optimize::DesignResult& d,
                                const std::vector<Luminaire>& kept) {
  std::set<std::string> taken;
  for (const Luminaire& l : kept) taken.insert(l.id);
  int number = 0;
  std::vector<Luminaire> layout = lightsOf(study, d);
  for (Luminaire& l : layout) {
    do l.id = fmt::format("D{:02}", ++number);
    while (taken.count(l.id) > 0);
  }
  return layout;
}

// Grid points that no candidate cell lights: their largest entry in T is 0 or below this share
// of the median of their room's points' largest entries (through reflections every point of an
// open room gets some per cent of the light that reaches it directly).
constexpr double kUnlitShare = 1e-4;

// A forward check's memory against the search's. The check's analyses need the operator's T
// alone, so its importance W is set aside (TransportOperator::setImportanceAside) while they
// run; the search needs W and not the light cache the analyses keep between lightings, which
// is set aside until the next check (LightRefinementCache::setAside). `warn` is told once
// when either stays in memory, and why. Leaving a check by an exception (a cancelled analysis)
// brings W back as far as it can; the light cache lives no longer than the design.
class CheckMemory {
 public:
  CheckMemory(transport::TransportOperator& op, transport::LightRefinementCache& cache,
              std::filesystem::path directory, std::function<void(const std::string&)> warn)
      : m_op(op), m_cache(cache), m_directory(std::move(directory)), m_warn(std::move(warn)) {}

  // The check begins: W aside, the light cache back.
  void enter() {
    m_inside = true;
    std::string reason;
    if (!m_op.setImportanceAside(m_directory, reason))
      m_warn("the operator's importance stays in memory during the forward analyses: " + reason);
    if (m_cache.isAside()) m_cache.bringBack();
  }
  // The check is done: the light cache aside, W back.
  void leave() {
    std::string reason;
    if (!m_cache.setAside(m_directory, reason))
      m_warn("the forward analyses' light cache stays in memory during the search: " + reason);
    if (m_op.importanceAside()) m_op.bringImportanceBack();
    m_inside = false;
  }
  ~CheckMemory() {
    try {
      if (m_inside && m_op.importanceAside()) m_op.bringImportanceBack();
    } catch (...) {
      // Unwinding already: W stays out, and the operator checks that it is not used so.
    }
  }
  CheckMemory(const CheckMemory&) = delete;
  CheckMemory& operator=(const CheckMemory&) = delete;

 private:
  transport::TransportOperator& m_op;
  transport::LightRefinementCache& m_cache;
  std::filesystem::path m_directory;
  std::function<void(const std::string&)> m_warn;
  bool m_inside = false;
};

std::vector<char> unlitSamples(const transport::TransportOperator& op) {
  const auto& samples = op.samples();
  std::vector<float> most(samples.size(), 0.0f);
  const transport::BlockMatrix& T = op.matrix();
  for (std::size_t c = 0; c < T.cols(); ++c)
    T.forEachSegment(c, [&](std::size_t first, const float* values, std::size_t count) {
      for (std::size_t k = 0; k < count; ++k)
        most[first + k] = std::max(most[first + k], values[k]);
    });
  std::map<std::int32_t, std::vector<float>> byRoom;
  for (std::size_t s = 0; s < samples.size(); ++s) byRoom[samples[s].room].push_back(most[s]);
  std::map<std::int32_t, float> median;
  for (auto& [room, values] : byRoom) {
    auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
    std::nth_element(values.begin(), middle, values.end());
    median[room] = *middle;
  }
  std::vector<char> unlit(samples.size(), 0);
  for (std::size_t s = 0; s < samples.size(); ++s)
    unlit[s] = !(most[s] > 0) || most[s] < kUnlitShare * median[samples[s].room] ? 1 : 0;
  return unlit;
}

// The count search of --lights auto, room by room: each room's lights are designed on its own
// samples (optimize::designRoom) against the light the other rooms' current lights give it, so a
// room's search costs what a design of its few lights costs, rooms are searched in parallel,
// and a room that changes leaves the others' designs alone. Rooms barely light each other
// (through doors and open sides), so what one room's design assumes of its neighbours is
// checked on the whole layout after each step (the operator, then the forward analysis).
//
// Glare: the operator sees only the work plane, so the first designs are rated by the forward
// analysis alone. From then on each room's designs are also rated for UGR with the observers and
// background luminances of its last analysis (detail::GlareModel), so a room that failed on glare
// is searched again to the count (more lights at lower output each, placed anew) whose UGR the
// estimate puts within UGR_L, and no room passes the search with a glare the analysis then fails.
struct RoomSearch {
  RoomSearch(const transport::TransportOperator& o, const optimize::Goal& g,
             const optimize::DesignSettings& s,
             std::function<AnalysisResult(optimize::DesignResult&)> check,
             std::function<void(const std::string&)> l, std::vector<DesignAttempt>& t, Progress& p)
      : op(o),
        goal(g),
        settings(s),
        fixed(Eigen::VectorXd::Zero(g.target.size())),
        forwardCheck(std::move(check)),
        log(std::move(l)),
        tried(t),
        progress(p) {}

  const transport::TransportOperator& op;
  const optimize::Goal& goal;
  const optimize::DesignSettings& settings;
  Eigen::VectorXd fixed;  // light of the luminaires kept outside the designed rooms, per sample
  std::vector<int> start,
      most;  // per room: where the count search starts, the most lights it gives
  std::vector<std::string> names;  // per room, for the log
  std::function<AnalysisResult(optimize::DesignResult&)> forwardCheck;
  std::function<void(const std::string&)> log;
  std::vector<DesignAttempt>& tried;
  Progress& progress;
  bool refine = true;
  double flux = 0;  // lm of the candidate luminaire at output 1
  // Per room: its glare as the last forward analysis rated it (empty before one, or not rated),
  // and the UGR of a design of it by that rating, given the design's flux (lightFlux).
  std::vector<detail::GlareModel> glare;
  std::function<double(const detail::GlareModel&, const optimize::DesignResult&, double)> rateGlare;
  // Per room: whether a forward analysis failed it on glare. Its designs are then rated against
  // UGR_L less kGlareMargin: the rating was 0.17-0.46 off the next analysis's UGR (docs/glare.md),
  // and a 99-room building's open-plan office rated 18.8 came out 19.1, which cost the whole
  // building one more round of search and forward analysis.
  std::vector<char> failedGlare;
  static constexpr double kGlareMargin = 0.5;
  double glareLimit(std::size_t r) const {
    return glare[r].limit - (r < failedGlare.size() && failedGlare[r] ? kGlareMargin : 0.0);
  }

  // The flux of a design's lights, lm.
  double lightFlux(const optimize::DesignResult& d) const {
    return flux * d.emittance.cwiseMax(0.0).sum();
  }

  struct Room {
    int lights = 0;  // 0: not designed (no candidates or grid)
    bool pass = false;
    bool lit = false;  // passes by the operator (Em and U0); `pass` also on glare
    bool refined = false;
    double em = 0, u0 = 0;      // by the operator, with the background of its design
    std::optional<double> ugr;  // by the room's glare model, when it has one
    optimize::DesignResult design;
    Eigen::MatrixXd columns;  // op.evaluate(design.positions)
  };
  std::vector<Room> room;
  std::mutex mutex;  // of the log and the two totals trials add to from worker threads
  double indexSeconds = 0, coarseSeconds = 0, refineSeconds = 0;
  int refineEvaluations = 0;  // every refinement's, kept or not

  void say(const std::string& line) {
    if (!log) return;
    std::lock_guard lock(mutex);
    log(line);
  }

  // The light every designed room's lights and the kept luminaires give, at every sample.
  Eigen::VectorXd total() const {
    Eigen::VectorXd e = fixed;
    for (const Room& r : room)
      if (r.lights > 0) e += r.design.illuminance;
    return e;
  }

  // One design of room r with n lights against `background`; whether the room passes, by the
  // operator, with that background, and by its glare model when it has one.
  // `chosen`: the design to refine instead of annealing one (optimize::designRoom's start).
  // A design that passes by the operator and fails on glare is refined (Nelder–Mead moves the
  // lights, the glare not in its cost but their spread is), then annealed again from another
  // seed and refined, up to kGlareSeeds seeds, and the one of least UGR kept: at one count,
  // where the lights fall moves the worst view by up to 2 (a 7 × 5 m office with 10 lights:
  // 16.0 annealed, 14.1 refined).
  static constexpr int kGlareSeeds = 3;
  Room trial(std::size_t r, int n, const Eigen::VectorXd& background, bool refined,
             const optimize::DesignResult* chosen = nullptr) {
    Room best = designOnce(r, n, background, refined, chosen, 0);
    auto keep = [&best](Room d) {
      if ((d.lit && !best.lit) || (d.lit && d.ugr && best.ugr && *d.ugr < *best.ugr))
        best = std::move(d);
    };
    auto done = [&] { return best.pass || !best.lit || !best.ugr; };
    if (!refined && refine && !done()) keep(designOnce(r, n, background, true, &best.design, 0));
    for (int attempt = 1; !chosen && attempt < kGlareSeeds && !done(); ++attempt) {
      Room d = designOnce(r, n, background, refined, nullptr, attempt);
      if (!refined && refine && d.lit && !d.pass)
        d = designOnce(r, n, background, true, &d.design, attempt);
      keep(std::move(d));
    }
    return best;
  }

  Room designOnce(std::size_t r, int n, const Eigen::VectorXd& background, bool refined,
                  const optimize::DesignResult* chosen, int attempt) {
    optimize::DesignSettings s = settings;
    s.refine = refined;
    // Each room its own random sequence, whatever the others do.
    s.seed = settings.seed * 1000 + r + 1'000'000u * static_cast<unsigned>(attempt);
    Room d;
    d.lights = n;
    d.refined = refined;
    d.design = optimize::designRoom(op, goal, s, r, n, background, progress, chosen);
    {
      std::lock_guard lock(mutex);
      indexSeconds += d.design.indexSeconds;
      refineEvaluations += d.design.refineEvaluations;
    }
    d.columns = op.evaluate(d.design.positions);
    const optimize::RoomCompliance c =
        optimize::roomCompliance(op, d.design.illuminance + background, settings);
    d.lit = c.pass[r];
    d.em = c.em[r];
    d.u0 = c.u0[r];
    d.pass = d.lit;
    if (r < glare.size() && !glare[r].observers.empty() && rateGlare) {
      d.ugr = rateGlare(glare[r], d.design, lightFlux(d.design));
      d.pass = d.lit && *d.ugr <= glareLimit(r);
    }
    return d;
  }

  // The count search of room r against `background` (detail::searchCount), never below
  // `lowest` nor above most[r]. A 140-light open-plan room, short of its U0 and not its Em, takes
  // 14 designs; a room short of its Em from the lumen method's count (a tall room, a dark one)
  // goes to about the count it needs at once.
  Room searchRoom(std::size_t r, const Eigen::VectorXd& background, int from, int lowest) {
    const auto started = Clock::now();
    detail::CountSearch<Room> found =
        detail::searchCount<Room>(from, lowest, most[r], settings.rooms[r].em,
                                  [&](int n) { return trial(r, n, background, false); });
    Room& best = found.best;
    const int n = found.lights;
    const std::vector<int>& counts = found.counts;
    std::string verdict = best.pass ? "passes" : "fails";
    if (!best.pass) verdict += " at the most lights the search gives it: " + whyFails(r, best);
    const std::string ugr =
        best.ugr && best.pass
            ? fmt::format(", UGR {:.1f} by the last analysis's observers", *best.ugr)
            : "";
    say(fmt::format(
        "  {}: {} light{} ({}; by the operator: Em {:.0f} lx, U0 {:.2f}{}; tried {}) in {:.1f} s",
        names[r], n, n == 1 ? "" : "s", verdict, best.em, best.u0, ugr, fmt::join(counts, ", "),
        since(started)));
    return std::move(best);
  }

  // Why room r fails with the design `d` at its most lights.
  std::string whyFails(std::size_t r, const Room& d) const {
    const optimize::RoomTarget& target = settings.rooms[r];
    const std::size_t cells = op.candidates().roomStart[r + 1] - op.candidates().roomStart[r];
    std::string why;
    if (d.em < target.em * 0.999) {
      const bool full = d.design.emittance.size() > 0 &&
                        d.design.emittance.maxCoeff() >= settings.maxEmittance * 0.999;
      why = fmt::format(
          "Em {:.0f} of {:.0f} lx{}", d.em, target.em,
          full ? " with its lights at their rated output (too little light per luminaire)" : "");
    } else if (d.u0 < target.u0) {
      why = fmt::format("U0 {:.2f} of {:.2f} (grid points its candidate cells light poorly)", d.u0,
                        target.u0);
    } else if (d.ugr) {
      why = fmt::format(
          "UGR {:.1f} over {:.1f} by the last analysis's observers (a luminaire of lower luminance "
          "is needed)",
          *d.ugr, glareLimit(r));
    }
    if (static_cast<std::size_t>(d.lights) >= cells)
      why += fmt::format("; all {} candidate cells used", cells);
    return why;
  }

  // The rooms' designs as one layout.
  optimize::DesignResult assemble() const {
    optimize::DesignResult d;
    std::vector<double> emittance;
    d.illuminance = total() - fixed;
    for (const Room& r : room) {
      if (r.lights == 0) continue;
      d.cells.insert(d.cells.end(), r.design.cells.begin(), r.design.cells.end());
      d.positions.insert(d.positions.end(), r.design.positions.begin(), r.design.positions.end());
      d.rooms.insert(d.rooms.end(), r.design.rooms.begin(), r.design.rooms.end());
      emittance.insert(emittance.end(), r.design.emittance.begin(), r.design.emittance.end());
    }
    d.emittance = Eigen::Map<const Eigen::VectorXd>(emittance.data(),
                                                    static_cast<Eigen::Index>(emittance.size()));
    d.error = d.coarseError = d.cost = optimize::normalizedError(d.illuminance + fixed, goal);
    return d;
  }

  // Outputs of `layout` (as assemble() ordered them) back to the rooms.
  void takeOutputs(const optimize::DesignResult& layout) {
    Eigen::Index j = 0;
    for (Room& r : room) {
      if (r.lights == 0) continue;
      const Eigen::Index k = r.design.emittance.size();
      r.design.emittance = layout.emittance.segment(j, k);
      r.design.illuminance = r.columns * r.design.emittance;
      j += k;
    }
  }

  // The rooms' outputs scaled together (each room's light reaches its neighbours, so together
  // they need less); which rooms pass, by the operator.
  optimize::RoomCompliance together(bool record) {
    optimize::DesignResult layout = assemble();
    optimize::scaleToTargets(op, layout, settings, fixed);
    takeOutputs(layout);
    layout = assemble();
    const optimize::RoomCompliance c =
        optimize::roomCompliance(op, layout.illuminance + fixed, settings);
    std::vector<int> perRoom;
    bool refinedAll = true;
    for (const Room& r : room) {
      perRoom.push_back(r.lights);
      refinedAll = refinedAll && (r.lights == 0 || r.refined);
    }
    if (record)
      tried.push_back(
          {static_cast<int>(layout.positions.size()), refinedAll, layout.error, c.all, perRoom});
    return c;
  }

  // Runs `work(r)` for the rooms in `which`, in parallel, reporting progress as `stage`.
  template <typename F>
  void forRooms(const std::vector<std::size_t>& which, const std::string& stage, F&& work) {
    std::atomic<std::size_t> done{0};
    progress.report(stage, 0);
    tbb::parallel_for(std::size_t{0}, which.size(), [&](std::size_t i) {
      work(which[i]);
      progress.report(stage, static_cast<double>(++done) / static_cast<double>(which.size()));
    });
    progress.check();
  }

  std::vector<std::size_t> failing(const optimize::RoomCompliance& c,
                                   const std::vector<std::size_t>& among) const {
    std::vector<std::size_t> out;
    for (std::size_t r : among)
      if (r < c.pass.size() && !c.pass[r] && room[r].lights > 0) out.push_back(r);
    return out;
  }

  int lights() const {
    int n = 0;
    for (const Room& r : room) n += r.lights;
    return n;
  }

  std::size_t passing(const optimize::RoomCompliance& c) const {
    return static_cast<std::size_t>(std::count(c.pass.begin(), c.pass.end(), true));
  }

  // The search; `result` receives the layout, the forward analysis of it is returned.
  AnalysisResult run(optimize::DesignResult& result) {
    room.assign(start.size(), Room{});
    glare.assign(start.size(), detail::GlareModel{});
    failedGlare.assign(start.size(), 0);
    std::vector<std::size_t> all;
    for (std::size_t r = 0; r < start.size(); ++r)
      if (start[r] > 0) all.push_back(r);
    std::vector<std::size_t> todo = all;
    std::vector<int> lowest(start.size(), 1);
    AnalysisResult analysis;
    for (int round = 0;; ++round) {
      // The rooms to search, each against the light of the others' current lights (none before
      // the first designs).
      auto started = Clock::now();
      const Eigen::VectorXd before = total();
      say(fmt::format("Searching {} room{} ({}):", todo.size(), todo.size() == 1 ? "" : "s",
                      round == 0 ? "each on its own light" : "with the light of the others"));
      forRooms(todo, "design: rooms", [&](std::size_t r) {
        const Eigen::VectorXd background =
            room[r].lights > 0 ? Eigen::VectorXd(before - room[r].design.illuminance) : before;
        room[r] = searchRoom(r, background, round == 0 ? start[r] : lowest[r], lowest[r]);
      });
      // Together: a room can fail with its neighbours' light (its own lights dimmed, its U0
      // changed); it is searched again against that light, with no fewer lights.
      auto sayTogether = [&](const optimize::RoomCompliance& c, const char* what) {
        say(fmt::format("{}: {} lights, {} of {} rooms pass by the operator", what, lights(),
                        passing(c), c.pass.size()));
      };
      optimize::RoomCompliance c = together(true);
      sayTogether(c, "Together");
      for (int sweep = 0; sweep < 3; ++sweep) {
        const std::vector<std::size_t> again = failing(c, all);
        if (again.empty()) break;
        const Eigen::VectorXd now = total();
        forRooms(again, "design: rooms again", [&](std::size_t r) {
          room[r] = searchRoom(r, now - room[r].design.illuminance, room[r].lights, room[r].lights);
        });
        c = together(true);
        sayTogether(c, "Together");
      }
      coarseSeconds += since(started);
      // Refinement of the rooms searched this round, each against the others' light; a room
      // keeps its refined design only if it still passes, alone and together.
      if (refine) {
        started = Clock::now();
        std::vector<Room> previous = room;
        const Eigen::VectorXd now = total();
        forRooms(todo, "design: refinement", [&](std::size_t r) {
          Room refined =
              trial(r, room[r].lights, now - room[r].design.illuminance, true, &room[r].design);
          if (refined.pass || !room[r].pass) room[r] = std::move(refined);
        });
        c = together(true);
        const std::vector<std::size_t> worse = failing(c, todo);
        bool reverted = false;
        for (std::size_t r : worse)
          if (previous[r].pass) {
            room[r] = std::move(previous[r]);
            reverted = true;
          }
        if (reverted) c = together(true);
        refineSeconds += since(started);
        sayTogether(c, "Refined");
      }
      // The forward analysis; a room that fails there gets one more light, and only those rooms
      // are searched again.
      result = assemble();
      analysis = forwardCheck(result);
      takeOutputs(result);
      std::size_t forwardPassing = 0;
      todo.clear();
      std::vector<std::string> failed;
      for (const compliance::RoomResult& a : analysis.rooms) {
        forwardPassing += a.pass ? 1 : 0;
        const auto r = static_cast<std::size_t>(a.room);
        if (r >= room.size() || room[r].lights == 0) continue;
        glare[r] = detail::glareModel(a.glare, lightFlux(room[r].design));
        if (a.glare.verdict == compliance::Verdict::Fail) failedGlare[r] = 1;
        if (a.pass) continue;
        // Ra is the luminaire's: no count of lights mends it.
        const bool again = compliance::failsOnLight(a) && room[r].lights < most[r];
        failed.push_back(fmt::format("{} ({}{})", names[r],
                                     fmt::join(compliance::failures(a), ", "),
                                     again                         ? ""
                                     : compliance::failsOnLight(a) ? "; at the most lights"
                                                                   : "; not searched again"));
        if (again) {
          lowest[r] = room[r].lights + 1;
          todo.push_back(r);
        }
      }
      say(fmt::format("Forward analysis: {} of {} rooms pass{}{}", forwardPassing,
                      analysis.rooms.size(),
                      failed.empty() ? "" : "; failing: ", fmt::join(failed, "; ")));
      // A room the operator fails after the refinement is searched again in the next round's
      // sweeps: it does not end the search for the rooms the forward analysis failed (the
      // 99-room building's three open-plan offices over their UGR_L were left failing because
      // one room failed by the operator after the refinement, 98 of 99).
      if (todo.empty() || round == 2) break;
    }
    result = assemble();
    result.indexSeconds = indexSeconds;
    result.coarseSeconds = coarseSeconds;
    result.refineSeconds = refineSeconds;
    result.refineEvaluations = refineEvaluations;
    return analysis;
  }
};

}  // namespace

std::unique_ptr<DesignOutcome> design(const io::Project& project, const std::string& sceneArgument,
                                      const DesignRequest& request, Progress& progress,
                                      Diagnostics& diagnostics) {
  const auto start = Clock::now();
  if (request.lights && (*request.lights < 1 || *request.lights > kMostLights))
    throw SettingError(Setting::Lights,
                       "must be 1 to " + std::to_string(kMostLights) + ", or automatic");
  auto outcome = std::make_unique<DesignOutcome>();
  DesignOutcome& out = *outcome;
  out.autoCount = !request.lights;
  const bool autoCount = out.autoCount;
  const int lights = request.lights.value_or(0);
  out.study = buildOperatorStudy(project, sceneArgument, request.request, progress, diagnostics);
  OperatorStudy& study = out.study;
  const transport::TransportOperator& op = *study.op;
  const Scene& scene = project.scene;
  const double mf = project.settings.maintenanceFactor;

  // Sample weights: the area each grid point stands for. Room requirements from the table.
  optimize::Goal& goal = out.goal;
  goal.weight.resize(static_cast<Eigen::Index>(study.samples.size()));
  goal.target.resize(goal.weight.size());
  optimize::DesignSettings& settings = out.settings;
  settings.maintenanceFactor = mf;
  // Targets are indexed by room; rooms left out of a selection have no samples and none.
  settings.rooms.assign(scene.rooms.size(), optimize::RoomTarget{});
  {
    std::size_t k = 0;
    for (const compliance::CalcGrid& grid : study.grids) {
      const std::vector<double> none(grid.points.size(), 0.0);
      const compliance::RoomResult requirement =
          compliance::evaluateRoom(scene, grid, none, project.settings);
      // The operator's U0 can be a little above the forward analysis's (its links are not
      // refined for the layout's light): designs aim a few per cent above the required U0.
      settings.rooms[static_cast<std::size_t>(grid.room)] = {
          requirement.targetIlluminance, requirement.targetUniformity * kUniformityMargin};
      for (std::size_t p = 0; p < grid.points.size(); ++p, ++k) {
        goal.weight[static_cast<Eigen::Index>(k)] = grid.spacingU * grid.spacingV;
        goal.target[static_cast<Eigen::Index>(k)] = requirement.targetIlluminance / mf;
      }
    }
  }
  out.roomTargets = request.goalLayout.empty() && request.goalPaint.empty();
  const bool roomTargets = out.roomTargets;
  auto t = Clock::now();
  if (!request.goalLayout.empty())
    goal.target = forwardIlluminance(study, request.goalLayout, progress);
  if (!request.goalPaint.empty()) paintGoal(request.goalPaint, study, mf, goal, diagnostics);

  // A part of the building: the luminaires outside its rooms stay where they are, and their
  // light on the designed rooms (through doors, stairs, open sides) counts towards the goal.
  std::vector<Luminaire>& kept = out.kept;
  const bool part = !request.request.rooms.empty();
  const std::vector<char> inPart =
      part ? roomMask(scene, request.request.rooms) : std::vector<char>();
  if (part) {
    for (const Luminaire& l : scene.luminaires) {
      const std::int32_t r = scene.roomAt(l.position);
      if (r < 0 || !inPart[static_cast<std::size_t>(r)]) kept.push_back(l);
    }
  }
  Eigen::VectorXd fixed = Eigen::VectorXd::Zero(goal.target.size());
  if (!kept.empty()) fixed = forwardIlluminance(study, kept, progress);
  out.goalSeconds = since(t);

  // Points out of every candidate's reach count in no statistics, here and in the forward
  // analysis: no count of lights could make their room pass.
  settings.excludedSamples = unlitSamples(op);
  std::vector<std::vector<std::uint8_t>> unlitPoints(study.grids.size());
  {
    std::size_t k = 0;
    for (std::size_t g = 0; g < study.grids.size(); ++g) {
      std::size_t count = 0;
      for (std::size_t p = 0; p < study.grids[g].points.size(); ++p, ++k) {
        const bool unlit = settings.excludedSamples[k] != 0;
        unlitPoints[g].push_back(unlit ? 1 : 0);
        if (unlit) goal.weight[static_cast<Eigen::Index>(k)] = 0;
        count += unlit ? 1 : 0;
      }
      if (count > 0) {
        const auto room = static_cast<std::size_t>(study.grids[g].room);
        diagnostics.warn(fmt::format(
            "room \"{}\": {} of its {} grid points no candidate cell can light (inside a "
            "column or shaft, or cut off by the model) are left out of its Em and U0",
            room < scene.rooms.size() ? scene.rooms[room].name : std::to_string(room), count,
            study.grids[g].points.size()));
      } else {
        unlitPoints[g].clear();
      }
    }
  }

  settings.method = request.method;
  settings.iterations = request.iterations;
  settings.seed = request.seed;
  settings.chains = request.chains;
  settings.refine = request.refine;
  settings.hybridRefinement = request.hybridRefinement;
  // Room targets are met with real luminaires: none above its rated output unless asked. A goal
  // from another layout may need other fluxes than the photometry's: unbounded by default.
  if (request.maxOutput)
    settings.maxEmittance = *request.maxOutput;
  else if (roomTargets)
    settings.maxEmittance = 1.0;
  const double clearance = request.request.clearance;
  const transport::RayCaster* caster = study.caster.get();
  settings.allowed = [&scene, caster, clearance](const Vec3& p, std::int32_t room) {
    if (room < 0) return false;
    const Room& r = scene.rooms[static_cast<std::size_t>(room)];
    return contains(r.footprint, p.head<2>()) && p.z() > r.floorZ && p.z() < r.floorZ + r.height &&
           !caster->surfaceWithin(p, clearance * (1 - 1e-6));
  };

  // The design; with --lights auto the fewest lights whose design meets every room.
  optimize::DesignResult result;
  std::vector<DesignAttempt>& tried = out.tried;
  const std::size_t rooms = std::max(settings.rooms.size(), scene.rooms.size());
  // The lumen method per room with a utilisation factor of 0.6 (high for small rooms, so it
  // seldom overshoots): n = Em A / (MF UF Φ) luminaires at full output, where the count search
  // starts; their sum is what the power term of the cost is measured against.
  constexpr double kUtilisation = 0.6;
  const double flux = std::max(study.luminaire.photometry->flux(), 1e-9);
  std::vector<double> lumen(rooms, 0.0);
  for (std::size_t g = 0; g < study.grids.size(); ++g) {
    if (study.grids[g].points.empty()) continue;
    const auto r = static_cast<std::size_t>(study.grids[g].room);
    const double area = std::abs(signedArea(scene.rooms[r].footprint));
    lumen[r] = settings.rooms[r].em * area / (mf * kUtilisation * flux);
  }
  // Room targets: the annealing cost weighs each room's uniformity shortfall (a room with its
  // Em and a dark corner fails) and the power the layout needs.
  if (roomTargets) {
    settings.uniformityWeight = kUniformityWeight;
    settings.powerWeight = kPowerWeight;
    settings.referenceEmittance = std::max(1e-9, std::accumulate(lumen.begin(), lumen.end(), 0.0));
  }

  // The independent re-check: a forward analysis of the layout. The study's caster and model
  // are those of this scene and settings: reused (the luminaires differ, and analyze() reads
  // them from `check`).
  io::Project& check = out.check;
  check = project;
  AnalysisOptions analysisOptions;
  analysisOptions.radiosity = request.request.radiosity;
  analysisOptions.caster = study.caster.get();
  analysisOptions.model = study.model.get();
  analysisOptions.unlitPoints = unlitPoints;
  analysisOptions.rooms = request.request.rooms;  // the study's grids, so unlitPoints line up
  // The calibration passes scale the lights of a layout: the links refined for its first
  // analysis serve the next ones while the rounded shares of interreflected light stay the same.
  transport::LightRefinementCache lightCache;
  analysisOptions.lightCache = &lightCache;
  // The operator's importance and the light cache take turns in memory, through a temporary
  // file in the cache directory: the 100-room building's peak was in its second round's search
  // with both alive (W 1.12 GB, the cache about 1 GB, of 2.9 GB).
  std::set<std::string> warned;
  CheckMemory checkMemory(*study.op, lightCache, cacheDirectory(request.request.cache),
                          [&](const std::string& w) {
                            if (warned.insert(w).second) diagnostics.warn(w);
                          });
  double designSeconds = 0, checkSeconds = 0;
  auto forwardCheck = [&](optimize::DesignResult& r) {
    // The calibration scales the lights in place: their columns, taken before W goes, serve
    // every pass. Kept sparse (a light's column is zero outside the rooms it lights), made dense
    // again for each scaling, so that the scaling is the same.
    const Eigen::SparseMatrix<double> columns = roomTargets && r.emittance.size() > 0
                                                    ? op.evaluate(r.positions).sparseView()
                                                    : Eigen::SparseMatrix<double>();
    checkMemory.enter();
    // The search leaves the allocator holding what its many small designs freed (0.5 GB of the
    // 99-room building's 2.5 GB resident as the check began), which the check's large arrays
    // cannot reuse: handed back, the check's peak is what it needs on top of what is live.
    releaseFreedMemory();
    const auto started = Clock::now();
    study.model->buildLinks(progress);
    auto assembled = [&] {
      std::vector<Luminaire> all = kept;
      const std::vector<Luminaire> designed = layoutOf(study, r, kept);
      all.insert(all.end(), designed.begin(), designed.end());
      return all;
    };
    check.scene.luminaires = assembled();
    AnalysisResult analysis = analyze(check, {}, analysisOptions, progress, diagnostics);
    // The forward analysis refines the links for this layout's light, so a room's Em can differ
    // from the operator's estimate by a few per cent, and it checks walls and ceilings, which the
    // operator does not see. Each room's lights are scaled again so that the forward analysis
    // meets the room's requirement with no light to spare: by linearity a room needs its
    // operator Em × (what it needs / what the analysis gave); then checked again.
    for (int pass = 0; roomTargets && pass < 3; ++pass) {
      const optimize::RoomCompliance estimate =
          optimize::roomCompliance(op, r.illuminance + fixed, settings);
      optimize::DesignSettings calibrated = settings;
      bool change = false;
      for (const compliance::RoomResult& room : analysis.rooms) {
        const auto index = static_cast<std::size_t>(room.room);
        if (index >= estimate.em.size() || index >= calibrated.rooms.size() || !(room.average > 0))
          continue;
        double need = room.targetIlluminance / room.average;
        if (room.wallsChecked && room.walls.average > 0)
          need = std::max(need, room.targetWallIlluminance / room.walls.average);
        if (room.ceilingChecked && room.ceiling.average > 0)
          need = std::max(need, room.targetCeilingIlluminance / room.ceiling.average);
        // A margin of 0.1 % for what the next analysis differs by; a room short of any target
        // is always scaled again, one over them by more than 0.2 % too.
        calibrated.rooms[index].em = estimate.em[index] * need * 1.001;
        change = change || need > 1 || need < 1 - 0.002;
        // A room short of its U0 in the analysis asks the operator for as much more U0 (the
        // scaling lifts the room's lights where that evens its light out).
        if (room.targetUniformity > 0 && room.uniformity > 0 &&
            room.uniformity < room.targetUniformity && index < estimate.u0.size()) {
          calibrated.rooms[index].u0 =
              std::max(calibrated.rooms[index].u0,
                       estimate.u0[index] * room.targetUniformity / room.uniformity * 1.001);
          change = true;
        }
      }
      if (!change) break;
      optimize::scaleToTargets(op, Eigen::MatrixXd(columns), r, calibrated, fixed);
      check.scene.luminaires = assembled();
      analysis = analyze(check, {}, analysisOptions, progress, diagnostics);
    }
    checkMemory.leave();
    checkSeconds += since(started);
    return analysis;
  };

  AnalysisResult analysis;
  if (!autoCount) {
    t = Clock::now();
    settings.lights = lights;
    // The lights make up what the kept luminaires leave of the goal.
    optimize::Goal rest = goal;
    rest.target = (goal.target - fixed).cwiseMax(0.0);
    result = optimize::design(op, rest, settings, progress);
    if (roomTargets) optimize::scaleToTargets(op, result, settings, fixed);
    const bool met = optimize::roomCompliance(op, result.illuminance + fixed, settings).all;
    tried.push_back({lights, request.refine, result.error, met, {}});
    designSeconds += since(t);
    analysis = forwardCheck(result);
  } else {
    // Counts per room: from the lumen method, at least one in every room with grid points and
    // candidates, and at most 4 × that + 8 (or the room's cells).
    const transport::CandidateSet& cs = op.candidates();
    RoomSearch search(op, goal, settings, forwardCheck, request.log, tried, progress);
    search.fixed = fixed;
    search.start.assign(rooms, 0);
    search.most.assign(rooms, 0);
    for (std::size_t g = 0; g < study.grids.size(); ++g) {
      if (study.grids[g].points.empty()) continue;
      const auto r = static_cast<std::size_t>(study.grids[g].room);
      const std::size_t cells =
          r + 1 < cs.roomStart.size() ? cs.roomStart[r + 1] - cs.roomStart[r] : 0;
      if (cells == 0) continue;  // no light can go there: the room keeps what its neighbours give
      search.start[r] = std::max(1, static_cast<int>(std::ceil(lumen[r])));
      search.most[r] = static_cast<int>(
          std::min<std::size_t>(cells, 4 * static_cast<std::size_t>(search.start[r]) + 8));
      search.start[r] = std::min(search.start[r], search.most[r]);
    }
    if (std::accumulate(search.start.begin(), search.start.end(), 0) == 0)
      throw Error(sceneArgument,
                  "no room has both grid points and candidate cells: nothing to design");
    for (std::size_t r = 0; r < rooms; ++r) {
      search.names.push_back(r < scene.rooms.size() ? scene.rooms[r].name
                                                    : fmt::format("room {}", r));
      if (r < settings.rooms.size())
        settings.rooms[r].referenceEmittance = std::max(lumen[r], 1e-3);
    }
    search.refine = request.refine &&
                    request.method != optimize::Method::Uniform;  // an array stays on its grid
    search.flux = flux;
    search.rateGlare = [&study](const detail::GlareModel& model, const optimize::DesignResult& d,
                                double lightFlux) {
      return detail::estimatedUgr(model, lightsOf(study, d), lightFlux, *study.caster);
    };
    t = Clock::now();
    analysis = search.run(result);
    designSeconds = since(t) - checkSeconds;
  }
  // Whether the design meets every room is the forward analysis's verdict, which the report
  // shows: the operator's, before the analysis calibrated the lights, named rooms the report
  // then showed passing.
  std::vector<std::string> failingRooms;
  for (const compliance::RoomResult& room : analysis.rooms)
    if (!room.pass)
      failingRooms.push_back(fmt::format("{} ({})",
                                         scene.rooms[static_cast<std::size_t>(room.room)].name,
                                         fmt::join(compliance::failures(room), ", ")));
  out.met = failingRooms.empty();
  out.designSeconds = designSeconds;
  out.checkSeconds = checkSeconds;
  if (autoCount && !out.met)
    diagnostics.warn(
        fmt::format("no design meets every room: {} {} in the forward analysis with the lights the "
                    "search gives {}; the last design is kept",
                    fmt::join(failingRooms, "; "), failingRooms.size() == 1 ? "fails" : "fail",
                    failingRooms.size() == 1 ? "it" : "them"));
  if (!autoCount && !out.met && roomTargets)
    diagnostics.warn(
        fmt::format("with {} light{} the design fails in {}: an automatic number of lights "
                    "searches for the count that meets every room",
                    lights, lights == 1 ? "" : "s", fmt::join(failingRooms, "; ")));
  std::vector<Luminaire> layout(
      check.scene.luminaires.begin() + static_cast<std::ptrdiff_t>(kept.size()),
      check.scene.luminaires.end());

  // The forward analysis's points are the study's less the unlit ones (weight 0 in the goal).
  Eigen::VectorXd forward = Eigen::VectorXd::Zero(goal.target.size());
  {
    std::size_t k = 0;
    for (std::size_t g = 0; g < study.grids.size(); ++g) {
      std::size_t q = 0;
      for (std::size_t p = 0; p < study.grids[g].points.size(); ++p, ++k) {
        if (settings.excludedSamples[k]) continue;
        if (g < analysis.gridIlluminance.size() && q < analysis.gridIlluminance[g].size())
          forward[static_cast<Eigen::Index>(k)] = analysis.gridIlluminance[g][q] / mf;
        ++q;
      }
    }
  }
  out.error = optimize::normalizedError(forward, goal);

  // The rooms outside the part that exchange light with it: their light changes with the part's
  // lights (down a stair, through a door), so they are analysed once more with the new layout and
  // any that no longer meets its requirement is named.
  if (part) {
    std::vector<std::int32_t> outside;
    for (std::size_t r = 0; r < scene.rooms.size(); ++r) {
      if (inPart[r]) continue;
      const auto room = static_cast<std::int32_t>(r);
      if (std::any_of(request.request.rooms.begin(), request.request.rooms.end(),
                      [&](std::int32_t p) { return study.model->roomsMayInteract(room, p); }))
        outside.push_back(room);
    }
    if (!outside.empty()) {
      const auto started = Clock::now();
      AnalysisOptions outsideOptions = analysisOptions;
      outsideOptions.rooms = outside;
      outsideOptions.unlitPoints.clear();
      if (lightCache.isAside()) lightCache.bringBack();  // set aside after the last check
      out.outside = analyze(check, {}, outsideOptions, progress, diagnostics);
      out.checkSeconds += since(started);
      std::vector<std::string> failing;
      for (const compliance::RoomResult& room : out.outside.rooms)
        if (!room.pass)
          failing.push_back(fmt::format("{} ({})",
                                        scene.rooms[static_cast<std::size_t>(room.room)].label(),
                                        fmt::join(compliance::failures(room), ", ")));
      if (!failing.empty())
        diagnostics.warn(
            fmt::format("outside the designed part, {} of the {} rooms that exchange light with it "
                        "{} with the new layout: {}; add {} to the rooms designed or check "
                        "{} with an analysis",
                        failing.size(), out.outside.rooms.size(),
                        failing.size() == 1 ? "fails" : "fail", fmt::join(failing, "; "),
                        failing.size() == 1 ? "it" : "them", failing.size() == 1 ? "it" : "them"));
    }
  }
  for (const Luminaire& l : layout) out.installedW += l.powerW;
  for (const auto& r : analysis.rooms) out.roomsPassing += r.pass ? 1 : 0;
  out.result = std::move(result);
  out.layout = std::move(layout);
  out.analysis = std::move(analysis);
  out.totalSeconds = since(start);
  return outcome;
}

}  // namespace luxplan::study
