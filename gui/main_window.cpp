// SPDX-License-Identifier: MIT
#include "main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTableWidget>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>
#include <iostream>

#include "design_dialog.h"
#include "edit_commands.h"
#include "luminaires_panel.h"
#include "luxplan/core/error.h"
#include "luxplan/io/atomic_file.h"
#include "luxplan/io/ifc_writer.h"
#include "luxplan/io/project.h"
#include "luxplan/photometry/formats.h"
#include "luxplan/report/exports.h"
#include "luxplan/report/pdf_report.h"
#include "rooms_panel.h"
#include "scene_view.h"

namespace luxplan::gui {
namespace {

constexpr int kMaxRecent = 8;

QString seconds(double s) { return QString::number(s, 'f', s < 10 ? 2 : 1) + QStringLiteral(" s"); }

}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent),
      m_undo(new QUndoStack(this)),
      m_view(new SceneView(this)),
      m_rooms(new RoomsPanel(this)),
      m_luminaires(new LuminairesPanel(this)),
      m_runner(new TaskRunner(this)),
      m_storeyBox(new QComboBox(this)),
      m_timing(new QLabel(this)) {
  setWindowTitle(tr("luxplan"));
  setCentralWidget(m_view);
  auto* dock = new QDockWidget(tr("Rooms and luminaires"), this);
  dock->setObjectName(QStringLiteral("panels"));
  dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  auto* split = new QSplitter(Qt::Vertical, dock);
  split->addWidget(m_rooms);
  split->addWidget(m_luminaires);
  split->setStretchFactor(0, 1);
  split->setStretchFactor(1, 1);
  dock->setWidget(split);
  dock->setMinimumWidth(680);
  split->setSizes({330, 670});
  addDockWidget(Qt::RightDockWidgetArea, dock);
  statusBar()->addPermanentWidget(m_timing);
  createActions();

  connect(m_view, &SceneView::roomPicked, this, [this](int room) {
    m_rooms->selectRoom(room);
    m_view->setSelectedRoom(room);
  });
  connect(m_view, &SceneView::luminairePicked, this, [this](int index) {
    m_luminaires->selectLuminaire(index);
    m_view->setSelectedLuminaire(index);
  });
  connect(m_view, &SceneView::luminaireMoved, this, &MainWindow::moveLuminaire);
  connect(m_rooms, &RoomsPanel::roomSelected, m_view, &SceneView::setSelectedRoom);
  connect(m_rooms, &RoomsPanel::invalidInput, this,
          [this](const QString& text) { showMessage(tr("Target"), text, true); });
  // Pushed from the event loop: the edit arrives from inside the table's itemChanged, and the
  // command refills the table.
  connect(m_rooms, &RoomsPanel::targetEdited, this,
          [this](int room, std::optional<double> em, std::optional<double> u0) {
            QTimer::singleShot(0, this, [this, room, em, u0] {
              if (m_study && room < static_cast<int>(m_study->scene().rooms.size()))
                m_undo->push(new SetRoomTargetCommand(*m_study, static_cast<std::size_t>(room), em,
                                                      u0, [this] { studyChanged(); }));
            });
          });
  connect(m_luminaires, &LuminairesPanel::luminaireSelected, m_view,
          &SceneView::setSelectedLuminaire);
  connect(m_luminaires, &LuminairesPanel::moveRequested, this, &MainWindow::moveLuminaire);
  connect(m_luminaires, &LuminairesPanel::addRequested, this, &MainWindow::onAddLuminaire);
  connect(m_luminaires, &LuminairesPanel::deleteRequested, this,
          [this](int) { onDeleteLuminaire(); });
  connect(m_undo, &QUndoStack::cleanChanged, this, [this] { updateActions(); });
  updateActions();
  statusBar()->showMessage(tr("Open a building: File > Open (IFC, OBJ, floor plan or project)"));
}

MainWindow::~MainWindow() {
  // The undo stack is a child, destroyed after the study: it must not call back into this.
  disconnect(m_undo, nullptr, this, nullptr);
  m_undo->clear();
}

