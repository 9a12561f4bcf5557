// SPDX-License-Identifier: MIT
// Progress reporting and cancellation shared by the CLI (progress bar) and the GUI (dialog).
#pragma once

#include <atomic>
#include <exception>
#include <functional>
#include <string>
#include <string_view>

namespace luxplan {

/// Thrown by Progress::check() when the user cancelled a long-running call.
class Cancelled : public std::exception {
 public:
  const char* what() const noexcept override { return "cancelled by the user"; }
};

/// Stage name, fraction done in [0, 1] and a cancel flag, passed by reference to long calls.
/// report() may be called from worker threads; the sink is serialised by the caller's choice.
class Progress {
 public:
  using Sink = std::function<void(std::string_view stage, double fraction)>;

  Progress() = default;
  explicit Progress(Sink sink) : m_sink(std::move(sink)) {}

  /// Reports that `stage` is `fraction` done (0..1).
  void report(std::string_view stage, double fraction);
  /// Requests cancellation; safe from any thread.
  void cancel() { m_cancelled.store(true, std::memory_order_relaxed); }
  bool cancelled() const { return m_cancelled.load(std::memory_order_relaxed); }
  /// Throws Cancelled when cancellation was requested.
  void check() const {
    if (cancelled()) throw Cancelled();
  }

  /// A progress object that reports nowhere, for callers that need none.
  static Progress& none();

 private:
  Sink m_sink;
  std::atomic<bool> m_cancelled{false};
};

}  // namespace luxplan
