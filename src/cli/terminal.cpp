// SPDX-License-Identifier: MIT
#include "terminal.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace luxplan::cli {

bool stderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(bool enabled)
    : m_enabled(enabled),
      m_terminal(stderrIsTerminal()),
      m_progress([this](std::string_view stage, double fraction) { draw(stage, fraction); }) {
  if (m_enabled && !m_terminal) m_heartbeat = std::thread([this] { heartbeat(); });
}

ProgressBar::~ProgressBar() {
  finish();
  if (m_heartbeat.joinable()) {
    {
      std::lock_guard lock(m_mutex);
      m_stopping = true;
    }
    m_wake.notify_all();
    m_heartbeat.join();
  }
}

namespace {
std::string durationText(double seconds) {
  const auto whole = static_cast<long long>(std::llround(std::max(0.0, seconds)));
  if (whole < 60) return fmt::format("{} s", whole);
  return fmt::format("{} min {:02} s", whole / 60, whole % 60);
}
}  // namespace

void ProgressBar::log(std::string_view stage, double fraction) {
  constexpr auto kInterval = std::chrono::seconds(10);
  const auto now = std::chrono::steady_clock::now();
  const auto seconds = [](auto d) { return std::chrono::duration<double>(d).count(); };
  if (stage != m_stage) {
    if (!m_stage.empty())
      std::fprintf(stderr, "%s: done in %s\n", m_stage.c_str(),
                   durationText(seconds(now - m_stageStart)).c_str());
    m_stage = stage;
    m_fraction = fraction;
    m_stageStart = m_last = now;
    std::fprintf(stderr, "%s: started\n", m_stage.c_str());
    std::fflush(stderr);
    return;
  }
  m_fraction = fraction;
  if (now - m_last < kInterval) return;
  logLine(fraction);
}

void ProgressBar::logLine(double fraction) {
  const auto now = std::chrono::steady_clock::now();
  m_last = now;
  const double elapsed = std::chrono::duration<double>(now - m_stageStart).count();
  const double f = std::clamp(fraction, 0.0, 1.0);
  const std::string left =
      f > 0.01 ? fmt::format(", about {} left", durationText(elapsed * (1 - f) / f)) : "";
  std::fprintf(stderr, "%s: %.0f %% after %s%s\n", m_stage.c_str(), 100 * f,
               durationText(elapsed).c_str(), left.c_str());
  std::fflush(stderr);
}

void ProgressBar::heartbeat() {
  std::unique_lock lock(m_mutex);
  while (!m_stopping) {
    m_wake.wait_for(lock, std::chrono::seconds(1));
    if (!m_stopping && !m_stage.empty() &&
        std::chrono::steady_clock::now() - m_last >= std::chrono::seconds(10))
      logLine(m_fraction);
  }
}

void ProgressBar::draw(std::string_view stage, double fraction) {
  if (!m_enabled) return;
  std::lock_guard lock(m_mutex);
  if (!m_terminal) {
    log(stage, fraction);
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  if (stage == m_stage && fraction < 1 && now - m_last < std::chrono::milliseconds(100)) return;
  m_last = now;
  m_stage = stage;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth + 0.5);
  std::fprintf(stderr, "\r\033[K%-32s [%s%s] %3d %%", m_stage.c_str(),
               std::string(filled, '#').c_str(), std::string(kWidth - filled, ' ').c_str(),
               static_cast<int>(fraction * 100 + 0.5));
  std::fflush(stderr);
  m_drawn = true;
}

void ProgressBar::finish() {
  std::lock_guard lock(m_mutex);
  if (!m_terminal) {
    if (m_enabled && !m_stage.empty())
      std::fprintf(stderr, "%s: done in %s\n", m_stage.c_str(),
                   durationText(std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                              m_stageStart)
                                    .count())
                       .c_str());
    m_stage.clear();
    return;
  }
  if (m_drawn) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    m_drawn = false;
  }
}

void ProgressBar::note(std::string_view line) {
  std::lock_guard lock(m_mutex);
  std::fprintf(stderr, "%s%.*s\n", m_drawn ? "\r\033[K" : "", static_cast<int>(line.size()),
               line.data());
  std::fflush(stderr);
  m_drawn = false;
  if (m_terminal)
    m_last = {};
  else
    m_last = std::chrono::steady_clock::now();  // a note is a sign of life too
}

std::string Table::render() const {
  std::vector<std::size_t> width(m_header.size(), 0);
  auto measure = [&](const std::vector<std::string>& row) {
    for (std::size_t i = 0; i < row.size() && i < width.size(); ++i)
      width[i] = std::max(width[i], row[i].size());
  };
  measure(m_header);
  for (const auto& row : m_rows) measure(row);
  auto line = [&](const std::vector<std::string>& row) {
    std::string out;
    for (std::size_t i = 0; i < width.size(); ++i) {
      const std::string cell = i < row.size() ? row[i] : "";
      out +=
          i == 0 ? fmt::format("{:<{}}", cell, width[i]) : fmt::format("  {:>{}}", cell, width[i]);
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