void MainWindow::createActions() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open = file->addAction(tr("&Open…"), this, &MainWindow::onOpen);
  open->setShortcut(QKeySequence::Open);
  m_recentMenu = file->addMenu(tr("Open &Recent"));
  updateRecentMenu();
  file->addSeparator();
  m_save = file->addAction(tr("&Save Project"), this, [this] { onSave(); });
  m_save->setShortcut(QKeySequence::Save);
  m_saveAs = file->addAction(tr("Save Project &As…"), this, [this] { onSaveAs(); });
  m_saveAs->setShortcut(QKeySequence::SaveAs);
  m_export = file->addAction(tr("&Export Report…"), this, &MainWindow::onExportReport);
  m_export->setShortcut(QKeySequence(tr("Ctrl+E")));
  m_exportIfc = file->addAction(tr("Export &IFC…"), this, &MainWindow::onExportIfc);
  m_exportIfc->setStatusTip(
      tr("Write the luminaires into a copy of the IFC model as light fixtures"));
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  QAction* undo = m_undo->createUndoAction(this, tr("&Undo"));
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = m_undo->createRedoAction(this, tr("&Redo"));
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  m_addLuminaire =
      edit->addAction(tr("&Add Luminaire from IES/LDT…"), this, &MainWindow::onAddLuminaire);
  m_addLuminaire->setShortcut(QKeySequence(tr("Ctrl+L")));
  m_deleteLuminaire =
      edit->addAction(tr("&Delete Luminaire"), this, &MainWindow::onDeleteLuminaire);
  m_deleteLuminaire->setShortcut(QKeySequence::Delete);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  m_storeyMenu = view->addMenu(tr("&Storey"));
  m_cutaway = view->addAction(tr("&Cut Away Ceilings"));
  m_cutaway->setCheckable(true);
  m_cutaway->setChecked(true);
  m_cutaway->setShortcut(QKeySequence(tr("Ctrl+K")));
  connect(m_cutaway, &QAction::toggled, m_view, &SceneView::setCutaway);
  m_falseColour = view->addAction(tr("&False Colour"));
  m_falseColour->setCheckable(true);
  m_falseColour->setChecked(true);
  m_falseColour->setShortcut(QKeySequence(tr("Ctrl+F")));
  connect(m_falseColour, &QAction::toggled, m_view, &SceneView::setFalseColour);
  m_isolux = view->addAction(tr("&Isolux Lines"));
  m_isolux->setCheckable(true);
  m_isolux->setShortcut(QKeySequence(tr("Ctrl+I")));
  connect(m_isolux, &QAction::toggled, m_view, &SceneView::setIsolux);
  m_resetCamera = view->addAction(tr("&Reset Camera"), m_view, &SceneView::resetCamera);
  m_resetCamera->setShortcut(QKeySequence(tr("Ctrl+0")));

  QMenu* analysis = menuBar()->addMenu(tr("&Analysis"));
  m_analyze = analysis->addAction(tr("&Analyze"), this, [this] { analyze(); });
  m_analyze->setShortcut(QKeySequence(tr("Ctrl+R")));
  m_interreflections = analysis->addAction(tr("&Interreflections (Radiosity)"));
  m_interreflections->setCheckable(true);
  m_interreflections->setChecked(true);
  m_interreflections->setToolTip(tr("Off: direct light only, as luxplan analyze --direct-only"));
  connect(m_interreflections, &QAction::toggled, this, [this](bool on) {
    if (!m_study) return;
    m_study->setInterreflections(on);
    studyChanged();
  });
  analysis->addSeparator();
  m_design = analysis->addAction(tr("&Design Layout…"), this, &MainWindow::onDesign);
  m_design->setShortcut(QKeySequence(tr("Ctrl+D")));

  QToolBar* bar = addToolBar(tr("Main"));
  bar->setObjectName(QStringLiteral("main"));
  bar->setToolButtonStyle(Qt::ToolButtonTextOnly);
  bar->addAction(open);
  bar->addAction(m_save);
  bar->addSeparator();
  bar->addAction(undo);
  bar->addAction(redo);
  bar->addSeparator();
  bar->addAction(m_analyze);
  bar->addAction(m_design);
  bar->addAction(m_export);
  bar->addSeparator();
  bar->addWidget(new QLabel(tr(" Storey "), this));
  m_storeyBox->setMinimumContentsLength(12);
  bar->addWidget(m_storeyBox);
  connect(m_storeyBox, qOverload<int>(&QComboBox::activated), this, &MainWindow::setStorey);
  bar->addAction(m_cutaway);
  bar->addAction(m_falseColour);
  bar->addAction(m_isolux);
  bar->addAction(m_resetCamera);
}

