// SPDX-License-Identifier: MIT
#include "headless.h"

#include <QGuiApplication>
#include <cstdlib>
#include <mutex>

namespace luxplan::report::detail {

void ensureGuiApplication() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (QCoreApplication::instance()) return;
    ::setenv("QT_QPA_PLATFORM", "offscreen", 0);  // 0: a value the user set wins
    // QGuiApplication keeps references to argc and argv: both live as long as the process.
    static int argc = 1;
    static char name[] = "luxplan";
    static char* argv[] = {name, nullptr};
    // Never destroyed: tearing Qt down during static destruction is not safe.
    new QGuiApplication(argc, argv);
  });
}

}  // namespace luxplan::report::detail
