// SPDX-License-Identifier: MIT
#include "terminal.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace luxplan::cli {

bool stderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(bool enabled)
    : m_enabled(enabled),
      m_progress([this](std::string_view stage, double fraction) { draw(stage, fraction); }) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::draw(std::string_view stage, double fraction) {
  if (!m_enabled) return;
  std::lock_guard lock(m_mutex);
  const auto now = std::chrono::steady_clock::now();
  if (stage == m_stage && fraction < 1 && now - m_last < std::chrono::milliseconds(100)) return;
  m_last = now;
  m_stage = stage;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth + 0.5);
  std::fprintf(stderr, "\r\033[K%-32s [%s%s] %3d %%", m_stage.c_str(), std::string(filled, '#').c_str(),
               std::string(kWidth - filled, ' ').c_str(), static_cast<int>(fraction * 100 + 0.5));
  std::fflush(stderr);
  m_drawn = true;
}

void ProgressBar::finish() {
  std::lock_guard lock(m_mutex);
  if (m_drawn) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    m_drawn = false;
  }
}

void ProgressBar::note(std::string_view line) {
  std::lock_guard lock(m_mutex);
  std::fprintf(stderr, "%s%.*s\n", m_drawn ? "\r\033[K" : "", static_cast<int>(line.size()), line.data());
  std::fflush(stderr);
  m_drawn = false;
  m_last = {};
}

std::string Table::render() const {
  std::vector<std::size_t> width(m_header.size(), 0);
  auto measure = [&](const std::vector<std::string>& row) {
    for (std::size_t i = 0; i < row.size() && i < width.size(); ++i) width[i] = std::max(width[i], row[i].size());
  };
  measure(m_header);
  for (const auto& row : m_rows) measure(row);
  auto line = [&](const std::vector<std::string>& row) {
    std::string out;
    for (std::size_t i = 0; i < width.size(); ++i) {
      const std::string cell = i < row.size() ? row[i] : "";
      out += i == 0 ? fmt::format("{:<{}}", cell, width[i]) : fmt::format("  {:>{}}", cell, width[i]);
    }
    return out + "\n";
  };
  std::string out = line(m_header);
  std::size_t total = 0;
  for (std::size_t w : width) total += w + 2;
  out += std::string(total - 2, '-') + "\n";
  for (const auto& row : m_rows) out += line(row);
  return out;
}

}  // namespace luxplan::cli
