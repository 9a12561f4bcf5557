// SPDX-License-Identifier: MIT
// EULUMDAT (.ldt) reader: a fixed sequence of lines, one field per line.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "luxplan/core/error.h"
#include "luxplan/core/limits.h"
#include "luxplan/core/text.h"
#include "luxplan/photometry/photometry.h"

namespace luxplan::photometry {
namespace {

constexpr int kMaxCount = 10000;  // more planes, angles or lamp sets is a corrupt count
constexpr double kAngleTolerance = 1e-6;

std::string formatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

class LineReader {
 public:
  LineReader(std::string fileName, std::vector<std::string> lines)
      : m_fileName(std::move(fileName)), m_lines(std::move(lines)) {}

  int lineCount() const { return static_cast<int>(m_lines.size()); }
  /// 1-based number of the line read last.
  int lastLine() const { return m_next; }
  std::size_t remaining() const { return m_lines.size() - static_cast<std::size_t>(m_next); }

  std::string text(const std::string& what) {
    if (m_next >= lineCount())
      throw Error(m_fileName, lineCount(),
                  "file ends before the " + what + " (line " + std::to_string(m_next + 1) + ")");
    return trim(m_lines[static_cast<std::size_t>(m_next++)]);
  }

  double number(const std::string& what, bool emptyIsZero = false) {
    std::string field = text(what);
    if (field.empty() && emptyIsZero) return 0.0;
    // Some writers use a decimal comma.
    if (field.find('.') == std::string::npos) std::replace(field.begin(), field.end(), ',', '.');
    const char* begin = field.c_str();
    char* end = nullptr;
    const double value = std::strtod(begin, &end);
    if (field.empty() || end == begin || *end != '\0')
      throw Error(m_fileName, m_next, what + ": '" + field + "' is not a number");
    if (!std::isfinite(value))
      throw Error(m_fileName, m_next, what + " is '" + field + "', not a finite number");
    return value;
  }

  int integer(const std::string& what) {
    const double value = number(what);
    if (value != std::nearbyint(value) || std::abs(value) > 1e9)
      throw Error(m_fileName, m_next, what + " is " + formatNumber(value) + ", not a whole number");
    return static_cast<int>(value);
  }

  int count(const std::string& what, int minimum) {
    const int value = integer(what);
    if (value < minimum || value > kMaxCount)
      throw Error(m_fileName, m_next,
                  what + " is " + std::to_string(value) + " (expected " + std::to_string(minimum) +
                      ".." + std::to_string(kMaxCount) + ")");
    return value;
  }

  // `count` ascending angles, one per line; returns them and the line of each.
  std::vector<double> ascendingAngles(int count, const std::string& what,
                                      std::vector<int>& lineOfEach) {
    requireLines(count, what);
    std::vector<double> angles;
    for (int i = 0; i < count; ++i) {
      const double angle = number(what);
      if (!angles.empty() && angle <= angles.back())
        throw Error(m_fileName, m_next,
                    what + " not ascending: " + formatNumber(angle) + " after " +
                        formatNumber(angles.back()));
      angles.push_back(angle);
      lineOfEach.push_back(m_next);
    }
    return angles;
  }

  void requireLines(int count, const std::string& what) const {
    if (remaining() < static_cast<std::size_t>(count))
      throw Error(m_fileName, lineCount(),
                  "expected " + std::to_string(count) + " " + what + ", found " +
                      std::to_string(remaining()));
  }