void MainWindow::showMessage(const QString& title, const QString& text, bool error) {
  m_lastMessage = text;
  statusBar()->showMessage(text.section('\n', 0, 0), 15000);
  if (!m_interactive) {
    std::cerr << (error ? "error: " : "warning: ") << text.toStdString() << "\n";
    return;
  }
  if (error)
    QMessageBox::critical(this, title, text);
  else
    QMessageBox::warning(this, title, text);
}

void MainWindow::setIsolux(bool on) { m_isolux->setChecked(on); }

bool MainWindow::openFile(const QString& file) {
  if (m_runner->busy()) return false;
  std::unique_ptr<study::Study> opened;
  try {
    opened = study::Study::open(file.toStdString());
  } catch (const std::exception& e) {
    showMessage(tr("Open"),
                tr("Could not open %1:\n%2").arg(file, QString::fromStdString(e.what())), true);
    return false;
  }
  m_undo->clear();
  m_study = std::move(opened);
  m_study->setInterreflections(m_interreflections->isChecked());
  m_view->setStudy(m_study.get());
  m_rooms->setStudy(m_study.get());
  m_luminaires->setStudy(m_study.get());
  m_storeyBox->clear();
  m_storeyMenu->clear();
  auto* group = new QActionGroup(m_storeyMenu);
  const QStringList storeys = m_view->storeys();
  for (int k = 0; k < storeys.size(); ++k) {
    const QString name = storeys[k].isEmpty() ? tr("(no storey)") : storeys[k];
    m_storeyBox->addItem(name);
    QAction* a = m_storeyMenu->addAction(name, this, [this, k] { setStorey(k); });
    a->setCheckable(true);
    a->setChecked(k == 0);
    group->addAction(a);
  }
  m_storeyBox->addItem(tr("All storeys"));
  QAction* all = m_storeyMenu->addAction(tr("All storeys"), this, [this] { setStorey(-1); });
  all->setCheckable(true);
  group->addAction(all);
  addRecentFile(file);
  m_timing->clear();
  studyChanged();
  if (!m_study->scene().luminaires.empty()) {
    m_luminaires->selectLuminaire(0);
    m_view->setSelectedLuminaire(0);
  }
  const std::vector<std::string>& warnings = m_study->diagnostics().warnings;
  if (!warnings.empty()) {
    QStringList lines;
    for (std::size_t k = 0; k < warnings.size() && k < 12; ++k)
      lines << QString::fromStdString(warnings[k]);
    if (warnings.size() > 12) lines << tr("… and %1 more").arg(warnings.size() - 12);
    showMessage(tr("Open"),
                tr("%1 opened with %2 warning(s):\n%3")
                    .arg(QFileInfo(file).fileName())
                    .arg(warnings.size())
                    .arg(lines.join('\n')),
                false);
  } else {
    statusBar()->showMessage(tr("%1: %2 rooms, %3 luminaires, %4 triangles")
                                 .arg(QFileInfo(file).fileName())
                                 .arg(m_study->scene().rooms.size())
                                 .arg(m_study->scene().luminaires.size())
                                 .arg(m_study->scene().triangleCount()));
  }
  return true;
}

void MainWindow::setStorey(int index) {
  m_view->setStorey(index);
  m_storeyBox->setCurrentIndex(index < 0 ? m_storeyBox->count() - 1 : index);
  const auto actions = m_storeyMenu->actions();
  const int item = index < 0 ? actions.size() - 1 : index;
  if (item >= 0 && item < actions.size()) actions[item]->setChecked(true);
}

void MainWindow::studyChanged() {
  m_view->refresh();
  m_rooms->refresh();
  m_luminaires->refresh();
  updateActions();
}

