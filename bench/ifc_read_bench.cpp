// SPDX-License-Identifier: MIT
// IFC import time: the whole import (STEP parse, geometry, rooms from IfcSpace) of each file,
// median of N runs, against the 5 s a model of this size may take (the target the IFC reader's
// tests used to assert; STYLE.md: benchmarks check time, tests check results).
// Usage: ifc_read_bench [FILE.ifc ...] [--repeat N] (default: the shared IFC samples). Prints a
// table and one JSON line.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "luxplan/core/diagnostics.h"
#include "luxplan/io/ifc_reader.h"

using namespace luxplan;

namespace {

constexpr double kTargetSeconds = 5.0;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::filesystem::path> files;
  int repeat = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc)
      repeat = std::max(1, std::stoi(argv[++i]));
    else
      files.emplace_back(a);
  }
  if (files.empty())
    for (const char* name : {"AC20-FZK-Haus.ifc", "duplex.ifc", "IfcOpenHouse_IFC4.ifc"})
      files.push_back(std::filesystem::path(LUXPLAN_BENCH_IFC_DIR) / name);

  struct Row {
    std::string name;
    double megabytes = 0, seconds = 0;
    std::size_t entities = 0, rooms = 0;
  };
  std::vector<Row> rows;
  bool within = true;
  for (const auto& file : files) {
    if (!std::filesystem::is_regular_file(file)) {
      fmt::print(stderr, "ifc_read_bench: {}: no such file\n", file.string());
      return 2;
    }
    Row row;
    row.name = file.filename().string();
    row.megabytes = static_cast<double>(std::filesystem::file_size(file)) / (1 << 20);
    std::vector<double> seconds;
    for (int run = 0; run < repeat; ++run) {
      Diagnostics diagnostics;
      io::IfcReport report;
      const Scene scene = io::readIfc(file, io::IfcOptions{}, diagnostics, &report);
      seconds.push_back(report.loadSeconds);
      row.entities = report.entityCount;
      row.rooms = scene.rooms.size();
    }
    row.seconds = median(seconds);
    within = within && row.seconds <= kTargetSeconds;
    rows.push_back(row);
  }

  fmt::print("IFC import benchmark ({} runs each, target {:.0f} s a file)\n", repeat,
             kTargetSeconds);
  fmt::print("{:<28}{:>8}{:>10}{:>7}{:>12}\n", "file", "MB", "entities", "rooms", "s (median)");
  for (const Row& r : rows)
    fmt::print("{:<28}{:>8.1f}{:>10}{:>7}{:>12.3f}\n", r.name, r.megabytes, r.entities, r.rooms,
               r.seconds);
  std::string json =
      "{\"benchmark\":\"ifc_read\",\"target_s\":" + fmt::format("{:.1f}", kTargetSeconds) +
      ",\"files\":[";
  for (std::size_t k = 0; k < rows.size(); ++k)
    json += fmt::format(
        "{}{{\"file\":\"{}\",\"mb\":{:.2f},\"entities\":{},\"rooms\":{},\"seconds\":{:.4f}}}",
        k ? "," : "", rows[k].name, rows[k].megabytes, rows[k].entities, rows[k].rooms,
        rows[k].seconds);
  json += fmt::format("],\"runs\":{},\"within_target\":{}}}", repeat, within ? "true" : "false");
  fmt::print("{}\n", json);
  return within ? 0 : 1;
}