 private:
  std::string m_fileName;
  std::vector<std::string> m_lines;
  int m_next = 0;  // 0-based index of the next line
};

std::vector<std::string> readLines(const std::filesystem::path& file) {
  std::vector<std::string> lines = splitLines(readTextFile(file));
  while (!lines.empty() && trim(lines.back()).empty()) lines.pop_back();
  return lines;
}

bool near(double a, double b) { return std::abs(a - b) < kAngleTolerance; }

}  // namespace

Photometry readEulumdat(const std::filesystem::path& file) {
  const std::string fileName = file.string();
  LineReader reader(fileName, readLines(file));
  if (reader.lineCount() == 0) throw Error(fileName, "file is empty");

  Metadata metadata;
  metadata.sourceFormat = "EULUMDAT";
  metadata.manufacturer = reader.text("company identification");  // line 1
  reader.integer("type indicator Ityp");                          // line 2
  const int isym = reader.integer("symmetry indicator Isym");     // line 3
  if (isym < 0 || isym > 4)
    throw Error(fileName, reader.lastLine(),
                "symmetry indicator Isym is " + std::to_string(isym) + " (expected 0..4)");
  const int mc = reader.count("number of C-planes Mc", 1);  // line 4
  const int mcLine = reader.lastLine();
  reader.number("distance between C-planes Dc");                           // line 5
  const int ng = reader.count("number of intensities per C-plane Ng", 2);  // line 6
  reader.number("distance between gamma angles Dg");                       // line 7
  reader.text("measurement report number");                                // line 8
  const std::string luminaireName = reader.text("luminaire name");         // line 9
  const std::string luminaireNumber = reader.text("luminaire number");     // line 10
  reader.text("file name");                                                // line 11
  reader.text("date/user");                                                // line 12
  reader.number("length/diameter of luminaire");                           // lines 13-15, mm
  reader.number("width of luminaire");
  reader.number("height of luminaire");
  // mm, checked in m after the conversion.
  auto size = [&](const std::string& what) {
    const double metres = reader.number(what) / 1000.0;
    if (std::abs(metres) > limits::kLuminaireSizeM)
      throw Error(fileName, reader.lastLine(),
                  what + " is " + formatNumber(metres * 1000.0) + " mm (at most " +
                      formatNumber(limits::kLuminaireSizeM * 1000.0) + " mm)");
    return metres;
  };
  metadata.lengthM = size("length/diameter of luminous area");  // lines 16-21
  metadata.widthM = size("width of luminous area");             // 0: round, see length
  metadata.heightM = size("height of luminous area C0");
  const double heightC90 = size("height of luminous area C90");
  const double heightC180 = size("height of luminous area C180");
  const double heightC270 = size("height of luminous area C270");
  metadata.luminousArea = LuminousArea::fromEulumdat(
      metadata.lengthM, metadata.widthM, metadata.heightM, heightC90, heightC180, heightC270);
  reader.number("downward flux fraction DFF");                   // line 22
  const double lorl = reader.number("light output ratio LORL");  // line 23
  if (lorl < 0.0 || lorl > 1000.0)
    throw Error(fileName, reader.lastLine(),
                "light output ratio LORL is " + formatNumber(lorl) + " % (expected 0..1000)");
  const double conversion = reader.number("conversion factor for luminous intensities");
  if (conversion <= 0.0)
    throw Error(fileName, reader.lastLine(),
                "conversion factor is " + formatNumber(conversion) + " (expected > 0)");
  reader.number("tilt of luminaire during measurement");                     // line 25
  const int setCount = reader.count("number of standard sets of lamps", 1);  // line 26

  // Lines 26a-26f, six lines per lamp set, one set after the other (the layout DIALux, Relux
  // and the common readers use). A negative number of lamps marks absolute photometry; the
  // flux field then holds the luminaire's flux, and the intensities are still cd/klm of it.
  double setFlux = 0.0;
  bool absolute = false;
  for (int set = 0; set < setCount; ++set) {
    const std::string label = " of lamp set " + std::to_string(set + 1);
    const int lamps = reader.integer("number of lamps" + label);
    if (lamps == 0) throw Error(fileName, reader.lastLine(), "number of lamps" + label + " is 0");
    if (lamps < 0) absolute = true;
    reader.text("type of lamps" + label);
    const double flux = reader.number("total luminous flux" + label);
    if (flux < 0.0 || setFlux + flux > limits::kFluxLm)
      throw Error(fileName, reader.lastLine(),
                  "total luminous flux" + label + " is " + formatNumber(flux) +
                      " lm (expected 0.." + formatNumber(limits::kFluxLm) + " lm in all)");
    setFlux += flux;
    if (const auto cct = parseColourTemperature(reader.text("colour appearance" + label));
        cct && !metadata.colourTemperatureK)
      metadata.colourTemperatureK = cct;
    // The lowest Ra over the sets that give one (EN 12464-1 asks it of every lamp).
    if (const auto ra = parseColourRendering(reader.text("colour rendering group" + label)))
      metadata.colourRendering =
          metadata.colourRendering ? std::min(*metadata.colourRendering, *ra) : *ra;
    const double watts = reader.number("wattage including ballast" + label, true);
    if (watts < 0.0 || (watts > 0.0 && watts < limits::kLeastPowerW) ||
        metadata.inputPowerW + watts > limits::kPowerW)
      throw Error(fileName, reader.lastLine(),
                  "wattage" + label + " is " + formatNumber(watts) + " W (expected " +
                      formatNumber(limits::kLeastPowerW) + ".." + formatNumber(limits::kPowerW) +
                      " W in all, or 0 when not known)");
    metadata.inputPowerW += watts;
  }
  if (setFlux < limits::kLeastFluxLm)
    throw Error(fileName, reader.lastLine(),
                "the lamp sets declare no luminous flux, so cd/klm cannot be converted to cd");

  reader.requireLines(10, "direct ratio lines");
  for (int i = 0; i < 10; ++i) reader.number("direct ratio", true);

  std::vector<int> cLines, gammaLines;
  const std::vector<double> cAngles = reader.ascendingAngles(mc, "C angles", cLines);
  const std::vector<double> gamma = reader.ascendingAngles(ng, "gamma angles", gammaLines);
  if (gamma.front() < 0.0 || gamma.back() > 180.0)
    throw Error(fileName, gamma.front() < 0.0 ? gammaLines.front() : gammaLines.back(),
                "gamma angles must lie within 0..180, found " + formatNumber(gamma.front()) + ".." +
                    formatNumber(gamma.back()));

  // Which of the Mc listed C-planes carry data (EULUMDAT's Mc1..Mc2, 1-based there):
  //   Isym 0: all; 1: the first; 2: C0..C180 (Mc/2+1); 4: C0..C90 (Mc/4+1);
  //   3: Mc1 = 3Mc/4+1, Mc2 = Mc1 + Mc/2, i.e. C270, ..., C360 = C0, ..., C90, indices taken
  //   modulo Mc. (Some readers take C90..C270 instead; the spec's formula says C270..C90.)
  std::vector<std::size_t> planeIndices;
  auto requireAngle = [&](std::size_t index, double expected) {
    if (!near(cAngles[index], expected))
      throw Error(fileName, cLines[index],
                  "Isym " + std::to_string(isym) + " needs C angle " + formatNumber(expected) +
                      " at position " + std::to_string(index + 1) + ", found " +
                      formatNumber(cAngles[index]));
  };
  auto requireDivisible = [&](int divisor) {
    if (mc % divisor != 0)
      throw Error(fileName, mcLine,
                  "Isym " + std::to_string(isym) + " needs Mc divisible by " +
                      std::to_string(divisor) + ", found " + std::to_string(mc));
  };
  const auto mcSize = static_cast<std::size_t>(mc);
  Symmetry symmetry = Symmetry::None;
  switch (isym) {
    case 0:
      requireAngle(0, 0.0);
      if (cAngles.back() > 360.0 + kAngleTolerance)
        throw Error(fileName, cLines.back(), "C angles must lie within 0..360");
      for (std::size_t i = 0; i < mcSize; ++i) planeIndices.push_back(i);
      symmetry = Symmetry::None;
      break;
    case 1:
      planeIndices.push_back(0);
      symmetry = Symmetry::Axial;
      break;
    case 2:
      requireDivisible(2);
      requireAngle(0, 0.0);
      requireAngle(mcSize / 2, 180.0);
      for (std::size_t i = 0; i <= mcSize / 2; ++i) planeIndices.push_back(i);
      symmetry = Symmetry::C0C180;
      break;
    case 3:
      requireDivisible(4);
      requireAngle(0, 0.0);
      requireAngle(mcSize / 4, 90.0);
      requireAngle(3 * mcSize / 4, 270.0);
      for (std::size_t k = 0; k <= mcSize / 2; ++k)
        planeIndices.push_back((3 * mcSize / 4 + k) % mcSize);
      symmetry = Symmetry::C90C270;
      break;
    case 4:
      requireDivisible(4);
      requireAngle(0, 0.0);
      requireAngle(mcSize / 4, 90.0);
      for (std::size_t i = 0; i <= mcSize / 4; ++i) planeIndices.push_back(i);
      symmetry = Symmetry::Quadrant;
      break;
    default:
      break;
  }

  const int valueCount = static_cast<int>(planeIndices.size()) * ng;
  reader.requireLines(valueCount, "intensity values");
  const double scale = setFlux / 1000.0 * conversion;
  std::vector<std::vector<double>> candela(planeIndices.size());
  for (auto& plane : candela) {
    plane.reserve(static_cast<std::size_t>(ng));
    for (int g = 0; g < ng; ++g) {
      const double value = reader.number("luminous intensity");
      if (value < 0.0)
        throw Error(fileName, reader.lastLine(),
                    "negative luminous intensity " + formatNumber(value) + " cd/klm");
      // Checked after the conversion to cd: each factor may be plausible and their product not.
      if (!(value * scale <= limits::kIntensityCd))
        throw Error(fileName, reader.lastLine(),
                    "luminous intensity " + formatNumber(value) + " cd/klm × " +
                        formatNumber(scale) +
                        " klm (lamp flux × conversion factor) = " + formatNumber(value * scale) +
                        " cd (at most " + formatNumber(limits::kIntensityCd) + " cd)");
      plane.push_back(value * scale);
    }
  }

  std::vector<double> planeAngles;
  planeAngles.reserve(planeIndices.size());
  for (std::size_t index : planeIndices) planeAngles.push_back(cAngles[index]);
  if (isym == 3) {
    // The stored half C270..C90 mirrored about the C90-C270 plane (C -> 180 - C) is the half
    // C90..C270, which is the form fromMeasuredPlanes takes; mirroring reverses the order.
    for (double& angle : planeAngles) {
      angle = 180.0 - angle;
      if (angle < 0.0) angle += 360.0;
    }
    std::reverse(planeAngles.begin(), planeAngles.end());
    std::reverse(candela.begin(), candela.end());
    planeAngles.front() = 90.0;
    planeAngles.back() = 270.0;
  }
  if (isym == 2) planeAngles.back() = 180.0;
  if (isym == 4) planeAngles.back() = 90.0;

  metadata.name = !luminaireName.empty()     ? luminaireName
                  : !luminaireNumber.empty() ? luminaireNumber
                                             : file.stem().string();
  metadata.declaredFluxLm = absolute ? 0.0 : setFlux;
  metadata.lightOutputRatio = lorl / 100.0;
  return Photometry::fromMeasuredPlanes(std::move(planeAngles), gamma, std::move(candela), symmetry,
                                        std::move(metadata));
}

}  // namespace luxplan::photometry
