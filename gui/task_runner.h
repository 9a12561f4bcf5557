// SPDX-License-Identifier: MIT
// Runs a long study call (analysis, design) in a worker thread behind a modal progress dialog
// whose Cancel drives luxplan::Progress::cancel().
#pragma once

#include <QObject>
#include <QString>
#include <functional>

#include "luxplan/core/progress.h"

class QWidget;

namespace luxplan::gui {

/// How a task ended.
struct TaskOutcome {
  enum class Status { Finished, Cancelled, Failed } status = Status::Finished;
  QString message;            ///< the error, when Failed
  double seconds = 0;         ///< wall time of the task, s
  double cancelLatency = -1;  ///< s from Cancel to the worker's return (−1: not cancelled)
  QString stage;              ///< the stage last reported (where a cancel stopped it)

  /// A task that did not run, with its reason.
  static TaskOutcome failed(QString reason) {
    TaskOutcome outcome;
    outcome.status = Status::Failed;
    outcome.message = std::move(reason);
    return outcome;
  }
};

class TaskRunner : public QObject {
  Q_OBJECT
 public:
  explicit TaskRunner(QWidget* parent);

  /// Runs `work` in a worker thread and returns when it is done, keeping the event loop running
  /// meanwhile; `title` heads the progress dialog. Exceptions from `work` become Failed.
  TaskOutcome run(const QString& title, const std::function<void(Progress&)>& work);
  /// True while a task runs.
  bool busy() const { return m_busy; }
  /// Requests cancellation of the running task, as the dialog's Cancel button does.
  void cancel();

 signals:
  /// Emitted once the progress dialog of a task is shown (tests cancel from here).
  void started();

 private:
  QWidget* m_parent;
  bool m_busy = false;
  Progress* m_progress = nullptr;
  std::function<void()> m_cancel;
};

}  // namespace luxplan::gui
