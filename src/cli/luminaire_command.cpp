// SPDX-License-Identifier: MIT
// `luxplan luminaire`: what a photometry file says and what its distribution integrates to.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "commands.h"
#include "luxplan/io/atomic_file.h"
#include "luxplan/photometry/formats.h"
#include "luxplan/photometry/photometry.h"
#include "luxplan/photometry/ugr.h"

namespace luxplan::cli {
namespace {

struct LuminaireOptions {
  std::string file;
  std::string json;
  bool ugrTable = false;
  double ugrSpacing = 0.25;
};

nlohmann::json toJson(const photometry::UgrTable& t) {
  auto rows = [](const photometry::UgrTable::Rows& table) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& row : table) out.push_back(std::vector<double>(row.begin(), row.end()));
    return out;
  };
  nlohmann::json rooms = nlohmann::json::array(), reflectances = nlohmann::json::array();
  for (const auto& size : photometry::UgrTable::kRoomSizes)
    rooms.push_back(fmt::format("{}Hx{}H", size[0], size[1]));
  for (const auto& set : photometry::UgrTable::kReflectances)
    reflectances.push_back({set[0], set[1], set[2]});
  return {{"crosswise", rows(t.crosswise)},
          {"endwise", rows(t.endwise)},
          {"spacing_to_height", t.spacingToHeight},
          {"flux_lm", t.fluxLm},
          {"rooms", rooms},
          {"reflectances_ceiling_walls_work_plane", reflectances},
          {"reference_4Hx8H",
           {{"crosswise", t.referenceCrosswise()}, {"endwise", t.referenceEndwise()}}}};
}

// The table as DIALux and Relux print it: reflectances on top, room sizes down the side,
// crosswise then endwise; values under 10 as "<10".
void printUgrTable(const photometry::UgrTable& t) {
  using photometry::UgrTable;
  auto cell = [](double v) { return fmt::format("{:>5}", photometry::formatUgr(v)); };
  std::cout << fmt::format(
      "\nUGR table (CIE 190), spacing {:g} H, for {:.0f} lm of lamps (for Φ lm add 8·log10(Φ / "
      "{:.0f}))\n",
      t.spacingToHeight, t.fluxLm, t.fluxLm);
  const char* surfaces[] = {"ceiling %", "walls %", "work plane %"};
  for (int k = 0; k < 3; ++k) {
    std::cout << fmt::format("  {:<12}", surfaces[k]);
    for (int view = 0; view < 2; ++view) {
      for (const auto& set : UgrTable::kReflectances) std::cout << fmt::format("{:5d}", set[k]);
      std::cout << (view == 0 ? "   " : "\n");
    }
  }
  std::cout << fmt::format("  {:<12}{:<28}{}\n", "room X × Y", "viewed crosswise",
                           "viewed endwise");
  for (int r = 0; r < UgrTable::kRooms; ++r) {
    const auto& size = UgrTable::kRoomSizes[r];
    const bool first = r == 0 || UgrTable::kRoomSizes[r - 1][0] != size[0];
    std::cout << fmt::format("  {:>4} {:>4}   ", first ? fmt::format("{}H", size[0]) : "",
                             fmt::format("{}H", size[1]));
    for (double v : t.crosswise[r]) std::cout << cell(v);
    std::cout << "   ";
    for (double v : t.endwise[r]) std::cout << cell(v);
    std::cout << "\n";
  }
  std::cout << fmt::format("  reference 4H × 8H, 70/50/20: crosswise {:.1f}, endwise {:.1f}\n",
                           t.referenceCrosswise(), t.referenceEndwise());
}

