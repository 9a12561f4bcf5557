// SPDX-License-Identifier: MIT
// IES LM-63 reader (1986, 1991, 1995, 2002, 2019): keyword header, TILT block, then a free-format
// stream of numbers.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "luxplan/core/error.h"
#include "luxplan/core/limits.h"
#include "luxplan/core/text.h"
#include "luxplan/photometry/photometry.h"

namespace luxplan::photometry {
namespace {

// Ra from the keywords: LM-63 defines none, so a CRI keyword some makers add ([_CRI], [CRI],
// [_RA], [COLORRENDERING]), else "CRI 80" / "Ra 90" in the lamp or description text.
std::optional<double> colourRenderingOf(const std::map<std::string, std::string>& keywords) {
  for (const char* key :
       {"_CRI", "CRI", "_RA", "RA", "COLORRENDERING", "_COLORRENDERING", "_COLOR_RENDERING"})
    if (const auto it = keywords.find(key); it != keywords.end())
      if (const auto ra = parseColourRendering(it->second)) return ra;
  for (const char* key :
       {"LAMP", "LAMPCAT", "LUMINAIRE", "LUMCAT", "OTHER"}) {  // [MORE] joins its keyword
    const auto it = keywords.find(key);
    if (it == keywords.end()) continue;
    std::string text = it->second;
    for (char& ch : text) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    for (const std::string tag : {"CRI", "RA"}) {
      for (std::size_t at = text.find(tag); at != std::string::npos; at = text.find(tag, at + 1)) {
        // A word of its own ("TRACK" holds no "RA" tag), followed within a few characters by
        // the number: "CRI80", "Ra > 90", "CRI: 95", "Ra≥80".
        if (at > 0 && std::isalpha(static_cast<unsigned char>(text[at - 1]))) continue;
        std::size_t p = at + tag.size();
        if (p < text.size() && std::isalpha(static_cast<unsigned char>(text[p]))) continue;
        const std::size_t limit = std::min(text.size(), p + 6);
        while (p < limit && !std::isdigit(static_cast<unsigned char>(text[p]))) ++p;
        if (p < limit)
          if (const auto ra = parseColourRendering(text.substr(p, 3))) return ra;
      }
    }
  }
  return std::nullopt;
}

constexpr double kFootInMetres = 0.3048;
// More angles or lamps than this is a corrupt count, not a measurement.
constexpr int kMaxCount = 10000;
// Resolution of the Type C grid a Type B table is resampled onto, in degrees.
constexpr int kTypeBStepsPerDegree = 1;

std::string upper(std::string text) {
  for (char& ch : text) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return text;
}

std::string formatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

struct Token {
  std::string text;
  int line = 0;  // 1-based
};

// The numeric part of the file: numbers separated by whitespace or commas, across lines.
class NumberStream {
 public:
  NumberStream(std::string fileName, int lastLine)
      : m_fileName(std::move(fileName)), m_lastLine(lastLine) {}

  void addLine(const std::string& line, int lineNumber) {
    std::string token;
    for (char ch : line + " ") {
      if (std::isspace(static_cast<unsigned char>(ch)) || ch == ',') {
        if (!token.empty()) m_tokens.push_back({token, lineNumber});
        token.clear();
      } else {
        token += ch;
      }
    }
  }

  std::size_t remaining() const { return m_tokens.size() - m_next; }
  /// Line of the token read last (or of the first token when none was read yet).
  int lastTokenLine() const {
    if (m_tokens.empty()) return m_lastLine;
    return m_tokens[m_next == 0 ? 0 : m_next - 1].line;
  }

  double number(const std::string& what) {
    if (remaining() == 0) throw Error(m_fileName, m_lastLine, "file ends before the " + what);
    const Token& token = m_tokens[m_next++];
    const char* begin = token.text.c_str();
    char* end = nullptr;
    const double value = std::strtod(begin, &end);
    if (end == begin || *end != '\0')
      throw Error(m_fileName, token.line, what + ": '" + token.text + "' is not a number");
    if (!std::isfinite(value))
      throw Error(m_fileName, token.line, what + " is '" + token.text + "', not a finite number");
    return value;
  }

