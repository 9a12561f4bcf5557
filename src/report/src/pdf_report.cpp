// SPDX-License-Identifier: MIT
#include "luxplan/report/pdf_report.h"

#include <QBuffer>
#include <QPageLayout>
#include <QPageSize>
#include <QPdfWriter>

#include "headless.h"
#include "luxplan/photometry/ugr.h"
#include "page_writer.h"
#include "plan_drawing.h"

namespace luxplan::report {
namespace {

using detail::Cell;
using detail::Column;
using detail::PageWriter;

const QColor kFail(200, 20, 20);
const QColor kPass(20, 120, 40);
const QColor kGrey(100, 100, 100);

QString q(const std::string& s) { return QString::fromStdString(s); }
QString lx(double v) { return QString::number(v, 'f', 0); }
QString ratio(double v) { return QString::number(v, 'f', 2); }
QString metres(double v, int decimals = 2) { return QString::number(v, 'f', decimals); }
QString power(double w) { return w > 0 ? QString::number(w, 'f', 1) : QStringLiteral("–"); }
Cell verdict(bool pass) { return pass ? Cell("pass", kPass, true) : Cell("FAIL", kFail, true); }

void cover(PageWriter& page, const Report& report) {
  const ProjectInfo& p = report.project;
  page.y = 60;
  page.text(PageWriter::kLeft, page.y, 174, 12, QStringLiteral("Lighting compliance report"), 22,
            Qt::AlignLeft | Qt::AlignVCenter, true);
  page.y += 14;
  page.text(PageWriter::kLeft, page.y, 174, 9, q(p.name), 16);
  page.y += 18;
  int failing = 0;
  for (const RoomResult& r : report.rooms) failing += r.pass ? 0 : 1;
  std::vector<std::pair<QString, QString>> rows{
      {"Project", q(p.name)},
      {"Model file", q(p.modelFile)},
      {"Date", q(p.date)},
      {"Standard",
       q(p.standard) + QStringLiteral(" — Light and lighting — Lighting of work places")},
      {"Edition", q(p.edition)},
      {"Maintenance factor", ratio(p.maintenanceFactor) +
                                 QStringLiteral(" (every illuminance in this report is maintained: "
                                                "computed × maintenance factor)")},
      {"Light transport", q(report.settings.transport)},
      {"Rooms", QStringLiteral("%1, of which %2 fail their requirements")
                    .arg(report.rooms.size())
                    .arg(failing)},
      {"Luminaires", QStringLiteral("%1, installed power %2 W")
                         .arg(report.luminaires.size())
                         .arg(power(report.installedPowerW))},
      {"Software", QStringLiteral("luxplan %1 (%2)").arg(q(p.softwareVersion), q(p.command))}};
  if (!p.part.empty())
    rows.insert(rows.begin() + 2,
                {QStringLiteral("Part"),
                 q(p.part) + QStringLiteral("; light from the rest of the building counts")});
  page.keyValues(rows, 44, 10);
  page.y += 6;
  page.text(PageWriter::kLeft, page.y, 174, 10,
            report.allPass
                ? QStringLiteral("Verdict: every room meets its requirements")
                : QStringLiteral("Verdict: FAIL — %1 room(s) do not meet their requirements")
                      .arg(failing),
            13, Qt::AlignLeft | Qt::AlignVCenter, true, report.allPass ? kPass : kFail);
  page.y += 16;
  page.paragraph(
      QStringLiteral("Em: maintained mean illuminance on the work-plane grid; Emin: lowest grid "
                     "value; U0 = Emin / Em. "
                     "Requirements per room type from the luxplan EN 12464-1 table "
                     "(data/requirements/en12464-1.json), "
                     "with the project's overrides. Rows outside the standard's scope (dwellings) "
                     "are guidance values "
                     "and are marked as such. The mean illuminance on walls and ceilings is "
                     "checked where the room's "
                     "requirement has values for them and the 2021 edition is selected; their "
                     "uniformity is shown, "
                     "not checked (its minimum depends on how finely the surfaces are sampled)."),
      8.5, 174, kGrey);
  if (!report.warnings.empty()) {
    page.y += 2;
    page.text(PageWriter::kLeft, page.y, 174, 5, QStringLiteral("Warnings"), 9,
              Qt::AlignLeft | Qt::AlignVCenter, true);
    page.y += 5;
    for (const std::string& w : report.warnings) page.paragraph(QStringLiteral("• ") + q(w), 8);
  }
}

QString ugrText(double ugr) { return q(photometry::formatUgr(ugr)); }

// UGR as the summary shows it: "max / limit", "? / 19" where it cannot be rated, "–" where none
// is required; red when it fails.
Cell glareCell(const RoomResult& r) {
  if (!r.ugrLimit) return Cell(QStringLiteral("–"));
  const QString limit = QString::number(*r.ugrLimit, 'f', 0);
  if (!r.ugrMaximum) return Cell(QStringLiteral("? / ") + limit, kGrey, false);
  const QString text = ugrText(*r.ugrMaximum) + " / " + limit;
  return r.ugrVerdict == "fail" ? Cell(text, kFail, true) : Cell(text);
}

// Ra as the summary shows it: "lowest / required", "? / 80" where a luminaire gives none, "–"
// where nothing is required; red when it fails, grey when unknown.
Cell colourRenderingCell(const RoomResult& r) {
  if (!r.colourRenderingRequired) return Cell(QStringLiteral("–"));
  const QString required = QString::number(*r.colourRenderingRequired, 'f', 0);
  const QString lowest = r.colourRenderingUnknown > 0 || !r.colourRenderingLowest
                             ? QStringLiteral("?")
                             : QString::number(*r.colourRenderingLowest, 'f', 0);
  if (r.colourRenderingVerdict == "fail")
    return Cell(QString::number(*r.colourRenderingLowest, 'f', 0) + " / " + required, kFail, true);
  if (r.colourRenderingVerdict == "unknown") return Cell(lowest + " / " + required, kGrey, false);
  return Cell(lowest + " / " + required);
}

void summary(PageWriter& page, const Report& report) {
  page.newPage();
  page.heading(QStringLiteral("Summary"));
  page.paragraph(
      QStringLiteral(
          "Maintained illuminance on the work plane, lx; area in m². Walls / ceiling: mean "
          "maintained illuminance, lx (– where not required). Ra: the lowest colour rendering "
          "index of the room's luminaires / the minimum required; ? where a photometry file gives "
          "none (unknown, shown grey: not a pass). UGR: the largest over the room's observers "
          "(CIE 117, seated, on a 1 m grid, four directions) / UGR_L. A room fails when any "
          "checked value misses its requirement."),
      8.5, 174, kGrey);
  const std::vector<Column> columns = {{"Room", 22},
                                       {"Storey", 15},
                                       {"Type", 28},
                                       {"Area\nm²", 10, Qt::AlignRight},
                                       {"Req.\nEm lx", 10, Qt::AlignRight},
                                       {"Req.\nU0", 9, Qt::AlignRight},
                                       {"Em\nlx", 9, Qt::AlignRight},
                                       {"Emin\nlx", 9, Qt::AlignRight},
                                       {"U0", 9, Qt::AlignRight},
                                       {"Walls /\nceiling lx", 14, Qt::AlignRight},
                                       {"Ra\nmin/req.", 13, Qt::AlignRight},
                                       {"UGR\nmax/lim.", 14, Qt::AlignRight},
                                       {"Verdict", 12, Qt::AlignRight}};
  std::vector<std::vector<Cell>> rows;
  for (const RoomResult& r : report.rooms) {
    const QColor em = r.passIlluminance ? Qt::black : kFail,
                 u0 = r.passUniformity ? Qt::black : kFail;
    auto surface = [](const SurfaceResult& s, double target) {
      return target > 0 && s.computed ? lx(s.average) : QStringLiteral("–");
    };
    const bool anySurface =
        r.requirement.wallIlluminance > 0 || r.requirement.ceilingIlluminance > 0;
    const QColor surfaces = r.walls.pass && r.ceiling.pass ? Qt::black : kFail;
    rows.push_back({q(r.label.empty() ? r.name : r.label), q(r.storey), q(r.type),
                    metres(r.areaM2, 1), lx(r.requirement.illuminance),
                    ratio(r.requirement.uniformity), Cell(lx(r.average), em, !r.passIlluminance),
                    lx(r.minimum), Cell(ratio(r.uniformity), u0, !r.passUniformity),
                    Cell(anySurface ? surface(r.walls, r.requirement.wallIlluminance) + " / " +
                                          surface(r.ceiling, r.requirement.ceilingIlluminance)
                                    : QStringLiteral("–"),
                         surfaces, !(r.walls.pass && r.ceiling.pass)),
                    colourRenderingCell(r), glareCell(r), verdict(r.pass)});
  }
  page.table(columns, rows, 7, 5.2);
}

QString surfaceLine(const SurfaceResult& s, double target, double targetU0) {
  if (!s.computed) return QStringLiteral("not computed (no such faces in the model)");
  QString text = QStringLiteral("E %1 lx, Emin %2 lx, Emax %3 lx, U0 %4 over %5 m² (%6 points)")
                     .arg(lx(s.average), lx(s.minimum), lx(s.maximum), ratio(s.uniformity),
                          metres(s.areaM2, 1))
                     .arg(s.pointCount);
  if (target > 0 && s.checked)
    text += QStringLiteral("; required E ≥ %1 lx: %2")
                .arg(lx(target), s.pass ? QStringLiteral("pass") : QStringLiteral("FAIL"));
  else if (target > 0)
    text += QStringLiteral("; required E ≥ %1 lx, not checked with this edition").arg(lx(target));
  else
    text += QStringLiteral("; no requirement");
  if (target > 0 && targetU0 > 0)
    text += QStringLiteral(" (U0 ≥ %1 of the row shown, not checked)").arg(ratio(targetU0));
  return text;
}

void roomSection(PageWriter& page, const Report& report, const RoomResult& r) {
  page.newPage();
  page.heading(q(r.label.empty() ? r.name : r.label), 14);
  page.text(PageWriter::kLeft, page.y - 1.5, 174, 5,
            QStringLiteral("%1 · type %2 · %3 m²").arg(q(r.storey), q(r.type), metres(r.areaM2, 1)),
            9, Qt::AlignLeft | Qt::AlignVCenter, false, kGrey);
  page.text(PageWriter::kRight - 40, page.y - 9, 40, 8,
            r.pass ? QStringLiteral("pass") : QStringLiteral("FAIL"), 14,
            Qt::AlignRight | Qt::AlignVCenter, true, r.pass ? kPass : kFail);
  page.y += 5;
  const double used =
      detail::drawRoomPlan(page, r, report.luminaires, PageWriter::kLeft, page.y, 174, 120);
  page.y += used + 4;
  page.paragraph(
      QStringLiteral(
          "Work plane at %1 m above the floor, border zone %2 m left out; each grid point "
          "colours its cell by maintained illuminance; black lines: isolux (lx); grey: "
          "furniture seen from above; circles: luminaires; small rings: glare observers, the red "
          "one "
          "with its arrow the worst view (the room's UGR).")
          .arg(metres(r.grid.workPlaneHeight), metres(r.grid.borderZone)),
      7, 174, kGrey);
  page.y += 2;
  const Requirement& req = r.requirement;
  QString row = q(req.type) + QStringLiteral(" — ") + q(req.task);
  if (req.fallback) row += QStringLiteral(" (room type unknown: fallback row)");
  if (!req.withinStandard)
    row += QStringLiteral(" (guidance value, outside the scope of EN 12464-1)");
  // Glare (CIE 117 observers) and colour rendering, with their verdicts.
  QString glare = QStringLiteral("–");
  if (r.ugrLimit) {
    glare = r.ugrMaximum
                ? QStringLiteral(
                      "UGR %1 ≤ UGR_L %2 (%3): the worst of %4 observer views at %9(%5, %6) m, eye "
                      "at z %7 m, "
                      "looking %8")
                      .arg(ugrText(*r.ugrMaximum), QString::number(*r.ugrLimit, 'f', 0),
                           q(r.ugrVerdict))
                      .arg(r.ugrObservers)
                      .arg(metres(r.ugrObserver.x()), metres(r.ugrObserver.y()),
                           metres(r.ugrObserver.z()))
                      .arg(QStringLiteral("(%1, %2)")
                               .arg(ratio(r.ugrDirection.x()), ratio(r.ugrDirection.y())))
                      .arg(r.ugrObserverName.empty() ? QString()
                                                     : q(r.ugrObserverName) + QStringLiteral(" "))
                : QStringLiteral("UGR_L %1: unknown (%2)")
                      .arg(QString::number(*r.ugrLimit, 'f', 0), q(r.ugrNote));
    if (r.ugrMaximum && r.ugrVerdict == "fail")
      glare.replace(QStringLiteral(" ≤ "), QStringLiteral(" > "));
  }
  QString colour = QStringLiteral("–");
  if (r.colourRenderingRequired)
    colour = QStringLiteral("Ra ≥ %1: lowest of the room's luminaires %2 (%3)")
                 .arg(QString::number(*r.colourRenderingRequired, 'f', 0),
                      r.colourRenderingLowest ? QString::number(*r.colourRenderingLowest, 'f', 0)
                                              : QStringLiteral("–"),
                      q(r.colourRenderingVerdict)) +
             (r.colourRenderingUnknown > 0
                  ? QStringLiteral("; %1 luminaire(s) whose photometry gives no Ra")
                        .arg(r.colourRenderingUnknown)
                  : QString());
  const bool overridden =
      req.illuminance != req.tableIlluminance || req.uniformity != req.tableUniformity;
  page.keyValues(
      {{"Requirement", row},
       {"Source", q(req.source)},
       {"Required (work plane)",
        QStringLiteral("Em ≥ %1 lx, U0 ≥ %2%3")
            .arg(lx(req.illuminance), ratio(req.uniformity),
                 overridden ? QStringLiteral(" (project override; table: %1 lx, %2)")
                                  .arg(lx(req.tableIlluminance), ratio(req.tableUniformity))
                            : QString())},
       {"Achieved (work plane)",
        QStringLiteral("Em %1 lx (%2), Emin %3 lx, Emax %4 lx, U0 %5 (%6)")
            .arg(lx(r.average), r.passIlluminance ? "pass" : "FAIL", lx(r.minimum), lx(r.maximum),
                 ratio(r.uniformity), r.passUniformity ? "pass" : "FAIL")},
       {"Glare", glare},
       {"Colour rendering", colour},
       {"Cylindrical",
        QStringLiteral("Ēz %1 lx, U0,z %2, modelling Ēz/Ēh %3 (0.30–0.60 advised) at %4 eyes%5")
            .arg(lx(r.cylindricalMean), ratio(r.cylindricalUniformity), ratio(r.modelling))
            .arg(r.cylindricalPoints)
            .arg(r.cylindricalTarget ? QStringLiteral("; required Ēz ≥ %1 lx (%2)")
                                           .arg(lx(*r.cylindricalTarget), q(r.cylindricalVerdict))
                                     : QString())},
       {"Walls", surfaceLine(r.walls, req.wallIlluminance, req.wallCeilingUniformity)},
       {"Ceiling", surfaceLine(r.ceiling, req.ceilingIlluminance, req.wallCeilingUniformity)},
       {"Grid",
        QStringLiteral(
            "%1 × %2 cells of %3 × %4 m, %5 points (%6 inside furniture left out); d = %7 m, "
            "p = %8 m; border %9 m")
            .arg(r.grid.countU)
            .arg(r.grid.countV)
            .arg(metres(r.grid.spacingU, 3), metres(r.grid.spacingV, 3))
            .arg(r.pointCount)
            .arg(r.grid.excludedInsideFurniture)
            .arg(metres(r.grid.dimension), metres(r.grid.maxSpacing, 3),
                 metres(r.grid.borderZone))},
       {"Luminaires",
        r.luminaireIds.empty() ? QStringLiteral("none in the room") : QString::fromStdString([&] {
          std::string ids;
          for (const auto& id : r.luminaireIds) ids += (ids.empty() ? "" : ", ") + id;
          return ids;
        }())},
       {"Installed power",
        QStringLiteral("%1 W, %2 W/m²").arg(power(r.installedPowerW), power(r.powerDensityWm2))}},
      40, 8.5);
}

void luminaireSchedule(PageWriter& page, const Report& report) {
  page.newPage();
  page.heading(QStringLiteral("Luminaire schedule"));
  page.paragraph(
      QStringLiteral(
          "Positions are photometric centres in m; flux in lm is the flux the luminaire emits "
          "in the calculation; power in W (– where the photometry gives none)."),
      8.5, 174, kGrey);
  std::vector<std::vector<Cell>> types;
  for (const LuminaireType& t : report.luminaireTypes)
    types.push_back(
        {q(t.type), q(t.name), q(t.photometryFile), QString::number(t.fluxLm, 'f', 0),
         power(t.powerW), QString::number(t.count),
         t.ugrCrosswise && t.ugrEndwise
             ? QStringLiteral("%1 / %2").arg(ugrText(*t.ugrCrosswise), ugrText(*t.ugrEndwise))
             : QStringLiteral("–")});
  page.table({{"Type", 10},
              {"Luminaire", 30},
              {"Photometry file", 66},
              {"Flux lm", 16, Qt::AlignRight},
              {"Power W", 16, Qt::AlignRight},
              {"Count", 12, Qt::AlignRight},
              {"UGR 4H×8H\ncross / end", 24, Qt::AlignRight}},
             types);
  page.paragraph(
      QStringLiteral(
          "UGR: the type's reference value from its CIE 190 table (room 4H × 8H, reflectances "
          "70/50/20, spacing 0.25 H, at the flux above), viewed crosswise and endwise; – where "
          "the photometry gives no luminous area."),
      8, 174, kGrey);
  std::vector<std::vector<Cell>> rows;
  for (const Luminaire& l : report.luminaires)
    rows.push_back(
        {q(l.id), q(l.type), q(l.room),
         QStringLiteral("%1, %2, %3")
             .arg(metres(l.position.x()), metres(l.position.y()), metres(l.position.z())),
         q(l.mounting), QString::number(l.fluxLm, 'f', 0), power(l.powerW)});
  page.table({{"Id", 36},
              {"Type", 10},
              {"Room", 25},
              {"Position x, y, z\nm", 31},
              {"Mounting", 42},
              {"Flux\nlm", 15, Qt::AlignRight},
              {"Power\nW", 15, Qt::AlignRight}},
             rows, 7);
  page.heading(QStringLiteral("Installed power per room"), 11);
  std::vector<std::vector<Cell>> perRoom;
  for (const RoomResult& r : report.rooms)
    perRoom.push_back({q(r.label.empty() ? r.name : r.label), metres(r.areaM2, 1),
                       QString::number(r.luminaireIds.size()), power(r.installedPowerW),
                       power(r.powerDensityWm2)});
  page.table({{"Room", 60},
              {"Area m²", 26, Qt::AlignRight},
              {"Luminaires", 26, Qt::AlignRight},
              {"Power W", 30, Qt::AlignRight},
              {"Density W/m²", 32, Qt::AlignRight}},
             perRoom);
}

void settings(PageWriter& page, const Report& report) {
  const CalculationSettings& s = report.settings;
  page.newPage();
  page.heading(QStringLiteral("Calculation settings"));
  std::vector<std::pair<QString, QString>> rows = {
      {"Grid rule", q(s.gridRule) + QStringLiteral(": ") + q(s.gridPoints)},
      {"Grid spacing",
       s.gridSpacing ? QStringLiteral("forced to %1 m in every room").arg(metres(*s.gridSpacing, 3))
                     : QStringLiteral("EN 12464-1 rule per room (below)")},
      {"Border zone",
       QStringLiteral("%1 m (project default; per room below)").arg(metres(s.borderZone))},
      {"Work-plane height",
       QStringLiteral("%1 m above the floor (project default)").arg(metres(s.workPlaneHeight))},
      {"Maintenance factor", ratio(s.maintenanceFactor) + QStringLiteral("; ") + q(s.values)},
      {"Glare observers",
       QStringLiteral(
           "eyes %1 m above the floor (project default; per room below), every %2 m on the room's "
           "grid, "
           "looking every %3° from the room's main axes; and the positions the project names")
           .arg(metres(s.glareEyeHeight), metres(s.glareSpacing),
                QString::number(s.glareViewStepDeg, 'g', 3))},
      {"Light transport", q(s.transport)},
      {"Visibility", q(s.visibility)},
      {"Furniture", q(s.furniture)},
      {"Walls and ceilings", q(s.surfaces)}};
  if (s.interreflections) {
    rows.push_back(
        {"Radiosity",
         QStringLiteral("patch size %1 m, refinement ε %2 m², minimum node area %3 m², %4 "
                        "visibility rays per link, %5 direct samples per patch")
             .arg(metres(s.patchSize, 3))
             .arg(s.epsilon)
             .arg(s.minArea)
             .arg(s.visibilityRays)
             .arg(s.directSamplesPerPatch)});
    rows.push_back(
        {"Solver",
         QStringLiteral("%1, tolerance %2 (relative change of total radiosity); %3 iterations, "
                        "last change %4, %5")
             .arg(q(s.solver))
             .arg(s.tolerance)
             .arg(s.iterations)
             .arg(s.residual, 0, 'e', 2)
             .arg(s.converged ? QStringLiteral("converged") : QStringLiteral("NOT converged"))});
  } else {
    rows.push_back({"Interreflections", QStringLiteral("not computed (direct light only)")});
  }
  rows.push_back({"Software", QStringLiteral("luxplan %1").arg(q(report.project.softwareVersion))});
  page.keyValues(rows, 40, 8.5);

  page.heading(QStringLiteral("Grid per room"), 11);
  std::vector<std::vector<Cell>> grid;
  for (const RoomResult& r : report.rooms)
    grid.push_back(
        {q(r.label.empty() ? r.name : r.label), metres(r.grid.workPlaneHeight),
         metres(r.grid.borderZone), metres(r.grid.dimension), metres(r.grid.maxSpacing, 3),
         QStringLiteral("%1 × %2").arg(metres(r.grid.spacingU, 3), metres(r.grid.spacingV, 3)),
         QStringLiteral("%1 × %2").arg(r.grid.countU).arg(r.grid.countV),
         QString::number(r.pointCount), QString::number(r.grid.excludedInsideFurniture),
         metres(r.surfaceSpacing)});
  page.table({{"Room", 34},
              {"Work\nplane m", 15, Qt::AlignRight},
              {"Border\nm", 12, Qt::AlignRight},
              {"d\nm", 11, Qt::AlignRight},
              {"p\nm", 12, Qt::AlignRight},
              {"Spacing\nm", 24, Qt::AlignRight},
              {"Cells", 14, Qt::AlignRight},
              {"Points", 13, Qt::AlignRight},
              {"Inside\nfurniture", 18, Qt::AlignRight},
              {"Walls, ceil.\nsampling m", 21, Qt::AlignRight}},
             grid, 7);

  page.heading(QStringLiteral("Reflectances"), 11);
  std::vector<std::vector<Cell>> materials;
  for (const Material& m : s.materials)
    materials.push_back({q(m.name), ratio(m.reflectance), q(m.roles)});
  page.table({{"Material", 60}, {"ρ", 20, Qt::AlignRight}, {"Used on", 94}}, materials, 7.5);
}

}  // namespace

std::string renderPdf(const Report& report) {
  detail::ensureGuiApplication();
  QByteArray bytes;
  {
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    QPdfWriter writer(&buffer);
    writer.setResolution(600);
    writer.setPageLayout(
        QPageLayout(QPageSize(QPageSize::A4), QPageLayout::Portrait, QMarginsF(0, 0, 0, 0)));
    writer.setTitle(QStringLiteral("Lighting compliance report — ") + q(report.project.name));
    writer.setCreator(QStringLiteral("luxplan ") + q(report.project.softwareVersion));
    PageWriter page(writer, q(report.project.name) + QStringLiteral(" · ") +
                                q(report.project.edition) + QStringLiteral(" · ") +
                                q(report.project.date));
    cover(page, report);
    summary(page, report);
    for (const RoomResult& r : report.rooms) roomSection(page, report, r);
    luminaireSchedule(page, report);
    settings(page, report);
    page.finish();
  }
  return std::string(bytes.constData(), static_cast<std::size_t>(bytes.size()));
}

}  // namespace luxplan::report