int run(const LuminaireOptions& options) {
  const photometry::Photometry p = photometry::readFile(options.file);
  const photometry::Summary s = photometry::summarize(p);
  const photometry::Metadata& m = p.metadata();
  std::optional<photometry::UgrTable> ugr;
  if (options.ugrTable) ugr = photometry::ugrTable(p, options.file, options.ugrSpacing);
  if (!options.json.empty()) {
    nlohmann::json doc = {{"file", options.file},
                          {"format", m.sourceFormat},
                          {"name", m.name},
                          {"manufacturer", m.manufacturer},
                          {"integrated_flux_lm", s.integratedFluxLm},
                          {"declared_flux_lm", s.declaredFluxLm},
                          {"light_output_ratio", s.lightOutputRatio},
                          {"input_power_w", s.inputPowerW},
                          {"efficacy_lm_per_w", s.efficacyLmPerW},
                          {"peak_intensity_cd", s.peakIntensityCd},
                          {"peak_c_deg", s.peakCDeg},
                          {"peak_gamma_deg", s.peakGammaDeg},
                          {"symmetry", photometry::toString(s.symmetry)},
                          {"beam_angle_deg", s.beamAngleDeg},
                          {"field_angle_deg", s.fieldAngleDeg},
                          {"beam_angle_cross_deg", s.beamAngleCrossDeg},
                          {"field_angle_cross_deg", s.fieldAngleCrossDeg},
                          {"c_planes", p.cAngles().size()},
                          {"gamma_angles", p.gammaAngles().size()}};
    if (ugr) doc["ugr_table"] = toJson(*ugr);
    if (options.json == "-") {
      std::cout << doc.dump(2) << "\n";
      return kExitOk;
    }
    io::writeFileAtomically(options.json, doc.dump(2) + "\n");
  }
  auto orDash = [](double v, const char* format) {
    return v > 0 ? fmt::format(fmt::runtime(format), v) : std::string("—");
  };
  std::cout << fmt::format("{}\n", options.file);
  std::cout << fmt::format("  name               {}\n", m.name);
  std::cout << fmt::format("  manufacturer       {}\n",
                           m.manufacturer.empty() ? "—" : m.manufacturer);
  std::cout << fmt::format("  format             {}\n", m.sourceFormat);
  std::cout << fmt::format("  integrated flux    {:.1f} lm\n", s.integratedFluxLm);
  std::cout << fmt::format("  declared flux      {}\n",
                           orDash(s.declaredFluxLm, "{:.1f} lm (lamps)"));
  std::cout << fmt::format("  light output ratio {}\n",
                           orDash(s.lightOutputRatio * 100, "{:.1f} %"));
  std::cout << fmt::format("  input power        {}\n", orDash(s.inputPowerW, "{:.1f} W"));
  std::cout << fmt::format("  efficacy           {}\n", orDash(s.efficacyLmPerW, "{:.1f} lm/W"));
  // The angles are measured from the peak, in its C-plane pair and across it (Summary); with the
  // peak at a pole, across is C90-C270.
  const std::string peakPlane =
      fmt::format("in C{:g}-C{:g}", s.peakCDeg, std::fmod(s.peakCDeg + 180.0, 360.0));
  const bool atPole = s.peakGammaDeg == 0.0 || s.peakGammaDeg == 180.0;
  const std::string crossPlane = atPole ? "in C90-C270" : "across";
  std::cout << fmt::format("  peak intensity     {:.1f} cd at C{:g}°, γ {:g}°\n", s.peakIntensityCd,
                           s.peakCDeg, s.peakGammaDeg);
  std::cout << fmt::format("  symmetry           {}\n", photometry::toString(s.symmetry));
  std::cout << fmt::format("  beam angle (50 %)  {:.1f}° {}, {:.1f}° {}\n", s.beamAngleDeg,
                           peakPlane, s.beamAngleCrossDeg, crossPlane);
  std::cout << fmt::format("  field angle (10 %) {:.1f}° {}, {:.1f}° {}\n", s.fieldAngleDeg,
                           peakPlane, s.fieldAngleCrossDeg, crossPlane);
  const photometry::LuminousArea& area = m.luminousArea;
  if (area.empty())
    std::cout << "  luminous area      — (a point)\n";
  else
    std::cout << fmt::format("  luminous area      {}, {:.0f} × {:.0f} mm (C0-C180 × C90-C270)\n",
                             photometry::toString(area.shape), area.sizeX * 1000,
                             area.sizeY * 1000);
  if (ugr) printUgrTable(*ugr);
  return kExitOk;
}

}  // namespace

std::function<int()> addLuminaireCommand(CLI::App& app) {
  auto options = std::make_shared<LuminaireOptions>();
  CLI::App* cmd = app.add_subcommand(
      "luminaire", "Describe a photometry file (" + photometry::namesInWords() + ")");
  cmd->add_option("file", options->file, "A photometry file: " + photometry::extensionsInWords())
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--json", options->json,
                  "Also write the figures as JSON to this file ('-': stdout only)");
  cmd->add_flag("--ugr-table", options->ugrTable,
                "Also compute the luminaire's UGR table (CIE 190: 19 rooms × 5 reflectance sets, "
                "crosswise and endwise)");
  cmd->add_option("--ugr-spacing", options->ugrSpacing,
                  "Spacing-to-height ratio of the UGR table's luminaires (0.25 as catalogues "
                  "print; CIE 190's examples use 1)")
      ->check(CLI::Range(0.25, 4.0));
  return [options, cmd]() { return cmd->parsed() ? run(*options) : -1; };
}

}  // namespace luxplan::cli