  int integer(const std::string& what) {
    const double value = number(what);
    if (value != std::nearbyint(value) || std::abs(value) > 1e9)
      throw Error(m_fileName, lastTokenLine(),
                  what + " is " + formatNumber(value) + ", not a whole number");
    return static_cast<int>(value);
  }

  int count(const std::string& what, int minimum) {
    const int value = integer(what);
    if (value < minimum || value > kMaxCount)
      throw Error(m_fileName, lastTokenLine(),
                  what + " is " + std::to_string(value) + " (expected " + std::to_string(minimum) +
                      ".." + std::to_string(kMaxCount) + ")");
    return value;
  }

  // `count` numbers; a short file is reported with how many it does have.
  std::vector<double> numbers(int count, const std::string& what) {
    if (remaining() < static_cast<std::size_t>(count))
      throw Error(m_fileName, m_lastLine,
                  "expected " + std::to_string(count) + " " + what + ", found " +
                      std::to_string(remaining()));
    std::vector<double> values;
    values.reserve(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) values.push_back(number(what));
    return values;
  }

  // Like numbers(), and each must exceed the one before.
  std::vector<double> ascendingAngles(int count, const std::string& what) {
    if (remaining() < static_cast<std::size_t>(count))
      throw Error(m_fileName, m_lastLine,
                  "expected " + std::to_string(count) + " " + what + ", found " +
                      std::to_string(remaining()));
    std::vector<double> angles;
    for (int i = 0; i < count; ++i) {
      const double angle = number(what);
      if (!angles.empty() && angle <= angles.back())
        throw Error(m_fileName, lastTokenLine(),
                    what + " not ascending: " + formatNumber(angle) + " after " +
                        formatNumber(angles.back()));
      angles.push_back(angle);
    }
    return angles;
  }

  const Token& token(std::size_t index) const { return m_tokens[index]; }
  std::size_t position() const { return m_next; }