void MainWindow::updateActions() {
  const bool open = m_study != nullptr;
  for (QAction* a : {m_save, m_saveAs, m_analyze, m_design, m_addLuminaire, m_deleteLuminaire,
                     m_resetCamera, m_interreflections})
    a->setEnabled(open);
  m_export->setEnabled(open && m_study->analysis() != nullptr);
  m_exportIfc->setEnabled(open &&
                          io::inputKind(m_study->project().geometry) == io::InputKind::Ifc &&
                          !m_study->scene().luminaires.empty());
  if (open) {
    setWindowTitle(tr("%1[*] — luxplan").arg(QString::fromStdString(m_study->project().name)));
    setWindowModified(m_study->modified());
  }
}

TaskOutcome MainWindow::analyze() {
  if (!m_study) return TaskOutcome::failed(tr("No building is open."));
  study::Study& st = *m_study;
  if (st.scene().luminaires.empty()) {
    const TaskOutcome outcome = TaskOutcome::failed(
        tr("%1 has no luminaires: add one (Edit > Add Luminaire) or let Analysis > Design Layout "
           "place them.")
            .arg(QString::fromStdString(st.project().name)));
    showMessage(tr("Analyze"), outcome.message, true);
    return outcome;
  }
  const TaskOutcome outcome =
      m_runner->run(tr("Analyzing %1").arg(QString::fromStdString(st.project().name)),
                    [&st](Progress& progress) { st.analyze(progress); });
  if (outcome.status == TaskOutcome::Status::Finished) {
    const auto result = st.analysis();
    std::size_t passing = 0;
    for (const auto& r : result->rooms) passing += r.pass ? 1 : 0;
    m_timing->setText(tr("Analysis %1 (%2)")
                          .arg(seconds(outcome.seconds),
                               result->radiosity.patches > 0
                                   ? tr("radiosity, %1 patches").arg(result->radiosity.patches)
                                   : tr("direct light only")));
    statusBar()->showMessage(
        tr("%1 of %2 rooms meet their target").arg(passing).arg(result->rooms.size()));
  } else {
    reportUnfinished(outcome, tr("Analysis"));
  }
  studyChanged();
  return outcome;
}

TaskOutcome MainWindow::design(const study::DesignRequest& request) {
  if (!m_study) return TaskOutcome::failed(tr("No building is open."));
  study::Study& st = *m_study;
  std::shared_ptr<const study::DesignOutcome> designed;
  const TaskOutcome outcome =
      m_runner->run(tr("Designing a layout for %1").arg(QString::fromStdString(st.project().name)),
                    [&](Progress& progress) { designed = st.design(request, progress); });
  if (outcome.status == TaskOutcome::Status::Finished) {
    m_undo->push(new SetLayoutCommand(st, designed->layout,
                                      tr("Design (%1 lights)").arg(designed->layout.size()),
                                      [this] { studyChanged(); }));
    m_timing->setText(tr("Design %1 (operator %2, %3)")
                          .arg(seconds(outcome.seconds), seconds(designed->study.totalSeconds),
                               designed->study.cacheHit() ? tr("cached") : tr("computed")));
    statusBar()->showMessage(
        tr("Design: %1 lights, %2 W installed, %3 of %4 rooms meet their target")
            .arg(designed->layout.size())
            .arg(designed->installedW, 0, 'f', 0)
            .arg(designed->roomsPassing)
            .arg(designed->analysis.rooms.size()));
  } else {
    reportUnfinished(outcome, tr("Design"));
  }
  studyChanged();
  return outcome;
}

void MainWindow::reportUnfinished(const TaskOutcome& outcome, const QString& task) {
  if (outcome.status == TaskOutcome::Status::Cancelled)
    statusBar()->showMessage(
        tr("%1 cancelled after %2 (stopped %3 after Cancel)")
            .arg(task, seconds(outcome.seconds), seconds(outcome.cancelLatency)));
  else
    showMessage(task, outcome.message, true);
}

void MainWindow::onDesign() {
  if (!m_study) return;
  DesignDialog dialog(this);
  if (dialog.exec() != QDialog::Accepted) return;
  try {
    const study::DesignRequest request = dialog.request();
    if (request.request.photometry.empty() && m_study->scene().luminaires.empty()) {
      showMessage(
          tr("Design"),
          tr("%1 has no luminaire to place: choose an IES or LDT file under Luminaire in the "
             "design dialog.")
              .arg(QString::fromStdString(m_study->project().name)),
          true);
      return;
    }
    design(request);
  } catch (const std::exception& e) {
    showMessage(tr("Design"), QString::fromStdString(e.what()), true);
  }
}

