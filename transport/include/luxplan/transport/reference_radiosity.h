// SPDX-License-Identifier: MIT
// Dense reference radiosity for small scenes: every patch pair's form factor by numerical
// integration with a visibility ray per point pair, a Gauss–Seidel solve, and irradiance at
// points summed over every patch. O(n²) in time and memory; the test oracle of the
// hierarchical solver (radiosity.h), which solves the same PatchMesh.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "luxplan/core/progress.h"
#include "luxplan/transport/patch_mesh.h"
#include "luxplan/transport/radiosity.h"
#include "luxplan/transport/ray_caster.h"

namespace luxplan::transport {

/// Radiosity of every patch from the dense solve, lm/m².
struct ReferenceSolution {
  std::vector<double> radiosity;  ///< per patch
  int iterations = 0;             ///< Gauss–Seidel sweeps
  double residual = 0;            ///< last max |ΔB| / max B
  bool converged = false;         ///< residual below the tolerance within the sweep limit
};

/// What the dense reference would cost on `patches` patches: pairs, rays and matrix memory.
struct ReferenceCost {
  std::uint64_t pairs = 0;    ///< unordered patch pairs, n (n − 1) / 2
  std::uint64_t maxRays = 0;  ///< pairs × point pairs per patch pair (before back-face culling)
  std::uint64_t matrixBytes = 0;  ///< the dense n × n form-factor matrix of doubles
};
ReferenceCost referenceCost(std::size_t patches, int pairsPerPatchPair);

/// Dense form factors F_ij between all patches of a PatchMesh.
///
/// Quadrature: F_ij = (1/N) Σ_k V_k F(x_k → j). The x_k are the centroids of the N congruent
/// sub-triangles of patch i by midpoint subdivision (N = `pairsPerPatchPair`, a power of 4);
/// F(x → j) is the closed-form (Lambert contour integral) form factor from the point to the
/// triangle j, clipped to the half-space in front of i; V_k is one Embree ray from x_k to a
/// paired sub-triangle centroid of j (a fixed stride permutation, so the rays are stratified
/// over both patches; ends lifted 1e-4 m along the normals). The closed-form inner integral
/// replaces the disk-regularised kernel cos cos / (π r² + A/n) of the hierarchical links: that
/// kernel underestimates touching pairs, and as a reference it converged too slowly (measured on
/// the two-room test scene: the mean work-plane indirect light rose 0.2 % from N = 16 to 64 and
/// 0.5 % more to 256; worst row-sum error 20 % at N = 64 in a box room). Pairs closer than about
/// three sample spacings take up to two more subdivision levels of i (16 N points), and a pair
/// whose rays are partly blocked is recomputed one level finer (4 N), so near fields and shadow
/// edges are resolved. A_i F_ij = A_j F_ji holds exactly.
class ReferenceRadiosity {
 public:
  /// Most patches the dense solver accepts (the matrix of 3000² doubles is 72 MB).
  static constexpr std::size_t kMaxPatches = 3000;

  /// Computes all form factors, in parallel over rows (TBB). Throws luxplan::Error when the mesh
  /// has more than kMaxPatches patches, and Cancelled; `pairsPerPatchPair` must be a power of 4
  /// (≥ 4; checked). `mesh` and `caster` must outlive this object.
  ReferenceRadiosity(const PatchMesh& mesh, const RayCaster& caster, int pairsPerPatchPair,
                     Progress& progress);

  std::size_t patchCount() const { return m_patches; }
  /// F_ij: the fraction of the light leaving patch i that reaches patch j, visibility included.
  double formFactor(std::size_t i, std::size_t j) const { return m_formFactors[i * m_patches + j]; }
  /// Σ_j F_ij of every patch (1 in a closed enclosure).
  std::vector<double> rowSums() const;

  /// Solves B = ρ (E_d + F B) by Gauss–Seidel until max |ΔB| / max B < `tolerance`.
  /// `patchDirect`: direct irradiance per patch, lx, one per patch (checked).
  ReferenceSolution solve(std::span<const double> patchDirect, double tolerance = 1e-8,
                          int maxIterations = 10000) const;

  /// Irradiance in lx at each (transparent) point from the patch radiosities (lm/m²):
  /// Σ_q B_q F(s → q) v_q, F the closed-form point-to-triangle form factor (clipped to the
  /// point's hemisphere) and v_q the visible share of patch q, from one ray to each of
  /// n = `samplesPerPatch` (a power of 4) sub-triangle centroids weighted by cos cos / r²; a
  /// partly hidden patch is sampled again with 4 n rays.
  /// GatherPoint::oracleArea and room are ignored (no culling beyond back faces). `rays`
  /// counts the rays cast. Throws Cancelled; one radiosity per patch and a power of 4 samples
  /// are checked.
  std::vector<double> gather(std::span<const double> radiosity, std::span<const GatherPoint> points,
                             int samplesPerPatch, Progress& progress,
                             std::uint64_t* rays = nullptr) const;

  /// Visibility rays cast for the form factors.
  std::uint64_t rays() const { return m_rays; }
  /// Wall time of the form-factor computation, s.
  double formFactorSeconds() const { return m_seconds; }

 private:
  const PatchMesh* m_mesh;
  const RayCaster* m_caster;
  std::size_t m_patches = 0;
  std::vector<double> m_formFactors;  ///< row-major n × n
  std::uint64_t m_rays = 0;
  double m_seconds = 0;
};

}  // namespace luxplan::transport
