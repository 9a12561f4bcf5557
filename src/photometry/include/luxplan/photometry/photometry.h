// SPDX-License-Identifier: MIT
// Luminous intensity distributions: measured (IES LM-63, EULUMDAT) and built-in.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "luxplan/core/geometry.h"

namespace luxplan::photometry {

/// Which part of the C-plane circle the source file measured; the table is always expanded to
/// the full 0..360 circle, this records what the file said.
enum class Symmetry {
  None,      ///< full 0..360 measured
  Axial,     ///< one C-plane (rotationally symmetric)
  C0C180,    ///< symmetric about the C0-C180 plane (0..180 measured)
  C90C270,   ///< symmetric about the C90-C270 plane (90..270 measured)
  Quadrant,  ///< symmetric about both planes (0..90 measured)
};
const char* toString(Symmetry symmetry);

/// The luminous opening a file declares: the surface whose luminance a glare rating sees. In the
/// luminaire's frame (C0 = local +x, C90 = +y, aim −z), in m. IES LM-63 gives the length along
/// 0–180° and the width along 90–270° (North American practice: 0° along a linear luminaire);
/// EULUMDAT gives the length along C90–C270 and the width along C0–C180 (CIE practice: C0
/// across a linear luminaire, which CIE 190's crosswise and endwise views assume).
struct LuminousArea {
  enum class Shape {
    None,            ///< the file gives no opening (an IES "point": 0 0 0)
    Box,             ///< flat rectangle sizeX × sizeY with side faces of the four heights
    Disc,            ///< round, diameter sizeX, with a cylindrical side of height heightC0
    Ellipse,         ///< elliptical sizeX × sizeY with an elliptical side of height heightC0
    Sphere,          ///< diameter sizeX
    Ellipsoid,       ///< axes sizeX, sizeY and heightC0
    CylinderAlongX,  ///< horizontal cylinder: length sizeX, diameter sizeY
    CylinderAlongY,  ///< horizontal cylinder: length sizeY, diameter sizeX
  };
  Shape shape = Shape::None;
  double sizeX = 0, sizeY = 0;  ///< extents along C0–C180 and C90–C270, m
  /// Heights of the luminous side faces seen from C0, C90, C180 and C270, m (one value for the
  /// round shapes, in heightC0).
  double heightC0 = 0, heightC90 = 0, heightC180 = 0, heightC270 = 0;

  /// From LM-63's width, length and height (m, as the file gives them: negative values and
  /// zeros mark the shapes of LM-63-2002 Table 1; a combination it does not list is a box of the
  /// absolute values).
  static LuminousArea fromIes(double width, double length, double height);
  /// From EULUMDAT's length (or diameter), width (0: round) and the four heights, m.
  static LuminousArea fromEulumdat(double length, double width, double heightC0, double heightC90,
                                   double heightC180, double heightC270);

