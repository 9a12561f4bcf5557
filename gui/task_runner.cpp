// SPDX-License-Identifier: MIT
#include "task_runner.h"

#include <QEventLoop>
#include <QFutureWatcher>
#include <QProgressDialog>
#include <QTimer>
#include <QtConcurrent/QtConcurrent>
#include <chrono>
#include <mutex>
#include <string>

#include "luxplan/core/error.h"

namespace luxplan::gui {
namespace {

using Clock = std::chrono::steady_clock;

// What the worker last reported; read by the dialog's timer on the GUI thread.
struct Reported {
  std::mutex mutex;
  std::string stage;
  double fraction = 0;
};

}  // namespace

TaskRunner::TaskRunner(QWidget* parent) : QObject(parent), m_parent(parent) {}

void TaskRunner::cancel() {
  if (m_cancel) m_cancel();
}

TaskOutcome TaskRunner::run(const QString& title, const std::function<void(Progress&)>& work) {
  if (m_busy) return TaskOutcome::failed(tr("Another calculation is running."));
  TaskOutcome outcome;
  m_busy = true;
  auto reported = std::make_shared<Reported>();
  Progress progress([reported](std::string_view stage, double fraction) {
    std::lock_guard lock(reported->mutex);
    reported->stage = stage;
    reported->fraction = fraction;
  });

  QProgressDialog dialog(title, tr("Cancel"), 0, 1000, m_parent);
  dialog.setWindowTitle(title);
  dialog.setWindowModality(Qt::WindowModal);
  dialog.setMinimumDuration(0);
  dialog.setAutoClose(false);
  dialog.setAutoReset(false);
  dialog.setMinimumWidth(420);

  Clock::time_point cancelledAt{};
  bool cancelRequested = false;
  m_cancel = [&] {
    if (cancelRequested) return;
    cancelRequested = true;
    cancelledAt = Clock::now();
    progress.cancel();
    dialog.setLabelText(tr("Cancelling…"));
  };
  connect(&dialog, &QProgressDialog::canceled, this, [this] { cancel(); });

  const auto start = Clock::now();
  QString error;
  bool cancelled = false;
  Clock::time_point returnedAt{};
  QFutureWatcher<void> watcher;
  QEventLoop loop;
  connect(&watcher, &QFutureWatcher<void>::finished, &loop, &QEventLoop::quit);
  watcher.setFuture(QtConcurrent::run([&] {
    try {
      work(progress);
    } catch (const Cancelled&) {
      cancelled = true;
    } catch (const luxplan::Error& e) {
      error = QString::fromStdString(e.what());
    } catch (const std::exception& e) {
      error = tr("Internal error: %1").arg(QString::fromStdString(e.what()));
    }
    returnedAt = Clock::now();
  }));

  QTimer timer;
  connect(&timer, &QTimer::timeout, &dialog, [&] {
    std::string stage;
    double fraction = 0;
    {
      std::lock_guard lock(reported->mutex);
      stage = reported->stage;
      fraction = reported->fraction;
    }
    if (!cancelRequested && !stage.empty())
      dialog.setLabelText(QStringLiteral("%1\n%2").arg(title, QString::fromStdString(stage)));
    dialog.setValue(static_cast<int>(fraction * 1000));
  });
  timer.start(100);
  dialog.show();
  QTimer::singleShot(0, this, [this] { emit started(); });
  if (!watcher.isFinished()) loop.exec();
  watcher.waitForFinished();
  timer.stop();
  dialog.hide();
  m_cancel = nullptr;
  m_busy = false;

  outcome.seconds = std::chrono::duration<double>(returnedAt - start).count();
  {
    std::lock_guard lock(reported->mutex);
    outcome.stage = QString::fromStdString(reported->stage);
  }
  if (cancelRequested)
    outcome.cancelLatency = std::chrono::duration<double>(returnedAt - cancelledAt).count();
  if (cancelled)
    outcome.status = TaskOutcome::Status::Cancelled;
  else if (!error.isEmpty()) {
    outcome.status = TaskOutcome::Status::Failed;
    outcome.message = error;
  }
  return outcome;
}

}  // namespace luxplan::gui
