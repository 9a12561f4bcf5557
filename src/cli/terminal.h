// SPDX-License-Identifier: MIT
// Terminal output of the CLI: a progress bar on a TTY, tables.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "luxplan/core/progress.h"

namespace luxplan::cli {

/// Draws "stage [#####     ] 45 %" on stderr when it is a terminal; silent otherwise.
/// Thread-safe; redraws at most ten times a second.
/// Progress on stderr: a bar redrawn in place on a terminal; elsewhere (a log file, a CI job,
/// a pipe) one line when a stage starts and ends and one at least every 10 s in between, with
/// the share done, the time spent and an estimate of the time left.
class ProgressBar {
 public:
  /// `enabled` false prints nothing (--quiet).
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
  void log(std::string_view stage, double fraction);
  void logLine(double fraction);
  void heartbeat();
  bool m_enabled;
  bool m_terminal;
  std::mutex m_mutex;
  std::chrono::steady_clock::time_point m_last{};
  std::chrono::steady_clock::time_point m_stageStart{};
  std::string m_stage;
  double m_fraction = 0;
  bool m_drawn = false;
  bool m_stopping = false;
  std::condition_variable m_wake;
  std::thread m_heartbeat;  // off a terminal: a line every 10 s while a stage reports nothing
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