  /// Area in m² of the opening projected on a plane perpendicular to the direction (C, γ) from
  /// the luminaire (γ from the nadir): what an observer there sees, for luminance L = I / A and
  /// solid angle ω = A / r².
  double projectedArea(double cDeg, double gammaDeg) const;
  bool empty() const { return shape == Shape::None; }
};
const char* toString(LuminousArea::Shape shape);

/// Descriptive data a luminaire file carries besides its intensity table.
struct Metadata {
  std::string name;           ///< luminaire name or catalogue number
  std::string manufacturer;   ///< maker, empty when the file gives none
  std::string sourceFormat;   ///< "IES LM-63-2002", "EULUMDAT", "built-in", ...
  double declaredFluxLm = 0;  ///< total lamp flux the file declares in lm; 0 when it declares none
                              ///< (absolute photometry)
  double lightOutputRatio =
      0;                   ///< luminaire flux / lamp flux declared by the file (0..1); 0 if unknown
  double inputPowerW = 0;  ///< input power in W; 0 when the file gives none
  double widthM = 0, lengthM = 0, heightM = 0;  ///< luminous opening in m, as the file gives it
  LuminousArea luminousArea;                    ///< the same as a shape in the luminaire's frame
  /// Colour rendering index Ra the file gives (EULUMDAT: the lowest of its lamp sets; IES: a CRI
  /// keyword); nullopt when it gives none, which is not a pass.
  std::optional<double> colourRendering;
  /// Correlated colour temperature the file gives, K (EULUMDAT: the first lamp set's colour
  /// appearance; IES: a CCT keyword); nullopt when it gives none.
  std::optional<double> colourTemperatureK;
};

/// Ra from a colour-rendering field as files write it: a number ("80", "Ra 80", ">= 90",
/// "CRI95", "80-89": the lowest), or a CIE group (1A ≥ 90, 1B ≥ 80, 2A ≥ 70, 2B ≥ 60, 3 ≥ 40,
/// 4 ≥ 20; 1 ≥ 80 and 2 ≥ 60 without the letter). nullopt for "", "0", "-" and anything else.
std::optional<double> parseColourRendering(std::string_view text);

/// A correlated colour temperature in K from a colour-appearance field: a number of 1000 to
/// 20000 ("3000", "4000 K", "6500K"), or a CIE colour code of three digits whose first gives the
/// Ra class and the other two the hundreds of kelvin ("830": 3000 K, "927": 2700 K). nullopt for
/// "", "0", "WW" and anything else.
std::optional<double> parseColourTemperature(std::string_view text);

/// Intensity I(C, γ) in cd over the full sphere, Type C convention: γ is measured from the
/// nadir (the luminaire's aim, local −z), C from local +x towards local +y.
/// Stored on a (C, γ) grid expanded to C in [0, 360] and γ in [0, 180]; values in between are
/// interpolated bilinearly; angles need not be evenly spaced.
class Photometry {
 public:
  Photometry() = default;
  /// Builds a distribution from a C-plane / γ table. `cAnglesDeg` ascending, covering [0, 360]
  /// (first 0, last 360); `gammaAnglesDeg` ascending, covering [0, 180]; `candela[c][g]` in cd.
  Photometry(std::vector<double> cAnglesDeg, std::vector<double> gammaAnglesDeg,
             std::vector<std::vector<double>> candela, Symmetry symmetry, Metadata metadata);

  /// An isotropic source emitting `fluxLm` lm (I = Φ / 4π in every direction).
  static Photometry isotropic(double fluxLm);
  /// A Lambertian emitter facing its aim: I = I0 cos γ for γ ≤ 90°, zero above, Φ = π I0.
  static Photometry lambertian(double fluxLm);
  /// Builds a distribution from the C-planes a file measured, mirrored to the full circle as
  /// `symmetry` says: Axial one plane (any angle), Quadrant 0..90, C0C180 0..180, C90C270
  /// 90..270, None 0..360 (a last angle below 360 wraps to C0). `gammaAnglesDeg` ascending
  /// within [0, 180]; outside the measured γ range the intensity is zero. `candela[c][g]` in cd.
  /// The readers validate their input first; a table that breaks these rules is a bug.
  static Photometry fromMeasuredPlanes(std::vector<double> cAnglesDeg,
                                       std::vector<double> gammaAnglesDeg,
                                       std::vector<std::vector<double>> candela, Symmetry symmetry,
                                       Metadata metadata);

  /// Intensity in cd at C-plane angle `cDeg` (any value, wrapped) and γ `gammaDeg` in [0, 180].
  double intensity(double cDeg, double gammaDeg) const;
  /// Intensity in cd towards a unit direction in the luminaire's local frame (aim = −z,
  /// C0 = +x, C90 = +y).
  double intensity(const Vec3& localDirection) const;

  /// Total luminous flux in lm, integrated over the sphere from the interpolated table.
  double flux() const { return m_flux; }
  /// Largest tabulated intensity in cd.
  double peakIntensity() const;
  /// Largest γ in degrees at which any C-plane has a non-zero intensity (0 for a dark table):
  /// no light leaves the luminaire beyond it, so callers can skip those directions.
  double cutoffGamma() const { return m_cutoffGamma; }

  /// A copy whose intensities are multiplied by `factor` (also the declared flux and power).
  Photometry scaled(double factor) const;

  Symmetry symmetry() const { return m_symmetry; }
  const Metadata& metadata() const { return m_metadata; }
  const std::vector<double>& cAngles() const { return m_c; }
  const std::vector<double>& gammaAngles() const { return m_gamma; }
  /// candela()[c][g] in cd, on cAngles() × gammaAngles().
  const std::vector<std::vector<double>>& candela() const { return m_candela; }

