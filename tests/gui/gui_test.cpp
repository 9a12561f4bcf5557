// SPDX-License-Identifier: MIT
// luxplan-gui driven as a user would: open, analyse, edit, undo, design and cancel, open IFC
// models, and the 3D view against a baseline image. Runs under xvfb-run (a GL context is needed;
// QT_QPA_PLATFORM=offscreen has none).
#include <QVTKOpenGLNativeWidget.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <QApplication>
#include <QImage>
#include <QSurfaceFormat>
#include <QTableWidget>
#include <QTimer>
#include <QUndoStack>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../shared_data.h"
#include "luminaires_panel.h"
#include "main_window.h"
#include "rooms_panel.h"
#include "scene_view.h"

namespace {

using luxplan::gui::LuminairesPanel;
using luxplan::gui::MainWindow;
using luxplan::gui::RoomsPanel;
using luxplan::gui::TaskOutcome;

const std::filesystem::path kApartment =
    std::filesystem::path(LUXPLAN_SOURCE_DIR) / "data/apartment/apartment.luxplan.json";

std::filesystem::path scratch() {
  const auto dir =
      std::filesystem::path(::testing::TempDir()) / ("luxplan-gui-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

int runCommand(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

double cell(const RoomsPanel* panel, int row, int column) {
  const QTableWidgetItem* item = panel->table()->item(row, column);
  EXPECT_NE(item, nullptr);
  if (!item) return -1;
  const QVariant v = item->data(Qt::UserRole);
  EXPECT_TRUE(v.isValid()) << "row " << row << " column " << column << ": "
                           << item->text().toStdString();
  return v.isValid() ? v.toDouble() : -1;
}

struct RoomNumbers {
  std::vector<double> em, emin, u0;
};

RoomNumbers panelNumbers(const RoomsPanel* panel) {
  RoomNumbers n;
  for (int row = 0; row < panel->table()->rowCount(); ++row) {
    n.em.push_back(cell(panel, row, RoomsPanel::kEm));
    n.emin.push_back(cell(panel, row, RoomsPanel::kEmin));
    n.u0.push_back(cell(panel, row, RoomsPanel::kU0));
  }
  return n;
}

std::unique_ptr<MainWindow> openWindow(const std::filesystem::path& file) {
  auto window = std::make_unique<MainWindow>();
  window->setInteractive(false);
  window->resize(1600, 1000);
  window->show();
  QApplication::processEvents();
  EXPECT_TRUE(window->openFile(QString::fromStdString(file.string())))
      << window->lastMessage().toStdString();
  return window;
}

// The rooms panel shows the numbers of `luxplan analyze --json` (same code, same defaults): equal
// to the last bit, since both run the same deterministic calculation.
TEST(Gui, RoomsPanelMatchesCliAnalyzeJson) {
  const auto json = scratch() / "apartment.json";
  const int code = runCommand(std::string(LUXPLAN_CLI_PATH) + " analyze " + kApartment.string() +
                              " -q --json " + json.string() + " > /dev/null 2>&1");
  ASSERT_TRUE(code == 0 || code == 3) << code;
  std::ifstream in(json);
  const nlohmann::json cli = nlohmann::json::parse(in);

  auto window = openWindow(kApartment);
  const TaskOutcome outcome = window->analyze();
  ASSERT_EQ(outcome.status, TaskOutcome::Status::Finished) << outcome.message.toStdString();
  std::printf("GUI analysis of the apartment: %.2f s (CLI total_seconds %.2f s)\n", outcome.seconds,
              cli["statistics"]["total_seconds"].get<double>());

  const RoomsPanel* panel = window->roomsPanel();
  ASSERT_EQ(panel->table()->rowCount(), static_cast<int>(cli["rooms"].size()));
  ASSERT_EQ(panel->table()->rowCount(), 9);
  for (int row = 0; row < panel->table()->rowCount(); ++row) {
    const nlohmann::json& room = cli["rooms"][static_cast<std::size_t>(row)];
    SCOPED_TRACE(room["name"].get<std::string>());
    EXPECT_TRUE(panel->table()
                    ->item(row, RoomsPanel::kName)
                    ->text()
                    .startsWith(QString::fromStdString(room["name"])));
    EXPECT_DOUBLE_EQ(cell(panel, row, RoomsPanel::kEm), room["Em_lx"].get<double>());
    EXPECT_DOUBLE_EQ(cell(panel, row, RoomsPanel::kEmin), room["Emin_lx"].get<double>());
    EXPECT_DOUBLE_EQ(cell(panel, row, RoomsPanel::kU0), room["U0"].get<double>());
    EXPECT_DOUBLE_EQ(cell(panel, row, RoomsPanel::kTargetEm), room["target_Em_lx"].get<double>());
    // What the user reads: the value rounded to whole lx.
    EXPECT_EQ(panel->table()->item(row, RoomsPanel::kEm)->text(),
              QString::number(room["Em_lx"].get<double>(), 'f', 0));
    EXPECT_EQ(panel->table()->item(row, RoomsPanel::kVerdict)->text(),
              room["pass"].get<bool>() ? "pass" : "FAIL");
    // UGR and Ra as the CLI judges them: the apartment's dwellings have no UGR_L and no Ra
    // requirement (guidance rows), so both columns say so.
    if (room.contains("UGR_limit"))
      EXPECT_DOUBLE_EQ(cell(panel, row, RoomsPanel::kUgr), room["UGR_max"].get<double>());
    else
      EXPECT_EQ(panel->table()->item(row, RoomsPanel::kUgr)->text(), QStringLiteral("–"));
    EXPECT_EQ(panel->table()->item(row, RoomsPanel::kRa)->text() == QStringLiteral("–"),
              room["Ra_verdict"] == "not required");
  }
}

// Moving the living-room pendant changes the living room's Em; undo brings back the position and
// the first analysis's numbers, redo the second's.
TEST(Gui, UndoRedoOfLuminaireMoveRestoresNumbers) {
  auto window = openWindow(kApartment);
  ASSERT_EQ(window->analyze().status, TaskOutcome::Status::Finished);
  const RoomNumbers before = panelNumbers(window->roomsPanel());
  const luxplan::Vec3 start = window->study()->scene().luminaires[0].position;
  ASSERT_EQ(window->study()->scene().luminaires[0].id, "L01-living-pendant");

  // As the Move button does: typed coordinates, 1.5 m along x within the living room.
  emit window->luminairesPanel()->moveRequested(0, start.x() + 1.5, start.y() + 0.5, start.z());
  QApplication::processEvents();
  EXPECT_EQ(window->undoStack()->count(), 1);
  EXPECT_EQ(window->roomsPanel()->table()->item(0, RoomsPanel::kEm)->text(), QStringLiteral("–"))
      << "the old numbers must not be shown for the moved layout";
  ASSERT_EQ(window->analyze().status, TaskOutcome::Status::Finished);
  const RoomNumbers moved = panelNumbers(window->roomsPanel());
  EXPECT_GT(std::abs(moved.em[0] - before.em[0]), 5.0) << "the living room's Em should change";

  window->undoStack()->undo();
  QApplication::processEvents();
  EXPECT_EQ(window->study()->scene().luminaires[0].position, start);
  const RoomNumbers undone = panelNumbers(window->roomsPanel());
  EXPECT_EQ(undone.em, before.em);
  EXPECT_EQ(undone.emin, before.emin);
  EXPECT_EQ(undone.u0, before.u0);
  EXPECT_EQ(window->luminairesPanel()->table()->item(0, LuminairesPanel::kX)->text(),
            QString::number(start.x(), 'f', 2));

  window->undoStack()->redo();
  QApplication::processEvents();
  EXPECT_DOUBLE_EQ(window->study()->scene().luminaires[0].position.x(), start.x() + 1.5);
  const RoomNumbers redone = panelNumbers(window->roomsPanel());
  EXPECT_EQ(redone.em, moved.em);
  EXPECT_EQ(redone.u0, moved.u0);
}

// A target typed into the rooms panel judges the room again at once (the light is unchanged);
// the CLI's analysis of the project saved from the window agrees, and undo restores the verdict.
TEST(Gui, EditedTargetIsJudgedAsTheCliJudgesTheSavedProject) {
  auto window = openWindow(kApartment);
  ASSERT_EQ(window->analyze().status, TaskOutcome::Status::Finished);
  QTableWidget* table = window->roomsPanel()->table();
  const int study = 5;
  ASSERT_TRUE(table->item(study, RoomsPanel::kName)->text().startsWith("Study"));
  ASSERT_EQ(table->item(study, RoomsPanel::kVerdict)->text(),
            "FAIL");  // 437 lx < 500 lx, U0 0.08 < 0.60
  const double em = cell(window->roomsPanel(), study, RoomsPanel::kEm);

  table->item(study, RoomsPanel::kTargetEm)->setText("400");
  QApplication::processEvents();
  table->item(study, RoomsPanel::kTargetU0)->setText("0.05");
  QApplication::processEvents();
  EXPECT_EQ(window->undoStack()->count(), 2);
  EXPECT_EQ(table->item(study, RoomsPanel::kVerdict)->text(), "pass");
  EXPECT_DOUBLE_EQ(cell(window->roomsPanel(), study, RoomsPanel::kTargetEm), 400.0);
  EXPECT_DOUBLE_EQ(cell(window->roomsPanel(), study, RoomsPanel::kEm), em);
  // Not a number: refused with a message naming the room, nothing changes.
  table->item(study, RoomsPanel::kTargetEm)->setText("lots");
  QApplication::processEvents();
  EXPECT_TRUE(window->lastMessage().contains("Study")) << window->lastMessage().toStdString();
  EXPECT_EQ(window->undoStack()->count(), 2);

  const auto saved = scratch() / "edited.luxplan.json";
  ASSERT_TRUE(window->saveAs(QString::fromStdString(saved.string())));
  const auto json = scratch() / "edited.json";
  const int code = runCommand(std::string(LUXPLAN_CLI_PATH) + " analyze " + saved.string() +
                              " -q --json " + json.string() + " > /dev/null 2>&1");
  ASSERT_TRUE(code == 0 || code == 3) << code;
  std::ifstream in(json);
  const nlohmann::json cli = nlohmann::json::parse(in);
  for (int row = 0; row < table->rowCount(); ++row) {
    const nlohmann::json& room = cli["rooms"][static_cast<std::size_t>(row)];
    SCOPED_TRACE(room["name"].get<std::string>());
    EXPECT_DOUBLE_EQ(cell(window->roomsPanel(), row, RoomsPanel::kEm), room["Em_lx"].get<double>());
    EXPECT_DOUBLE_EQ(cell(window->roomsPanel(), row, RoomsPanel::kU0), room["U0"].get<double>());
    EXPECT_DOUBLE_EQ(cell(window->roomsPanel(), row, RoomsPanel::kTargetEm),
                     room["target_Em_lx"].get<double>());
    EXPECT_EQ(table->item(row, RoomsPanel::kVerdict)->text(),
              room["pass"].get<bool>() ? "pass" : "FAIL");
  }

  window->undoStack()->undo();
  window->undoStack()->undo();
  QApplication::processEvents();
  EXPECT_EQ(table->item(study, RoomsPanel::kVerdict)->text(), "FAIL");
  EXPECT_DOUBLE_EQ(cell(window->roomsPanel(), study, RoomsPanel::kTargetEm), 500.0);
}

// Cancel in the progress dialog stops a design (operator not cached, so it is still computing)
// within a second.
TEST(Gui, CancelStopsDesignWithinOneSecond) {
  auto window = openWindow(kApartment);
  luxplan::study::DesignRequest request;  // --lights auto
  request.request.noCache = true;
  for (int delayMs : {1500, 4000}) {
    SCOPED_TRACE(delayMs);
    QMetaObject::Connection connection = QObject::connect(
        window->taskRunner(), &luxplan::gui::TaskRunner::started, window.get(), [&] {
          QTimer::singleShot(delayMs, window.get(), [&] { window->taskRunner()->cancel(); });
        });
    const TaskOutcome outcome = window->design(request);
    QObject::disconnect(connection);
    ASSERT_EQ(outcome.status, TaskOutcome::Status::Cancelled) << outcome.message.toStdString();
    std::printf("design cancelled after %.2f s (stage \"%s\"): stopped %.3f s after Cancel\n",
                outcome.seconds, outcome.stage.toStdString().c_str(), outcome.cancelLatency);
    EXPECT_GE(outcome.cancelLatency, 0.0);
    EXPECT_LT(outcome.cancelLatency, 1.0);
    EXPECT_EQ(window->study()->scene().luminaires.size(), 10u)
        << "a cancelled design changes nothing";
    EXPECT_EQ(window->undoStack()->count(), 0);
  }
}

// Every IFC model of the shared data opens; IfcOpenHouse has no IfcSpace, which the user is told.
TEST(Gui, OpensEveryIfcFile) {
  LUXPLAN_SKIP_WITHOUT_SHARED_DATA();
  const std::filesystem::path dir = std::filesystem::path(LUXPLAN_SHARED_DATA_DIR) / "ifc";
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  int opened = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".ifc") continue;
    SCOPED_TRACE(entry.path().filename().string());
    MainWindow window;
    window.setInteractive(false);
    window.resize(1600, 1000);
    window.show();
    ASSERT_TRUE(window.openFile(QString::fromStdString(entry.path().string())))
        << window.lastMessage().toStdString();
    QApplication::processEvents();
    EXPECT_GT(window.study()->scene().triangleCount(), 100u);
    EXPECT_GE(window.roomsPanel()->table()->rowCount(), 1);
    EXPECT_EQ(window.roomsPanel()->table()->rowCount(),
              static_cast<int>(window.study()->scene().rooms.size()));
    EXPECT_FALSE(window.sceneView()->storeys().isEmpty());
    EXPECT_FALSE(window.sceneView()->renderImage().isNull());
    if (entry.path().filename() == "IfcOpenHouse_IFC4.ifc") {
      EXPECT_EQ(window.study()->scene().rooms.size(), 1u);
      EXPECT_TRUE(window.lastMessage().contains("since the model has no rooms"))
          << window.lastMessage().toStdString();
    }
    ++opened;
  }
  EXPECT_EQ(opened, 3);
  // A broken file: a message naming the file, no crash, the window stays usable.
  const auto bad = scratch() / "broken.ifc";
  std::ofstream(bad) << "ISO-10303-21;\nHEADER;\nDATA;\n#1=IFCWALL(;\n";
  MainWindow window;
  window.setInteractive(false);
  EXPECT_FALSE(window.openFile(QString::fromStdString(bad.string())));
  EXPECT_TRUE(window.lastMessage().contains("broken.ifc")) << window.lastMessage().toStdString();
  EXPECT_EQ(window.study(), nullptr);
}

// The 3D view of the analysed apartment against tests/gui/baseline/apartment_view.png.
TEST(Gui, ApartmentViewMatchesBaseline) {
  auto study = luxplan::study::Study::open(kApartment);
  study->analyze(luxplan::Progress::none());
  luxplan::gui::SceneView view;
  view.resize(900, 600);
  view.show();
  view.setStudy(study.get());
  QApplication::processEvents();
  const QImage actual = view.renderImage().convertToFormat(QImage::Format_RGB32);
  ASSERT_EQ(actual.size(), QSize(900, 600));
  EXPECT_DOUBLE_EQ(view.colourScaleMaximum(), 2000.0);

  const std::filesystem::path baselineFile =
      std::filesystem::path(LUXPLAN_SOURCE_DIR) / "tests/gui/baseline/apartment_view.png";
  // Written on failure into the build tree (the test's working directory), kept for inspection.
  const std::filesystem::path actualFile =
      std::filesystem::current_path() / "apartment_view.actual.png";
  const QImage baseline =
      QImage(QString::fromStdString(baselineFile.string())).convertToFormat(QImage::Format_RGB32);
  if (baseline.isNull() || baseline.size() != actual.size()) {
    actual.save(QString::fromStdString(actualFile.string()));
    FAIL() << "no baseline of this size at " << baselineFile << "; the actual image is "
           << actualFile;
  }
  // Pixels whose largest channel differs by more than 40 of 255 (a different colour band of
  // the scale, or an edge moved) may make up 1 % of the image: llvmpipe under Xvfb renders the
  // same scene identically, but a change of font or Mesa version moves text and edges by a pixel.
  std::size_t differing = 0;
  for (int y = 0; y < actual.height(); ++y) {
    const auto* a = reinterpret_cast<const QRgb*>(actual.constScanLine(y));
    const auto* b = reinterpret_cast<const QRgb*>(baseline.constScanLine(y));
    for (int x = 0; x < actual.width(); ++x) {
      const int d =
          std::max({std::abs(qRed(a[x]) - qRed(b[x])), std::abs(qGreen(a[x]) - qGreen(b[x])),
                    std::abs(qBlue(a[x]) - qBlue(b[x]))});
      differing += d > 40 ? 1 : 0;
    }
  }
  const double fraction = static_cast<double>(differing) / (actual.width() * actual.height());
  std::printf("render test: %.3f %% of pixels differ from the baseline\n", 100 * fraction);
  if (fraction > 0.01) actual.save(QString::fromStdString(actualFile.string()));
  EXPECT_LE(fraction, 0.01) << "actual image written to " << actualFile;
  // The view is not blank: a fair share of it is false colour, not background.
  std::size_t coloured = 0;
  for (int y = 0; y < actual.height(); ++y)
    for (int x = 0; x < actual.width(); ++x) {
      const QColor c = QColor::fromRgb(actual.pixel(x, y));
      coloured += c.hsvSaturation() > 150 ? 1 : 0;
    }
  EXPECT_GT(coloured, static_cast<std::size_t>(actual.width() * actual.height() / 10));

  // Picking: a click on a luminaire's glyph selects it; a click on a room's work-plane grid
  // selects that room; a drag point on a luminaire's plane lands where the cursor is.
  int pickedLuminaire = -1, pickedRoom = -1;
  QObject::connect(&view, &luxplan::gui::SceneView::luminairePicked,
                   [&](int index) { pickedLuminaire = index; });
  QObject::connect(&view, &luxplan::gui::SceneView::roomPicked,
                   [&](int room) { pickedRoom = room; });
  const auto& luminaires = study->scene().luminaires;
  for (int j : {0, 2, 9}) {
    const QPoint at = view.displayPosition(luminaires[static_cast<std::size_t>(j)].position);
    EXPECT_EQ(view.luminaireAt(at.x(), at.y()), j);
    view.pickAt(at.x(), at.y());
    EXPECT_EQ(pickedLuminaire, j);
  }
  const auto analysis = study->analysis();
  ASSERT_NE(analysis, nullptr);
  for (int room : {0, 4}) {
    const auto& grid = analysis->grids[static_cast<std::size_t>(room)];
    // The grid point nearest the grid's middle: not hidden behind a wall from this camera.
    luxplan::Vec3 middle = luxplan::Vec3::Zero();
    for (const auto& p : grid.points) middle += p;
    middle /= static_cast<double>(grid.points.size());
    const auto nearest = std::min_element(
        grid.points.begin(), grid.points.end(),
        [&](const auto& a, const auto& b) { return (a - middle).norm() < (b - middle).norm(); });
    const QPoint at = view.displayPosition(*nearest);
    view.pickAt(at.x(), at.y());
    EXPECT_EQ(pickedRoom, room);
  }
  const luxplan::Vec3 target(4.0, 3.0, luminaires[0].position.z());
  const QPoint at = view.displayPosition(target);
  luxplan::Vec3 onPlane;
  ASSERT_TRUE(view.pointOnPlane(at.x(), at.y(), target.z(), onPlane));
  EXPECT_NEAR((onPlane - target).norm(), 0.0, 0.03);  // one pixel is about 2 cm here
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // Listing tests needs no display; everything else does.
  if (::testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("luxplan-tests"));
  QApplication::setApplicationName(QStringLiteral("luxplan-gui-tests"));
  const int result = RUN_ALL_TESTS();
  std::error_code ignored;
  std::filesystem::remove_all(scratch(), ignored);
  return result;
}