 private:
  std::string m_fileName;
  int m_lastLine;
  std::vector<Token> m_tokens;
  std::size_t m_next = 0;
};

struct FormatInfo {
  std::string name;  // "IES LM-63-2002"
  bool hasVersionLine = false;
  bool preLm63_1995 = false;  // 1986 and 1991: the 2nd value after the dimensions is the
                              // ballast-lamp photometric factor, not "future use"
};

FormatInfo identifyFormat(const std::string& firstLine) {
  const std::string line = upper(trim(firstLine));
  if (line.rfind("IESNA", 0) != 0) return {"IES LM-63-1986", false, true};
  if (line.find("2019") != std::string::npos) return {"IES LM-63-2019", true, false};
  if (line.find("2002") != std::string::npos) return {"IES LM-63-2002", true, false};
  if (line.find("95") != std::string::npos) return {"IES LM-63-1995", true, false};
  if (line.find("91") != std::string::npos) return {"IES LM-63-1991", true, true};
  // An IESNA line naming no year we know: a later revision, read like 2002.
  return {"IES (" + trim(firstLine) + ")", true, false};
}

// Type B angles of a direction given as Type C (C, γ), both in degrees.
//
// Axis convention: Type B measures with the luminaire's photometric axis horizontal and the
// polar axis of the B-planes horizontal and at right angles to it. In the luminaire frame of
// Photometry (aim = −z, C0 = +x, C90 = +y) we put the photometric axis (H = 0, V = 0) on the
// aim −z, the polar axis on +y (H = +90° is C90, +y), and V = +90° on +x (C0). So a direction
// d = cos H (cos V·(−z) + sin V·x) + sin H·y, and back: H = asin(d·y), V = atan2(d·x, −d·z).
// A laterally symmetric file (H from 0) is mirrored H → −H, i.e. about the C0–C180 plane.
void typeBAngles(double cDeg, double gammaDeg, double& hDeg, double& vDeg) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double x = std::sin(gammaDeg * kDeg) * std::cos(cDeg * kDeg);
  const double y = std::sin(gammaDeg * kDeg) * std::sin(cDeg * kDeg);
  const double forward = std::cos(gammaDeg * kDeg);  // d·(−z)
  hDeg = std::asin(std::clamp(y, -1.0, 1.0)) / kDeg;
  vDeg = std::atan2(x, forward) / kDeg;
}

// Bilinear lookup in a measured (H, V) table; zero outside the measured ranges.
double lookupTypeB(const std::vector<double>& h, const std::vector<double>& v,
                   const std::vector<std::vector<double>>& candela, double hDeg, double vDeg) {
  auto bracket = [](const std::vector<double>& angles, double angle, std::size_t& i, double& t) {
    constexpr double kSlack = 1e-9;
    if (angle < angles.front() - kSlack || angle > angles.back() + kSlack) return false;
    if (angles.size() == 1) {
      i = 0;
      t = 0;
      return true;
    }
    const auto upperIt = std::upper_bound(angles.begin() + 1, angles.end() - 1, angle);
    i = static_cast<std::size_t>(upperIt - angles.begin()) - 1;
    t = std::clamp((angle - angles[i]) / (angles[i + 1] - angles[i]), 0.0, 1.0);
    return true;
  };
  std::size_t hi = 0, vi = 0;
  double ht = 0, vt = 0;
  if (!bracket(h, hDeg, hi, ht) || !bracket(v, vDeg, vi, vt)) return 0.0;
  const std::size_t hj = std::min(hi + 1, h.size() - 1), vj = std::min(vi + 1, v.size() - 1);
  const double lower = (1 - ht) * candela[hi][vi] + ht * candela[hj][vi];
  const double upperValue = (1 - ht) * candela[hi][vj] + ht * candela[hj][vj];
  return (1 - vt) * lower + vt * upperValue;
}

Photometry typeBToTypeC(const std::vector<double>& h, const std::vector<double>& v,
                        const std::vector<std::vector<double>>& candela, Metadata metadata) {
  const bool lateralSymmetry = h.front() == 0.0;
  const int cSteps = 360 * kTypeBStepsPerDegree, gammaSteps = 180 * kTypeBStepsPerDegree;
  std::vector<double> cAngles(static_cast<std::size_t>(cSteps) + 1);
  std::vector<double> gammaAngles(static_cast<std::size_t>(gammaSteps) + 1);
  for (int i = 0; i <= cSteps; ++i)
    cAngles[static_cast<std::size_t>(i)] = static_cast<double>(i) / kTypeBStepsPerDegree;
  for (int i = 0; i <= gammaSteps; ++i)
    gammaAngles[static_cast<std::size_t>(i)] = static_cast<double>(i) / kTypeBStepsPerDegree;
  std::vector<std::vector<double>> table(cAngles.size(), std::vector<double>(gammaAngles.size()));
  for (std::size_t c = 0; c < cAngles.size(); ++c) {
    for (std::size_t g = 0; g < gammaAngles.size(); ++g) {
      double hDeg = 0, vDeg = 0;
      typeBAngles(cAngles[c], gammaAngles[g], hDeg, vDeg);
      if (lateralSymmetry) hDeg = std::abs(hDeg);
      table[c][g] = lookupTypeB(h, v, candela, hDeg, vDeg);
    }
  }
  table.back() = table.front();  // C360 is C0; keeps rounding of sin/cos from splitting them
  return Photometry(std::move(cAngles), std::move(gammaAngles), std::move(table),
                    lateralSymmetry ? Symmetry::C0C180 : Symmetry::None, std::move(metadata));
}

}  // namespace

Photometry readIes(const std::filesystem::path& file) {
  return parseIes(readTextFile(file), file.string());
}

