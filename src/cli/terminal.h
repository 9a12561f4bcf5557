// SPDX-License-Identifier: MIT
// Terminal output of the CLI: a progress bar on a TTY, tables.
#pragma once

#include <chrono>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "luxplan/core/progress.h"

namespace luxplan::cli {

/// Draws "stage [#####     ] 45 %" on stderr when it is a terminal; silent otherwise.
/// Thread-safe; redraws at most ten times a second.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled);
  ~ProgressBar();
  /// A Progress that reports to this bar.
  Progress& progress() { return m_progress; }
  /// Clears the bar's line.
  void finish();
  /// Prints `line` on stderr (terminal or not), above the bar, which is drawn again with the
  /// next report.
  void note(std::string_view line);

 private:
  void draw(std::string_view stage, double fraction);
  bool m_enabled;
  std::mutex m_mutex;
  std::chrono::steady_clock::time_point m_last{};
  std::string m_stage;
  bool m_drawn = false;
  Progress m_progress;
};

/// A plain text table with a header row; columns after the first are right-aligned.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : m_header(std::move(header)) {}
  void addRow(std::vector<std::string> row) { m_rows.push_back(std::move(row)); }
  std::string render() const;

 private:
  std::vector<std::string> m_header;
  std::vector<std::vector<std::string>> m_rows;
};

/// True when stderr is a terminal.
bool stderrIsTerminal();

}  // namespace luxplan::cli
