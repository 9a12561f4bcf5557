// SPDX-License-Identifier: MIT
// `luxplan luminaire`: what a photometry file says and what its distribution integrates to.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "luxplan/io/atomic_file.h"
#include "luxplan/photometry/photometry.h"

namespace luxplan::cli {
namespace {

struct LuminaireOptions {
  std::string file;
  std::string json;
};

int run(const LuminaireOptions& options) {
  const photometry::Photometry p = photometry::readFile(options.file);
  const photometry::Summary s = photometry::summarize(p);
  const photometry::Metadata& m = p.metadata();
  if (!options.json.empty()) {
    const nlohmann::json doc = {{"file", options.file},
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
    if (options.json == "-") {
      std::cout << doc.dump(2) << "\n";
      return kExitOk;
    }
    io::writeFileAtomically(options.json, doc.dump(2) + "\n");
  }
  auto orDash = [](double v, const char* format) { return v > 0 ? fmt::format(fmt::runtime(format), v) : std::string("—"); };
  std::cout << fmt::format("{}\n", options.file);
  std::cout << fmt::format("  name               {}\n", m.name);
  std::cout << fmt::format("  manufacturer       {}\n", m.manufacturer.empty() ? "—" : m.manufacturer);
  std::cout << fmt::format("  format             {}\n", m.sourceFormat);
  std::cout << fmt::format("  integrated flux    {:.1f} lm\n", s.integratedFluxLm);
  std::cout << fmt::format("  declared flux      {}\n", orDash(s.declaredFluxLm, "{:.1f} lm (lamps)"));
  std::cout << fmt::format("  light output ratio {}\n", orDash(s.lightOutputRatio * 100, "{:.1f} %"));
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
  return kExitOk;
}

}  // namespace

std::function<int()> addLuminaireCommand(CLI::App& app) {
  auto options = std::make_shared<LuminaireOptions>();
  CLI::App* cmd = app.add_subcommand("luminaire", "Describe a photometry file (IES LM-63 or EULUMDAT)");
  cmd->add_option("file", options->file, "An .ies or .ldt file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--json", options->json, "Also write the figures as JSON to this file ('-': stdout only)");
  return [options, cmd]() { return cmd->parsed() ? run(*options) : -1; };
}

}  // namespace luxplan::cli
