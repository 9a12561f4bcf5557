// SPDX-License-Identifier: MIT
// The magnitudes luxplan accepts from its input files (docs/limits.md). Past them a value is a
// unit or typing error, or a corrupt file, not a building: refused as bad input before it is
// used, where it would overflow a calculation, trip Embree's ray checks or ask for more memory
// than a workstation has.
#pragma once

#include <cstddef>

namespace luxplan::limits {

/// Largest distance of any model point, luminaire or probe from the origin, m, after the unit
/// conversion. Embree's rays are single precision: beyond 10⁶ m their points are 6 cm apart.
inline constexpr double kCoordinateM = 1e6;
/// Largest extent of a model along any axis, m (the longest buildings are about 1.5 km).
inline constexpr double kModelExtentM = 2000;
/// Largest luminous intensity of a photometry file after its multipliers, cd (a searchlight's
/// is of the order of 10⁸ cd).
inline constexpr double kIntensityCd = 1e9;
/// Largest luminous flux of a luminaire or lamp, lm.
inline constexpr double kFluxLm = 1e8;
/// Least declared lamp flux, lm: below it an efficacy or light output ratio is a 300-digit figure.
inline constexpr double kLeastFluxLm = 1e-3;
/// Largest electrical power of a luminaire, W.
inline constexpr double kPowerW = 1e6;
/// Least electrical power of a luminaire that declares one, W (0 is "not known").
inline constexpr double kLeastPowerW = 1e-3;
/// Largest luminous dimension of a luminaire, m.
inline constexpr double kLuminaireSizeM = 100;
/// Largest area of a model's surfaces, m² (the 99-room, three-storey office of the scale
/// benchmark has 19,345 m²).
inline constexpr double kSurfaceAreaM2 = 1e6;
/// Largest number of radiosity patches a model's room surfaces may make at the patch size asked
/// for (about 5 kB each once linked: the 99-room office makes 620,000).
inline constexpr double kPatches = 2e6;
/// Largest number of rooms a model or plan may declare.
inline constexpr std::size_t kRooms = 100000;

}  // namespace luxplan::limits
