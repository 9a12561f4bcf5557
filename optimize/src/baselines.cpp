// SPDX-License-Identifier: MIT
#include "baselines.h"

#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <numeric>

#include "luxplan/optimize/nnls.h"

namespace luxplan::optimize::detail {

std::vector<std::uint32_t> arrayCells(const transport::CandidateSet& cs, std::size_t room, int n) {
  std::vector<std::uint32_t> cells;
  if (n <= 0 || room + 1 >= cs.roomStart.size()) return cells;
  const std::size_t first = cs.roomStart[room], last = cs.roomStart[room + 1];
  if (first == last) return cells;
  Eigen::AlignedBox2d box;
  for (std::size_t c = first; c < last; ++c) box.extend(cs.positions[c].head<2>());
  const double width = std::max(1e-6, box.sizes().x()), depth = std::max(1e-6, box.sizes().y());
  int nx = 1, ny = n;
  double best = std::numeric_limits<double>::infinity();
  for (int x = 1; x <= n; ++x) {
    const int y = (n + x - 1) / x;
    const double shape = (width / x) / (depth / y);
    const double score = std::max(shape, 1 / shape);
    if (score < best - 1e-9) {
      best = score;
      nx = x;
      ny = y;
    }
  }
  const int shortRow = ny / 2, inShortRow = n - nx * (ny - 1);
  for (int j = 0; j < ny; ++j) {
    const int m = j == shortRow ? inShortRow : nx;
    for (int i = 0; i < m; ++i) {
      const Vec2 target = box.min() + Vec2((i + 0.5) / m * width, (j + 0.5) / ny * depth);
      std::uint32_t bestCell = static_cast<std::uint32_t>(first);
      double bestDistance = std::numeric_limits<double>::infinity();
      for (std::size_t c = first; c < last; ++c) {
        const double d = (cs.positions[c].head<2>() - target).squaredNorm();
        if (d < bestDistance && std::find(cells.begin(), cells.end(), c) == cells.end()) {
          bestDistance = d;
          bestCell = static_cast<std::uint32_t>(c);
        }
      }
      cells.push_back(bestCell);
    }
  }
  return cells;
}

// The uniform-array baseline: per room an array of `perRoom[r]` cells (arrayCells), one common
// output per room by NNLS.
DesignResult uniformArray(const transport::TransportOperator& op, const Weighted& w,
                          const DesignSettings& s, const std::vector<int>& perRoom) {
  const transport::CandidateSet& cs = op.candidates();
  DesignResult result;
  std::vector<std::vector<std::uint32_t>> groups;
  for (std::size_t r = 0; r + 1 < cs.roomStart.size() && r < perRoom.size(); ++r) {
    std::vector<std::uint32_t> cells = arrayCells(cs, r, perRoom[r]);
    if (!cells.empty()) groups.push_back(std::move(cells));
  }
  // One column per room: the sum of its array's columns.
  Eigen::MatrixXd a(w.a.rows(), static_cast<Eigen::Index>(groups.size()));
  for (std::size_t g = 0; g < groups.size(); ++g) {
    a.col(static_cast<Eigen::Index>(g)).setZero();
    for (std::uint32_t c : groups[g])
      a.col(static_cast<Eigen::Index>(g)) += w.a.col(c).cast<double>();
  }
  const NnlsResult fit = nnls(a, w.b, upperBounds(static_cast<int>(groups.size()), s.maxEmittance));
  std::vector<double> emittance;
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (std::uint32_t c : groups[g]) {
      result.cells.push_back(c);
      result.positions.push_back(cs.positions[c]);
      result.rooms.push_back(cs.room[c]);
      emittance.push_back(fit.x[static_cast<Eigen::Index>(g)]);
    }
  result.emittance = Eigen::Map<const Eigen::VectorXd>(emittance.data(),
                                                       static_cast<Eigen::Index>(emittance.size()));
  result.coarseError = result.error = fit.residual / w.bNorm;
  return result;
}

// The Lin et al. 2013 baseline. Cells are grouped into a hierarchy of cubes (2^l cells a side);
// from the coarsest level with at most 256 cubes down to single cells, NNLS over the active
// cubes (each stands for the mean of its cells' columns) switches cubes off (clamping) and the
// lit ones are subdivided. The lit cells of the finest level are then clustered to k by
// emittance-weighted k-means, each cluster becoming the lit cell nearest its centroid.
std::vector<std::uint32_t> lin2013Cells(const transport::TransportOperator& op, const Weighted& w,
                                        const DesignSettings& s) {
  const transport::CandidateSet& cs = op.candidates();
  const double h = cs.spacing > 0 ? cs.spacing : 1.0;
  // Column c of `w` is candidate w.cell[c].
  auto position = [&](std::size_t c) -> const Vec3& { return cs.positions[w.cell[c]]; };
  Eigen::AlignedBox3d box;
  for (std::size_t c = 0; c < w.cell.size(); ++c) box.extend(position(c));
  auto key = [&](std::size_t c, int level) {
    const double size = h * static_cast<double>(1 << level);
    const Eigen::Array3d q = ((position(c) - box.min()) / size).array().floor();
    return std::array<long, 4>{static_cast<long>(q.x()), static_cast<long>(q.y()),
                               static_cast<long>(q.z()),
                               static_cast<long>(w.room[c])};  // cubes do not span rooms
  };
  auto groupBy = [&](const std::vector<std::uint32_t>& cells, int level) {
    std::map<std::array<long, 4>, std::vector<std::uint32_t>> groups;
    for (std::uint32_t c : cells) groups[key(c, level)].push_back(c);
    std::vector<std::vector<std::uint32_t>> out;
    for (auto& [k, g] : groups) out.push_back(std::move(g));
    return out;
  };
  std::vector<std::uint32_t> all;
  for (std::uint32_t c = 0; c < w.a.cols(); ++c)
    if (w.a.col(c).squaredNorm() > 0) all.push_back(c);
  int level = 0;
  while (groupBy(all, level).size() > 256 && level < 20) ++level;
  std::vector<std::vector<std::uint32_t>> active = groupBy(all, level);
  std::vector<std::uint32_t> lit;
  Eigen::VectorXd litEmittance;
  for (;; --level) {
    Eigen::MatrixXd a(w.a.rows(), static_cast<Eigen::Index>(active.size()));
    for (std::size_t g = 0; g < active.size(); ++g) {
      a.col(static_cast<Eigen::Index>(g)).setZero();
      for (std::uint32_t c : active[g])
        a.col(static_cast<Eigen::Index>(g)) += w.a.col(c).cast<double>();
      a.col(static_cast<Eigen::Index>(g)) /= static_cast<double>(active[g].size());
    }
    const NnlsResult fit = nnls(a, w.b);
    const double top = fit.x.size() > 0 ? fit.x.maxCoeff() : 0.0;
    std::vector<std::vector<std::uint32_t>> kept;
    std::vector<double> keptX;
    for (std::size_t g = 0; g < active.size(); ++g)
      if (fit.x[static_cast<Eigen::Index>(g)] > 1e-9 * top) {
        kept.push_back(active[g]);
        keptX.push_back(fit.x[static_cast<Eigen::Index>(g)]);
      }
    if (level == 0 || kept.empty()) {
      for (std::size_t g = 0; g < kept.size(); ++g) lit.push_back(kept[g].front());
      litEmittance =
          Eigen::Map<Eigen::VectorXd>(keptX.data(), static_cast<Eigen::Index>(keptX.size()));
      break;
    }
    active.clear();
    for (const auto& cube : kept)
      for (auto& child : groupBy(cube, level - 1)) active.push_back(std::move(child));
  }
  const auto k = static_cast<std::size_t>(s.lights);
  if (lit.size() <= k) return lit;
  // Emittance-weighted k-means of the lit cells, seeded with the k brightest.
  std::vector<std::size_t> order(lit.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return litEmittance[a] > litEmittance[b]; });
  std::vector<Vec3> centre;
  for (std::size_t j = 0; j < k; ++j) centre.push_back(position(lit[order[j]]));
  std::vector<std::size_t> cluster(lit.size(), 0);
  for (int it = 0; it < 30; ++it) {
    for (std::size_t i = 0; i < lit.size(); ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < k; ++j) {
        const double d = (position(lit[i]) - centre[j]).squaredNorm();
        if (d < best) {
          best = d;
          cluster[i] = j;
        }
      }
    }
    std::vector<Vec3> sum(k, Vec3::Zero());
    std::vector<double> weight(k, 0.0);
    for (std::size_t i = 0; i < lit.size(); ++i) {
      sum[cluster[i]] += litEmittance[static_cast<Eigen::Index>(i)] * position(lit[i]);
      weight[cluster[i]] += litEmittance[static_cast<Eigen::Index>(i)];
    }
    for (std::size_t j = 0; j < k; ++j)
      if (weight[j] > 0) centre[j] = sum[j] / weight[j];
  }
  // Each cluster's light: its lit cell nearest the weighted centroid (a cell in free space).
  std::vector<std::uint32_t> cells;
  for (std::size_t j = 0; j < k; ++j) {
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t pick = lit[order[j]];
    for (std::size_t i = 0; i < lit.size(); ++i) {
      const double d = (position(lit[i]) - centre[j]).squaredNorm();
      if (cluster[i] == j && d < best &&
          std::find(cells.begin(), cells.end(), lit[i]) == cells.end()) {
        best = d;
        pick = lit[i];
      }
    }
    if (std::find(cells.begin(), cells.end(), pick) == cells.end()) cells.push_back(pick);
  }
  return cells;
}

}  // namespace luxplan::optimize::detail