 private:
  double computeCutoffGamma() const;

  std::vector<double> m_c;
  std::vector<double> m_gamma;
  std::vector<std::vector<double>> m_candela;
  // Per quarter degree, the interval of m_c and of m_gamma that holds it (the search for an
  // angle starts there): intensity() is asked once per lit ray.
  std::vector<std::uint32_t> m_cStart, m_gammaStart;
  bool m_axial = false;  ///< every C-plane the same: the intensity depends on γ alone
  Symmetry m_symmetry = Symmetry::Axial;
  Metadata m_metadata;
  double m_flux = 0;
  double m_cutoffGamma = 0;  ///< cached: directIlluminance() asks for it per call
};

/// Reads an IES LM-63 file (1986, IESNA91, LM-63-1995, -2002, -2019). Throws luxplan::Error with
/// file and line on malformed input.
Photometry readIes(const std::filesystem::path& file);
/// The same from the file's text; `name` stands for the file in messages.
Photometry parseIes(const std::string& text, const std::string& name);
/// Reads a EULUMDAT (.ldt) file. Throws luxplan::Error with file and line on malformed input.
Photometry readEulumdat(const std::filesystem::path& file);
/// Reads a photometry file by its extension (.ies, .ldt; case-insensitive; the table of formats
/// is photometry/formats.h).
Photometry readFile(const std::filesystem::path& file);

/// The name a luminaire file gives the luminaire placed when a design names none.
inline constexpr const char* kDefaultLuminaire = "default";
/// That luminaire, carried in the program: data/photometry/examp1.ies, the Ledalite 251602SN-12EO
/// direct/indirect pendant (5,297 lm, 63.7 W; 1,065 cd peak at C90 γ 25°, 92.8° beam in
/// C90-C270), a general-lighting luminaire.
Photometry defaultLuminaire();
/// Whether a luminaire file's photometry is one luxplan carries rather than a file:
/// "isotropic", "lambertian" (both need a flux) and kDefaultLuminaire.
bool isBuiltIn(const std::string& name);

/// Figures a lighting designer reads off a photometry (see `luxplan luminaire`).
///
/// Beam and field angles are full angles (both sides of the peak added) in degrees, as DIALux
/// and Relux quote them (issue 17): from the peak direction (C_peak, γ_peak), along a great
/// circle through it, to where the interpolated intensity first falls below 50 % (beam) or
/// 10 % (field) of the peak, clamped to 0..180. The "peak plane" is the C-plane C_peak with its
/// opposite C_peak + 180 (a downlight's C0-C180 when its peak is at the nadir, as before); the
/// "cross plane" is the great circle through the peak direction perpendicular to the peak plane
/// (C90-C270 when the peak is at the nadir or zenith). A peak at a pole is reported at C0.
struct Summary {
  double integratedFluxLm = 0;    ///< flux from integrating the distribution, lm
  double declaredFluxLm = 0;      ///< lamp flux declared in the file, lm (0: none)
  double lightOutputRatio = 0;    ///< declared LOR (0..1), or integrated / declared when not given
  double inputPowerW = 0;         ///< W (0: unknown)
  double efficacyLmPerW = 0;      ///< integrated flux / input power, lm/W (0 when power unknown)
  double peakIntensityCd = 0;     ///< largest tabulated intensity, cd
  double peakCDeg = 0;            ///< C-plane of the peak, degrees in [0, 360) (0 at a pole)
  double peakGammaDeg = 0;        ///< γ of the peak from the nadir, degrees in [0, 180]
  double beamAngleDeg = 0;        ///< full angle to 50 % of the peak in the peak plane, 0..180°
  double fieldAngleDeg = 0;       ///< full angle to 10 % of the peak in the peak plane, 0..180°
  double beamAngleCrossDeg = 0;   ///< full angle to 50 % of the peak in the cross plane, 0..180°
  double fieldAngleCrossDeg = 0;  ///< full angle to 10 % of the peak in the cross plane, 0..180°
  Symmetry symmetry = Symmetry::Axial;  ///< the symmetry the file declares
};
/// The summary of `photometry`; finite for every valid table (a dark one has all angles 0).
Summary summarize(const Photometry& photometry);

}  // namespace luxplan::photometry
