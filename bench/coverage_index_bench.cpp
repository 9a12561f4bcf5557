// SPDX-License-Identifier: MIT
// Coverage index: build time, query time (k = 10) and recall@10 of brute force and FLANN at
// several `checks`, on random operator-like matrices (rooms of samples, each candidate lighting
// its own room by the cosine law plus a uniform share, 3 % through doors to neighbours).
// "dist ratio" is the mean over queries of the mean distance of FLANN's 10 to the normalised query
// over that of the exact 10 (1 = as good as exact; a miss costs little when it is nearly as near).
// Usage: coverage_index_bench [SAMPLESxCANDIDATESxROOMS ...] (default 225x2500x9 225x29000x9
// 3000x1000x30). Prints a table and one JSON line.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "luxplan/optimize/coverage_index.h"

using namespace luxplan::optimize;
using Clock = std::chrono::steady_clock;

namespace {

struct Size {
  int samples = 0, candidates = 0, rooms = 0;
};

struct Operator {
  Eigen::MatrixXf columns;
  std::vector<int> roomOfSample;
};

Operator operatorLike(const Size& size, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int rooms = size.rooms;
  const int roomsX = static_cast<int>(std::ceil(std::sqrt(rooms)));
  const double roomSize = 4.0, height = 2.0;
  auto origin = [&](int room) {
    return Eigen::Vector2d((room % roomsX) * roomSize, (room / roomsX) * roomSize);
  };
  std::vector<bool> door(static_cast<std::size_t>(rooms * rooms));
  for (int a = 0; a < rooms; ++a)
    for (int b = a + 1; b < rooms; ++b) {
      const bool adjacent = (b == a + 1 && b % roomsX != 0) || b == a + roomsX;
      door[a * rooms + b] = door[b * rooms + a] = adjacent && u(rng) < 0.5;
    }
  Operator op;
  op.columns = Eigen::MatrixXf::Zero(size.samples, size.candidates);
  std::vector<Eigen::Vector2d> points(static_cast<std::size_t>(size.samples));
  for (int i = 0; i < size.samples; ++i) {
    op.roomOfSample.push_back(i % rooms);
    points[i] = origin(i % rooms) + roomSize * Eigen::Vector2d(u(rng), u(rng));
  }
  for (int j = 0; j < size.candidates; ++j) {
    const int room = j % rooms;
    const Eigen::Vector2d light = origin(room) + roomSize * Eigen::Vector2d(u(rng), u(rng));
    const double indirect = 0.02 + 0.03 * u(rng);
    for (int i = 0; i < size.samples; ++i) {
      const int r = op.roomOfSample[i];
      if (r != room && !door[room * rooms + r]) continue;
      const double d2 = (points[i] - light).squaredNorm() + height * height;
      double e = height / (d2 * std::sqrt(d2)) + indirect;
      if (r != room) e *= 0.03;
      op.columns(i, j) = static_cast<float>(e);
    }
  }
  return op;
}

// Half: a uniform goal less what 1–5 random lights give (clipped); half: one or two dark rooms.
std::vector<Eigen::VectorXf> residuals(const Operator& op, int rooms, int count,
                                       std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::uniform_int_distribution<int> column(0, static_cast<int>(op.columns.cols()) - 1);
  std::uniform_int_distribution<int> room(0, rooms - 1);
  const Eigen::Index samples = op.columns.rows();
  std::vector<Eigen::VectorXf> queries;
  for (int q = 0; q < count; ++q) {
    Eigen::VectorXf r(samples);
    if (q % 2 == 0) {
      Eigen::VectorXf lit = Eigen::VectorXf::Zero(samples);
      for (int l = 0; l < 1 + q % 5; ++l) lit += (0.5f + u(rng)) * op.columns.col(column(rng));
      r = (Eigen::VectorXf::Constant(samples, lit.maxCoeff() * 0.8f) - lit).cwiseMax(0.0f);
    } else {
      const int a = room(rng), b = room(rng);
      for (Eigen::Index i = 0; i < samples; ++i)
        r[i] = (op.roomOfSample[i] == a || op.roomOfSample[i] == b) ? 0.5f + u(rng) : 0.0f;
    }
    queries.push_back(r);
  }
  return queries;
}

struct Row {
  Size size;
  std::string method;
  int checks = 0;
  double buildSeconds = 0, queryMs = 0, recall = 1, distanceRatio = 1;
};

// Mean Euclidean distance of the candidates `found` (unit coverage vectors) to q / ‖q‖.
double meanDistance(const Eigen::MatrixXf& columns, const Eigen::VectorXf& q,
                    const std::vector<std::uint32_t>& found) {
  const Eigen::VectorXd unit = q.cast<double>().normalized();
  double sum = 0;
  for (std::uint32_t j : found) sum += (columns.col(j).cast<double>().normalized() - unit).norm();
  return found.empty() ? 0 : sum / static_cast<double>(found.size());
}

double distanceRatio(const CoverageIndex& approximate, const CoverageIndex& exact,
                     const Eigen::MatrixXf& columns, const std::vector<Eigen::VectorXf>& queries) {
  double sum = 0;
  for (const Eigen::VectorXf& q : queries)
    sum += meanDistance(columns, q, approximate.nearest(q, 10)) /
           meanDistance(columns, q, exact.nearest(q, 10));
  return sum / static_cast<double>(queries.size());
}

// Mean wall-clock time of one k = 10 query, in ms, after one pass to warm caches.
double queryMs(const CoverageIndex& index, const std::vector<Eigen::VectorXf>& queries) {
  std::size_t sink = 0;
  for (const Eigen::VectorXf& q : queries) sink += index.nearest(q, 10).size();
  const auto start = Clock::now();
  for (const Eigen::VectorXf& q : queries) sink += index.nearest(q, 10).size();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (sink == 0) std::fputs("(no results)\n", stderr);
  return 1e3 * seconds / static_cast<double>(queries.size());
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<Size> sizes;
  for (int a = 1; a < argc; ++a) {
    Size s;
    if (std::sscanf(argv[a], "%dx%dx%d", &s.samples, &s.candidates, &s.rooms) != 3 ||
        s.samples < 1 || s.candidates < 1 || s.rooms < 1) {
      std::fprintf(stderr, "usage: %s [SAMPLESxCANDIDATESxROOMS ...]\n", argv[0]);
      return 2;
    }
    sizes.push_back(s);
  }
  if (sizes.empty()) sizes = {{225, 2500, 9}, {225, 29000, 9}, {3000, 1000, 30}};

  std::vector<Row> rows;
  for (const Size& size : sizes) {
    const Operator op = operatorLike(size, 1);
    const std::vector<Eigen::VectorXf> queries = residuals(op, size.rooms, 200, 2);
    IndexSettings exactSettings;
    exactSettings.kind = IndexKind::Exact;
    const CoverageIndex exact(op.columns, exactSettings);
    rows.push_back({size, "exact", 0, exact.buildSeconds(), queryMs(exact, queries), 1.0});
    for (bool kmeans : {false, true})
      for (int checks : {32, 128, 512}) {
        IndexSettings flannSettings;
        flannSettings.kmeans = kmeans;
        flannSettings.checks = checks;
        const CoverageIndex flann(op.columns, flannSettings);
        rows.push_back({size, kmeans ? "kmeans" : "kdtree", checks, flann.buildSeconds(),
                        queryMs(flann, queries), recallAt(flann, exact, queries, 10),
                        distanceRatio(flann, exact, op.columns, queries)});
      }
  }

  fmt::print("{:>8} {:>10} {:>6} {:>7} {:>10} {:>10} {:>9} {:>10}\n", "samples", "candidates",
             "rooms", "method", "build s", "query ms", "recall@10", "dist ratio");
  for (const Row& r : rows)
    fmt::print(
        "{:>8} {:>10} {:>6} {:>7} {:>10.4f} {:>10.4f} {:>9.3f} {:>10.4f}\n", r.size.samples,
        r.size.candidates, r.size.rooms,
        r.method == "exact" ? std::string("exact") : fmt::format("{} c{}", r.method, r.checks),
        r.buildSeconds, r.queryMs, r.recall, r.distanceRatio);
  std::string json = "{\"bench\":\"coverage_index\",\"k\":10,\"trees\":4,\"rows\":[";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    json += fmt::format(
        "{}{{\"samples\":{},\"candidates\":{},\"rooms\":{},\"method\":\"{}\",\"checks\":{},"
        "\"build_s\":{:.6f},\"query_ms\":{:.6f},\"recall_at_10\":{:.4f},\"distance_ratio\":{:.4f}}"
        "}",
        i ? "," : "", r.size.samples, r.size.candidates, r.size.rooms, r.method, r.checks,
        r.buildSeconds, r.queryMs, r.recall, r.distanceRatio);
  }
  fmt::print("{}]}}\n", json);
}
