// SPDX-License-Identifier: MIT
#include "headless.h"

#include <QGuiApplication>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace luxplan::report::detail {
namespace {

QtMessageHandler g_previous = nullptr;

// Qt warns on stderr that XDG_RUNTIME_DIR is unset, which it never is for a desktop session and
// always is for a CI job; the offscreen platform does not use it. Everything else passes on.
void quietHandler(QtMsgType type, const QMessageLogContext& context, const QString& message) {
  if (message.startsWith(QStringLiteral("QStandardPaths: XDG_RUNTIME_DIR not set"))) return;
  if (g_previous)
    g_previous(type, context, message);
  else
    std::fprintf(stderr, "%s\n", qPrintable(message));
}

}  // namespace

void ensureGuiApplication() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (QCoreApplication::instance()) return;
    ::setenv("QT_QPA_PLATFORM", "offscreen", 0);  // 0: a value the user set wins
    g_previous = qInstallMessageHandler(quietHandler);
    // QGuiApplication keeps references to argc and argv: both live as long as the process.
    static int argc = 1;
    static char name[] = "luxplan";
    static char* argv[] = {name, nullptr};
    // Never destroyed: tearing Qt down during static destruction is not safe.
    new QGuiApplication(argc, argv);
  });
}

}  // namespace luxplan::report::detail
