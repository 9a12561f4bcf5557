// SPDX-License-Identifier: MIT
#include "report_fixture.h"

#include <array>
#include <cstdio>

namespace luxplan::report::testing {

namespace {
RoomResult room(const std::string& name, double x0, double base, double slope, double requiredEm) {
  RoomResult r;
  r.name = name;
  r.storey = "Ground floor";
  r.type = "office";
  r.outline = {{x0, 0}, {x0 + 6, 0}, {x0 + 6, 4}, {x0, 4}};
  r.areaM2 = 24;
  Grid& g = r.grid;
  g.origin = {x0 + 0.5, 0.5};
  g.countU = 10, g.countV = 6;
  g.spacingU = 0.5, g.spacingV = 0.5;
  g.lengthU = 5, g.lengthV = 3;
  g.workPlaneZ = 0.8, g.workPlaneHeight = 0.8, g.borderZone = 0.5, g.dimension = 5,
  g.maxSpacing = 0.5;
  double sum = 0, lo = 1e300, hi = 0;
  for (int v = 0; v < g.countV; ++v)
    for (int u = 0; u < g.countU; ++u) {
      const Vec3 p(g.origin.x() + (u + 0.5) * g.spacingU, g.origin.y() + (v + 0.5) * g.spacingV,
                   0.8);
      const double e = base + slope * (p.x() - x0);
      g.points.push_back({u, v, p, e});
      sum += e, lo = std::min(lo, e), hi = std::max(hi, e);
    }
  r.pointCount = g.points.size();
  r.average = sum / static_cast<double>(r.pointCount);
  r.minimum = lo;
  r.maximum = hi;
  r.uniformity = lo / r.average;
  r.requirement.type = "office";
  r.requirement.task = "Writing, typing, reading, data processing";
  r.requirement.source = "EN 12464-1:2011 Table 5.26 ref. 5.26.2";
  r.requirement.tableIlluminance = 500;
  r.requirement.tableUniformity = 0.6;
  r.requirement.illuminance = requiredEm;
  r.requirement.uniformity = 0.6;
  r.requirement.wallIlluminance = 75;
  r.requirement.ceilingIlluminance = 50;
  r.requirement.wallCeilingUniformity = 0.1;
  r.walls = {true, true, true, 40, 160, 131.25, 40.5, 210.0, 0.31};
  r.ceiling = {true, true, true, 24, 96, 88.4, 60.0, 120.0, 0.68};
  r.passIlluminance = r.average >= requiredEm;
  r.passUniformity = r.uniformity >= 0.6;
  r.pass = r.passIlluminance && r.passUniformity;
  r.furniture = {{Vec2(x0 + 4.5, 3), Vec2(x0 + 5.5, 3), Vec2(x0 + 5.5, 3.8)}};
  r.luminaireIds = {name + "-L1"};
  r.installedPowerW = 38.5;
  r.powerDensityWm2 = 38.5 / 24;
  r.surfaceSpacing = 0.5;
  return r;
}
}  // namespace

Report sampleReport() {
  Report report;
  report.project = {"Test building", "test.luxplan.json", "2026-01-02",
                    "EN 12464-1",    "EN 12464-1:2021",   0.8,
                    "0.1.0",         "analyze",           ""};
  report.rooms.push_back(room("Office A", 0, 400, 50, 500));
  report.rooms.push_back(room("Store B", 7, 150, 10, 500));
  for (const RoomResult& r : report.rooms) {
    Luminaire l;
    l.id = r.luminaireIds.front();
    l.type = "A";
    l.photometryFile = "../photometry/sample_05.ldt";
    l.position = Vec3(r.outline[0].x() + 3, 2, 2.6);
    l.mounting = "ceiling";
    l.room = r.name;
    l.fluxLm = 3200;
    l.powerW = 38.5;
    report.luminaires.push_back(l);
  }
  report.luminaireTypes.push_back(
      {"A", "Downlight", "../photometry/sample_05.ldt", 3200, 38.5, 2, 22.4, 22.4, ""});
  report.luminaireTypes.push_back({"B", "Point source", "point.ies", 1000, 0, 0, std::nullopt,
                                   std::nullopt, "the file gives no luminous area"});
  report.installedPowerW = 77;
  report.settings.gridRule = "EN12464-1:2021";
  report.settings.transport = "direct only";
  report.settings.maintenanceFactor = 0.8;
  report.settings.materials = {{"white", 0.8, "wall, ceiling"}};
  report.allPass = false;
  return report;
}

std::string runCommand(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  ::pclose(pipe);
  return out;
}

}  // namespace luxplan::report::testing