void MainWindow::moveLuminaire(int index, double x, double y, double z) {
  if (!m_study || index < 0 || index >= static_cast<int>(m_study->scene().luminaires.size()))
    return;
  m_undo->push(new MoveLuminaireCommand(*m_study, static_cast<std::size_t>(index), Vec3(x, y, z),
                                        [this] { studyChanged(); }));
  m_luminaires->selectLuminaire(index);
}

void MainWindow::onAddLuminaire() {
  if (!m_study) return;
  const QString file = QFileDialog::getOpenFileName(
      this, tr("Add luminaire"), QString(), QString::fromStdString(photometry::fileDialogFilter()));
  if (file.isEmpty()) return;
  // At the ceiling of the selected room (the first room when none is), in its middle.
  const auto& rooms = m_study->scene().rooms;
  int room = m_rooms->table()->currentRow();
  if (room < 0 || room >= static_cast<int>(rooms.size())) room = 0;
  Vec3 position = Vec3::Zero();
  if (!rooms.empty()) {
    const Room& r = rooms[static_cast<std::size_t>(room)];
    Vec2 centre = Vec2::Zero();
    for (const Vec2& p : r.footprint) centre += p;
    if (!r.footprint.empty()) centre /= static_cast<double>(r.footprint.size());
    position = Vec3(centre.x(), centre.y(), r.floorZ + r.height - 0.03);
  }
  try {
    Luminaire l =
        study::Study::luminaireFromFile(file.toStdString(), position, m_study->freeLuminaireId());
    m_undo->push(new AddLuminaireCommand(*m_study, std::move(l), [this] { studyChanged(); }));
    m_luminaires->selectLuminaire(static_cast<int>(m_study->scene().luminaires.size()) - 1);
  } catch (const std::exception& e) {
    showMessage(tr("Add luminaire"),
                tr("Could not read %1:\n%2").arg(file, QString::fromStdString(e.what())), true);
  }
}

void MainWindow::onDeleteLuminaire() {
  const int index = m_luminaires->selectedLuminaire();
  if (!m_study || index < 0 || index >= static_cast<int>(m_study->scene().luminaires.size()))
    return;
  m_undo->push(new RemoveLuminaireCommand(*m_study, static_cast<std::size_t>(index),
                                          [this] { studyChanged(); }));
}

void MainWindow::onOpen() {
  if (!maybeSave()) return;
  const QString file = QFileDialog::getOpenFileName(
      this, tr("Open building"), QString(),
      tr("Buildings (*.ifc *.IFC *.obj *.plan.json *.luxplan.json);;All files (*)"));
  if (!file.isEmpty()) openFile(file);
}

bool MainWindow::saveAs(const QString& file) {
  if (!m_study) return false;
  QString target = file;
  if (!target.endsWith(QStringLiteral(".luxplan.json"))) target += QStringLiteral(".luxplan.json");
  try {
    m_study->save(target.toStdString());
  } catch (const std::exception& e) {
    showMessage(tr("Save"),
                tr("Could not save %1:\n%2").arg(target, QString::fromStdString(e.what())), true);
    return false;
  }
  addRecentFile(target);
  statusBar()->showMessage(tr("Saved %1").arg(target), 8000);
  updateActions();
  return true;
}

bool MainWindow::onSave() {
  if (!m_study) return false;
  if (m_study->projectFile().empty()) return onSaveAs();
  return saveAs(QString::fromStdString(m_study->projectFile().string()));
}

bool MainWindow::onSaveAs() {
  if (!m_study) return false;
  const QString file = QFileDialog::getSaveFileName(this, tr("Save project"), QString(),
                                                    tr("luxplan projects (*.luxplan.json)"));
  return !file.isEmpty() && saveAs(file);
}

