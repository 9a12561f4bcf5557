// SPDX-License-Identifier: MIT
// luxplan-gui [FILE] [--analyze] [--design K|auto] [--isolux] [--screenshot PNG]: the desktop app.
#include <QVTKOpenGLNativeWidget.h>

#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>
#include <iostream>

#include "luxplan/core/version.h"
#include "main_window.h"

namespace {

// Lets the window lay itself out and the GL view draw before it is grabbed.
void settle() {
  for (int k = 0; k < 10; ++k) QApplication::processEvents();
}

}  // namespace

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("luxplan"));
  QApplication::setApplicationName(QStringLiteral("luxplan-gui"));
  QApplication::setApplicationVersion(QString::fromLatin1(luxplan::version()));

  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("luxplan — lighting analysis and inverse lighting design"));
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument(
      QStringLiteral("file"),
      QStringLiteral("Model or project to open (.ifc, .obj, .plan.json, .luxplan.json)"),
      QStringLiteral("[FILE]"));
  const QCommandLineOption analyzeOption(QStringLiteral("analyze"),
                                         QStringLiteral("Analyse FILE after opening it"));
  const QCommandLineOption designOption(
      QStringLiteral("design"),
      QStringLiteral("Design a layout with K lights (or auto) after opening FILE"),
      QStringLiteral("K"));
  const QCommandLineOption screenshotOption(
      QStringLiteral("screenshot"),
      QStringLiteral("Save the main window to PNG (1600 x 1000) and exit"), QStringLiteral("PNG"));
  const QCommandLineOption isoluxOption(QStringLiteral("isolux"),
                                        QStringLiteral("Show isolux lines in the 3D view"));
  parser.addOption(isoluxOption);
  parser.addOption(analyzeOption);
  parser.addOption(designOption);
  parser.addOption(screenshotOption);
  parser.process(app);

  const QStringList files = parser.positionalArguments();
  const bool batch = parser.isSet(screenshotOption);
  if (files.size() > 1) {
    std::cerr << "luxplan-gui: give at most one FILE\n";
    return 2;
  }
  if ((parser.isSet(analyzeOption) || parser.isSet(designOption)) && files.isEmpty()) {
    std::cerr << "luxplan-gui: --analyze and --design need a FILE\n";
    return 2;
  }
  std::optional<int> lights;
  if (parser.isSet(designOption) && parser.value(designOption) != QStringLiteral("auto")) {
    bool ok = false;
    lights = parser.value(designOption).toInt(&ok);
    if (!ok || *lights < 1 || *lights > 1000) {
      std::cerr << "luxplan-gui: --design: \"" << parser.value(designOption).toStdString()
                << "\" is not a number of lights (1 to 1000) or auto\n";
      return 2;
    }
  }

  luxplan::gui::MainWindow window;
  window.setInteractive(!batch);
  window.resize(1600, 1000);
  window.show();
  if (parser.isSet(isoluxOption)) window.setIsolux(true);
  settle();
  if (!files.isEmpty() && !window.openFile(files.front())) {
    if (batch) return 2;
  } else if (!files.isEmpty()) {
    settle();
    if (parser.isSet(analyzeOption) &&
        window.analyze().status != luxplan::gui::TaskOutcome::Status::Finished && batch)
      return 1;
    if (parser.isSet(designOption)) {
      luxplan::study::DesignRequest request;
      request.lights = lights;
      if (window.design(request).status != luxplan::gui::TaskOutcome::Status::Finished && batch)
        return 1;
    }
  }
  if (batch) {
    settle();
    const QString png = parser.value(screenshotOption);
    if (!window.screenshot().save(png, "PNG")) {
      std::cerr << "luxplan-gui: cannot write " << png.toStdString() << "\n";
      return 1;
    }
    return 0;
  }
  return QApplication::exec();
}