Photometry parseIes(const std::string& text, const std::string& fileName) {
  const std::vector<std::string> lines = splitLines(text);
  const int lineCount = static_cast<int>(lines.size());
  if (lines.empty()) throw Error(fileName, "file is empty");

  const FormatInfo format = identifyFormat(lines.front());

  // Label lines up to TILT=. [MORE] continues the keyword before it; free text (1986 files, or
  // stray lines such as an SCCS id) is allowed and ignored.
  std::map<std::string, std::string> keywords;
  std::string lastKeyword;
  int tiltLine = -1;
  for (int i = format.hasVersionLine ? 1 : 0; i < lineCount; ++i) {
    const std::string line = trim(lines[static_cast<std::size_t>(i)]);
    if (upper(line).rfind("TILT", 0) == 0 && line.find('=') != std::string::npos) {
      tiltLine = i;
      break;
    }
    if (line.empty() || line.front() != '[') continue;
    const auto close = line.find(']');
    if (close == std::string::npos) continue;
    const std::string key = upper(trim(line.substr(1, close - 1)));
    const std::string value = trim(line.substr(close + 1));
    if (key == "MORE") {
      if (!lastKeyword.empty()) keywords[lastKeyword] += "\n" + value;
      continue;
    }
    lastKeyword = key;
    if (!keywords.contains(key))
      keywords[key] = value;
    else
      lastKeyword.clear();  // a repeated keyword: keep the first, drop its continuations
  }
  if (tiltLine < 0) throw Error(fileName, lineCount, "no TILT= line found");

  const std::string tiltLineText = trim(lines[static_cast<std::size_t>(tiltLine)]);
  const std::string tilt = trim(tiltLineText.substr(tiltLineText.find('=') + 1));
  const std::string tiltUpper = upper(tilt);
  if (tiltUpper != "NONE" && tiltUpper != "INCLUDE")
    throw Error(fileName, tiltLine + 1,
                "TILT file '" + tilt + "' is not supported (only TILT=NONE and TILT=INCLUDE)");

  NumberStream numbers(fileName, lineCount);
  for (int i = tiltLine + 1; i < lineCount; ++i)
    numbers.addLine(lines[static_cast<std::size_t>(i)], i + 1);

  if (tiltUpper == "INCLUDE") {
    // Lamp-to-luminaire geometry and tilt factors describe how the lamp output changes when the
    // luminaire is tilted in use; the distribution as measured is what we keep.
    const int geometry = numbers.integer("TILT lamp-to-luminaire geometry");
    if (geometry < 1 || geometry > 3)
      throw Error(fileName, numbers.lastTokenLine(),
                  "TILT lamp-to-luminaire geometry is " + std::to_string(geometry) +
                      " (expected 1, 2 or 3)");
    const int tiltCount = numbers.count("number of TILT angles", 1);
    numbers.ascendingAngles(tiltCount, "TILT angles");
    for (double factor : numbers.numbers(tiltCount, "TILT multiplying factors"))
      if (factor < 0)
        throw Error(fileName, numbers.lastTokenLine(), "negative TILT multiplying factor");
  }

  const int lampCount = numbers.count("number of lamps", 1);
  const double lumensPerLamp = numbers.number("lumens per lamp");
  if ((lumensPerLamp != -1.0 && lumensPerLamp < limits::kLeastFluxLm) ||
      lumensPerLamp * lampCount > limits::kFluxLm)
    throw Error(fileName, numbers.lastTokenLine(),
                "lumens per lamp is " + formatNumber(lumensPerLamp) + " (expected " +
                    formatNumber(limits::kLeastFluxLm) + ".." +
                    formatNumber(limits::kFluxLm / lampCount) + ", or -1 for absolute photometry)");
  const double multiplier = numbers.number("candela multiplier");
  if (multiplier <= 0.0)
    throw Error(fileName, numbers.lastTokenLine(),
                "candela multiplier is " + formatNumber(multiplier) + " (expected > 0)");
  const int verticalCount = numbers.count("number of vertical angles", 2);
  const int horizontalCount = numbers.count("number of horizontal angles", 1);
  const int photometricType = numbers.integer("photometric type");
  const int typeLine = numbers.lastTokenLine();
  if (photometricType == 3)
    throw Error(fileName, typeLine, "photometric type 3 (Type A) is not supported");
  if (photometricType != 1 && photometricType != 2)
    throw Error(fileName, typeLine,
                "photometric type is " + std::to_string(photometricType) +
                    " (expected 1 = Type C or 2 = Type B)");
  const int unitsType = numbers.integer("units type");
  if (unitsType != 1 && unitsType != 2)
    throw Error(fileName, numbers.lastTokenLine(),
                "units type is " + std::to_string(unitsType) + " (expected 1 = feet, 2 = metres)");
  const double toMetres = unitsType == 1 ? kFootInMetres : 1.0;
  // Negative width or length mark a round opening (LM-63-2019); kept as given.
  auto dimension = [&](const std::string& what) {
    const double metres = numbers.number(what) * toMetres;
    if (std::abs(metres) > limits::kLuminaireSizeM)
      throw Error(fileName, numbers.lastTokenLine(),
                  what + " is " + formatNumber(metres) + " m (at most " +
                      formatNumber(limits::kLuminaireSizeM) + " m: is the units type right?)");
    return metres;
  };
  const double width = dimension("luminous width");
  const double length = dimension("luminous length");
  const double height = dimension("luminous height");

  const double ballastFactor = numbers.number("ballast factor");
  if (ballastFactor <= 0.0)
    throw Error(fileName, numbers.lastTokenLine(),
                "ballast factor is " + formatNumber(ballastFactor) + " (expected > 0)");
  const double secondFactor =
      numbers.number(format.preLm63_1995 ? "ballast-lamp photometric factor" : "future-use field");
  double ballastLampFactor = 1.0;
  if (format.preLm63_1995) {
    if (secondFactor <= 0.0)
      throw Error(
          fileName, numbers.lastTokenLine(),
          "ballast-lamp photometric factor is " + formatNumber(secondFactor) + " (expected > 0)");
    ballastLampFactor = secondFactor;
  }
  const double inputWatts = numbers.number("input watts");
  if (inputWatts < 0.0 || (inputWatts > 0.0 && inputWatts < limits::kLeastPowerW) ||
      inputWatts > limits::kPowerW)
    throw Error(fileName, numbers.lastTokenLine(),
                "input watts is " + formatNumber(inputWatts) + " (expected " +
                    formatNumber(limits::kLeastPowerW) + ".." + formatNumber(limits::kPowerW) +
                    ", or 0 when not known)");

  const std::size_t verticalStart = numbers.position();
  const std::vector<double> vertical = numbers.ascendingAngles(verticalCount, "vertical angles");
  const int verticalLastLine = numbers.lastTokenLine();
  const int verticalFirstLine = numbers.token(verticalStart).line;
  const std::size_t horizontalStart = numbers.position();
  const std::vector<double> horizontal =
      numbers.ascendingAngles(horizontalCount, "horizontal angles");
  const int horizontalLastLine = numbers.lastTokenLine();
  const int horizontalFirstLine = numbers.token(horizontalStart).line;

  const int valueCount = verticalCount * horizontalCount;
  if (numbers.remaining() < static_cast<std::size_t>(valueCount))
    throw Error(fileName, lineCount,
                "expected " + std::to_string(valueCount) + " candela values, found " +
                    std::to_string(numbers.remaining()));
  const double scale = multiplier * ballastFactor * ballastLampFactor;
  std::vector<std::vector<double>> candela(static_cast<std::size_t>(horizontalCount));
  for (auto& plane : candela) {
    plane.reserve(static_cast<std::size_t>(verticalCount));
    for (int g = 0; g < verticalCount; ++g) {
      const double value = numbers.number("candela value");
      if (value < 0.0)
        throw Error(fileName, numbers.lastTokenLine(),
                    "negative candela value " + formatNumber(value));
      // Checked after the multipliers: each may be plausible and their product not.
      if (!(value * scale <= limits::kIntensityCd))
        throw Error(fileName, numbers.lastTokenLine(),
                    "candela value " + formatNumber(value) + " × multiplier and ballast factors " +
                        formatNumber(scale) + " = " + formatNumber(value * scale) +
                        " cd (at most " + formatNumber(limits::kIntensityCd) + " cd)");
      plane.push_back(value * scale);
    }
  }
  if (numbers.remaining() > 0)
    throw Error(fileName, numbers.token(numbers.position()).line,
                std::to_string(numbers.remaining()) +
                    " numbers left over after the candela values (do the angle counts match "
                    "the data?)");

  Metadata metadata;
  if (keywords.contains("LUMCAT") && !keywords["LUMCAT"].empty())
    metadata.name = keywords["LUMCAT"];
  else if (keywords.contains("LUMINAIRE") && !keywords["LUMINAIRE"].empty())
    metadata.name = keywords["LUMINAIRE"];
  else
    metadata.name = std::filesystem::path(fileName).stem().string();
  std::replace(metadata.name.begin(), metadata.name.end(), '\n', ' ');
  if (keywords.contains("MANUFAC")) metadata.manufacturer = keywords["MANUFAC"];
  metadata.colourRendering = colourRenderingOf(keywords);
  // A CCT keyword some makers add; LM-63 defines none.
  for (const char* key :
       {"_CCT", "CCT", "COLORTEMP", "_COLORTEMP", "_COLORTEMPERATURE", "COLORTEMPERATURE"})
    if (const auto it = keywords.find(key); it != keywords.end() && !metadata.colourTemperatureK)
      metadata.colourTemperatureK = parseColourTemperature(it->second);
  std::replace(metadata.manufacturer.begin(), metadata.manufacturer.end(), '\n', ' ');
  metadata.sourceFormat = format.name;
  metadata.declaredFluxLm = lumensPerLamp == -1.0 ? 0.0 : lampCount * lumensPerLamp;
  metadata.lightOutputRatio = 0.0;  // LM-63 does not carry it
  metadata.inputPowerW = inputWatts;
  metadata.widthM = width;
  metadata.lengthM = length;
  metadata.heightM = height;
  metadata.luminousArea = LuminousArea::fromIes(width, length, height);

  if (photometricType == 2) {
    if (vertical.front() < -180.0 || vertical.back() > 180.0)
      throw Error(fileName, vertical.front() < -180.0 ? verticalFirstLine : verticalLastLine,
                  "Type B vertical angles must lie within -180..180");
    if (horizontalCount < 2 || horizontal.front() < -90.0 || horizontal.front() > 0.0 ||
        horizontal.back() > 90.0)
      throw Error(fileName, horizontalFirstLine,
                  "Type B horizontal angles must run from -90..90 or from 0 (lateral symmetry) "
                  "up to at most 90");
    return typeBToTypeC(horizontal, vertical, candela, std::move(metadata));
  }

  if (vertical.front() < 0.0 || vertical.back() > 180.0)
    throw Error(fileName, vertical.front() < 0.0 ? verticalFirstLine : verticalLastLine,
                "Type C vertical angles must lie within 0..180, found " +
                    formatNumber(vertical.front()) + ".." + formatNumber(vertical.back()));

  const double first = horizontal.front(), last = horizontal.back();
  Symmetry symmetry = Symmetry::None;
  if (horizontalCount == 1)
    symmetry = Symmetry::Axial;
  else if (first == 0.0 && last == 90.0)
    symmetry = Symmetry::Quadrant;
  else if (first == 0.0 && last == 180.0)
    symmetry = Symmetry::C0C180;
  else if (first == 90.0 && last == 270.0)
    symmetry = Symmetry::C90C270;
  else if (first == 0.0 && last > 270.0 && last <= 360.0)
    symmetry = Symmetry::None;
  else
    throw Error(fileName, horizontalLastLine,
                "horizontal angles " + formatNumber(first) + ".." + formatNumber(last) +
                    " match no LM-63 symmetry (0, 0..90, 0..180, 90..270 or 0..360)");
  return Photometry::fromMeasuredPlanes(horizontal, vertical, std::move(candela), symmetry,
                                        std::move(metadata));
}

}  // namespace luxplan::photometry