void MainWindow::onExportReport() {
  if (!m_study || !m_study->analysis()) {
    showMessage(tr("Export report"), tr("Analyze the layout first (Analysis > Analyze)."), true);
    return;
  }
  const QString file = QFileDialog::getSaveFileName(
      this, tr("Export report"), QString(),
      tr("PDF report (*.pdf);;CSV, one row per room (*.csv);;JSON (*.json)"));
  if (file.isEmpty()) return;
  try {
    const report::Report report = m_study->report();
    std::string content;
    if (file.endsWith(QStringLiteral(".csv"), Qt::CaseInsensitive))
      content = report::roomsCsv(report);
    else if (file.endsWith(QStringLiteral(".json"), Qt::CaseInsensitive))
      content = report::reportJson(report).dump(2) + "\n";
    else
      content = report::renderPdf(report);
    io::writeFileAtomically(file.toStdString(), content);
    statusBar()->showMessage(tr("Report written to %1").arg(file), 8000);
  } catch (const std::exception& e) {
    showMessage(tr("Export report"), QString::fromStdString(e.what()), true);
  }
}

// The layout into a copy of the IFC model it was read from, as `luxplan export-ifc` writes it.
void MainWindow::onExportIfc() {
  if (!m_study || io::inputKind(m_study->project().geometry) != io::InputKind::Ifc) return;
  const QFileInfo model(QString::fromStdString(m_study->project().geometry.string()));
  const QString file = QFileDialog::getSaveFileName(
      this, tr("Export IFC"),
      model.dir().filePath(model.completeBaseName() + QStringLiteral(".lighting.ifc")),
      tr("IFC (*.ifc)"));
  if (file.isEmpty()) return;
  try {
    io::IfcExportSettings settings;
    settings.maintenanceFactor = m_study->project().settings.maintenanceFactor;
    io::AtomicOutputs outputs;
    const io::IfcExportResult r =
        io::exportIfc(m_study->project().geometry, m_study->scene(), m_study->scene().luminaires,
                      settings, file.toStdString(), outputs);
    outputs.commit();
    statusBar()->showMessage(
        tr("%1 light fixtures of %2 types written to %3 (%4), their photometry beside it")
            .arg(r.fixtures)
            .arg(r.types)
            .arg(file, QString::fromStdString(r.schema)),
        8000);
  } catch (const std::exception& e) {
    showMessage(tr("Export IFC"), QString::fromStdString(e.what()), true);
  }
}

bool MainWindow::maybeSave() {
  if (!m_study || !m_study->modified() || !m_interactive) return true;
  const auto answer = QMessageBox::question(
      this, tr("Unsaved changes"),
      tr("Save the changes to %1?").arg(QString::fromStdString(m_study->project().name)),
      QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
  if (answer == QMessageBox::Cancel) return false;
  return answer == QMessageBox::Discard || onSave();
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (m_runner->busy()) {
    m_runner->cancel();
    event->ignore();
    return;
  }
  if (maybeSave())
    event->accept();
  else
    event->ignore();
}

void MainWindow::addRecentFile(const QString& file) {
  QSettings settings;
  QStringList files = settings.value(QStringLiteral("recentFiles")).toStringList();
  const QString path = QFileInfo(file).absoluteFilePath();
  files.removeAll(path);
  files.prepend(path);
  while (files.size() > kMaxRecent) files.removeLast();
  settings.setValue(QStringLiteral("recentFiles"), files);
  updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
  m_recentMenu->clear();
  const QStringList files = QSettings().value(QStringLiteral("recentFiles")).toStringList();
  for (const QString& f : files)
    m_recentMenu
        ->addAction(QFileInfo(f).fileName(), this,
                    [this, f] {
                      if (maybeSave()) openFile(f);
                    })
        ->setToolTip(f);
  m_recentMenu->setEnabled(!files.isEmpty());
}

QImage MainWindow::screenshot() {
  QImage image = grab().toImage().convertToFormat(QImage::Format_RGB32);
  // The GL view as VTK rendered it, painted over its place in the window.
  const QImage view = m_view->renderImage();
  if (!view.isNull()) {
    QWidget* widget = m_view->renderWidget();
    const QPoint at = widget->mapTo(this, QPoint(0, 0));
    QPainter painter(&image);
    painter.drawImage(QRect(at, widget->size()), view);
  }
  return image;
}

}  // namespace luxplan::gui
