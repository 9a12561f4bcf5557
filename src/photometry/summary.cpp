// SPDX-License-Identifier: MIT
// Reading a photometry file by its extension, and the figures a designer reads off it.
#include <algorithm>
#include <cctype>
#include <string>

#include "luxplan/core/error.h"
#include "luxplan/photometry/photometry.h"

namespace luxplan::photometry {
namespace {

// Half-angle in degrees from the nadir, along the half-plane `cDeg`, at which the intensity
// first falls below `threshold` cd, interpolated linearly between the tabulated γ angles.
// 180 when it never does.
double halfAngleBelow(const Photometry& photometry, double cDeg, double threshold) {
  const std::vector<double>& gamma = photometry.gammaAngles();
  double previousGamma = gamma.front();
  double previous = photometry.intensity(cDeg, previousGamma);
  if (previous < threshold) return 0.0;
  for (std::size_t g = 1; g < gamma.size(); ++g) {
    const double current = photometry.intensity(cDeg, gamma[g]);
    if (current < threshold) {
      const double t = (previous - threshold) / (previous - current);
      return previousGamma + t * (gamma[g] - previousGamma);
    }
    previousGamma = gamma[g];
    previous = current;
  }
  return 180.0;
}

}  // namespace

Photometry readFile(const std::filesystem::path& file) {
  std::string extension = file.extension().string();
  for (char& ch : extension) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (extension == ".ies") return readIes(file);
  if (extension == ".ldt") return readEulumdat(file);
  throw Error(file.string(), "unknown photometry file type '" + file.extension().string() +
                                 "' (expected .ies or .ldt)");
}

Summary summarize(const Photometry& photometry) {
  const Metadata& metadata = photometry.metadata();
  Summary summary;
  summary.integratedFluxLm = photometry.flux();
  summary.declaredFluxLm = metadata.declaredFluxLm;
  summary.lightOutputRatio = metadata.lightOutputRatio;
  if (summary.lightOutputRatio == 0.0 && summary.declaredFluxLm > 0.0)
    summary.lightOutputRatio = summary.integratedFluxLm / summary.declaredFluxLm;
  summary.inputPowerW = metadata.inputPowerW;
  if (summary.inputPowerW > 0.0)
    summary.efficacyLmPerW = summary.integratedFluxLm / summary.inputPowerW;
  summary.peakIntensityCd = photometry.peakIntensity();

  // Beam and field angles in the C0-C180 plane, against the peak of that plane.
  double planePeak = 0.0;
  for (double gamma : photometry.gammaAngles())
    planePeak =
        std::max({planePeak, photometry.intensity(0.0, gamma), photometry.intensity(180.0, gamma)});
  if (planePeak > 0.0) {
    summary.beamAngleDeg = halfAngleBelow(photometry, 0.0, 0.5 * planePeak) +
                           halfAngleBelow(photometry, 180.0, 0.5 * planePeak);
    summary.fieldAngleDeg = halfAngleBelow(photometry, 0.0, 0.1 * planePeak) +
                            halfAngleBelow(photometry, 180.0, 0.1 * planePeak);
  }
  return summary;
}

}  // namespace luxplan::photometry
