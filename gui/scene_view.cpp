// SPDX-License-Identifier: MIT
#include "scene_view.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkAppendPolyData.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkContourFilter.h>
#include <vtkCoordinate.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkIntArray.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkLineSource.h>
#include <vtkLookupTable.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>

#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <map>

#include "colour_scale.h"

namespace luxplan::gui {
namespace {

// Left click picks, a left drag that starts on a luminaire moves it on its horizontal plane,
// any other drag turns the camera (VTK's trackball).
class ViewInteractorStyle : public vtkInteractorStyleTrackballCamera {
 public:
  static ViewInteractorStyle* New();
  vtkTypeMacro(ViewInteractorStyle, vtkInteractorStyleTrackballCamera)

      SceneView* view = nullptr;

  void OnLeftButtonDown() override {
    const int* p = GetInteractor()->GetEventPosition();
    m_press[0] = p[0];
    m_press[1] = p[1];
    m_moved = false;
    m_drag = view ? view->luminaireAt(p[0], p[1]) : -1;
    if (m_drag >= 0) {
      m_position = view->luminairePosition(m_drag);
      return;
    }
    Superclass::OnLeftButtonDown();
  }
  void OnMouseMove() override {
    const int* p = GetInteractor()->GetEventPosition();
    if (std::abs(p[0] - m_press[0]) + std::abs(p[1] - m_press[1]) > 3) m_moved = true;
    if (m_drag >= 0) {
      Vec3 q;
      if (m_moved && view->pointOnPlane(p[0], p[1], m_position.z(), q)) {
        m_position = q;
        view->previewLuminaire(m_drag, q);
      }
      return;
    }
    Superclass::OnMouseMove();
  }
  void OnLeftButtonUp() override {
    if (m_drag >= 0) {
      const int index = std::exchange(m_drag, -1);
      if (m_moved)
        view->finishDrag(index, m_position);
      else
        view->pickAt(m_press[0], m_press[1]);
      return;
    }
    Superclass::OnLeftButtonUp();
    if (!m_moved && view) view->pickAt(m_press[0], m_press[1]);
  }

 private:
  int m_press[2] = {0, 0};
  bool m_moved = false;
  int m_drag = -1;
  Vec3 m_position = Vec3::Zero();
};
vtkStandardNewMacro(ViewInteractorStyle)

    std::array<unsigned char, 3> roleColour(SurfaceRole role) {
  switch (role) {
    case SurfaceRole::Floor:
      return {205, 195, 180};
    case SurfaceRole::Wall:
      return {226, 226, 222};
    case SurfaceRole::Ceiling:
      return {240, 240, 240};
    case SurfaceRole::Furniture:
      return {170, 140, 110};
    case SurfaceRole::Door:
      return {150, 112, 75};
    case SurfaceRole::Glazing:
      return {160, 195, 225};
    case SurfaceRole::Other:
      return {195, 195, 195};
  }
  return {195, 195, 195};
}

vtkSmartPointer<vtkActor> makeActor() {
  auto actor = vtkSmartPointer<vtkActor>::New();
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(vtkSmartPointer<vtkPolyData>::New());
  actor->SetMapper(mapper);
  return actor;
}

vtkPolyData* polyOf(vtkActor* actor) {
  return vtkPolyData::SafeDownCast(actor->GetMapper()->GetInput());
}

// A planar quad centred at `c` with half-sides `u` and `v`.
void addQuad(vtkPoints* points, vtkCellArray* cells, const Vec3& c, const Vec3& u, const Vec3& v) {
  const vtkIdType first = points->GetNumberOfPoints();
  const Vec3 corners[4] = {c - u - v, c + u - v, c + u + v, c - u + v};
  for (const Vec3& p : corners) points->InsertNextPoint(p.x(), p.y(), p.z());
  const vtkIdType ids[4] = {first, first + 1, first + 2, first + 3};
  cells->InsertNextCell(4, ids);
}

}  // namespace

SceneView::SceneView(QWidget* parent)
    : QWidget(parent), m_widget(new QVTKOpenGLNativeWidget(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(m_widget);
  m_window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  m_widget->setRenderWindow(m_window);
  m_renderer = vtkSmartPointer<vtkRenderer>::New();
  m_renderer->SetBackground(0.93, 0.94, 0.96);
  m_renderer->SetBackground2(0.78, 0.81, 0.86);
  m_renderer->GradientBackgroundOn();
  m_window->AddRenderer(m_renderer);
  auto style = vtkSmartPointer<ViewInteractorStyle>::New();
  style->view = this;
  m_window->GetInteractor()->SetInteractorStyle(style);

  m_building = makeActor();
  m_walls = makeActor();
  m_grids = makeActor();
  m_luminaires = makeActor();
  m_outline = makeActor();
  m_isolux = makeActor();
  m_isolux->GetProperty()->SetColor(0.05, 0.05, 0.05);
  m_isolux->GetProperty()->SetLineWidth(2);
  m_isolux->GetProperty()->LightingOff();
  m_isolux->GetMapper()->ScalarVisibilityOff();
  m_outline->GetProperty()->SetColor(0.1, 0.1, 0.1);
  m_outline->GetProperty()->SetLineWidth(4);
  m_outline->GetProperty()->LightingOff();
  for (vtkActor* a : {m_building.Get(), m_walls.Get(), m_grids.Get(), m_luminaires.Get(),
                      m_outline.Get(), m_isolux.Get()})
    m_renderer->AddActor(a);
  // Coloured patches lie on the walls: pull them towards the camera a little.
  for (vtkActor* a : {m_walls.Get(), m_grids.Get()}) {
    a->GetProperty()->LightingOff();
    vtkPolyDataMapper::SafeDownCast(a->GetMapper())
        ->SetRelativeCoincidentTopologyPolygonOffsetParameters(-1, -4);
  }

  m_lut = vtkSmartPointer<vtkLookupTable>::New();
  fillLookupTable(m_lut);
  m_scalarBar = vtkSmartPointer<vtkScalarBarActor>::New();
  m_scalarBar->SetLookupTable(m_lut);
  m_scalarBar->SetTitle("lx");
  m_scalarBar->SetNumberOfLabels(6);
  m_scalarBar->SetLabelFormat("%.0f");
  m_scalarBar->UnconstrainedFontSizeOn();
  m_scalarBar->SetBarRatio(0.3);
  m_scalarBar->SetTitleRatio(0.6);
  m_scalarBar->SetPosition(0.885, 0.05);
  m_scalarBar->SetPosition2(0.105, 0.66);
  m_scalarBar->DrawBackgroundOn();
  m_scalarBar->GetBackgroundProperty()->SetColor(1, 1, 1);
  m_scalarBar->GetBackgroundProperty()->SetOpacity(0.85);
  m_scalarBar->SetTextPad(4);
  for (vtkTextProperty* t :
       {m_scalarBar->GetTitleTextProperty(), m_scalarBar->GetLabelTextProperty(),
        m_scalarBar->GetAnnotationTextProperty()}) {
    t->SetColor(0.1, 0.1, 0.1);
    t->SetFontSize(16);
    t->ShadowOff();
    t->ItalicOff();
    t->BoldOff();
  }
  m_scalarBar->GetTitleTextProperty()->SetFontSize(20);
  m_scalarBar->GetTitleTextProperty()->BoldOn();
  m_renderer->AddActor2D(m_scalarBar);
  // The caption, top left, at a fixed size in pixels.
  m_caption = vtkSmartPointer<vtkTextActor>::New();
  m_caption->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  m_caption->SetPosition(0.012, 0.985);
  vtkTextProperty* text = m_caption->GetTextProperty();
  text->SetFontSize(18);
  text->SetColor(0.1, 0.1, 0.1);
  text->ShadowOff();
  text->SetJustificationToLeft();
  text->SetVerticalJustificationToTop();
  text->SetLineSpacing(1.15);
  m_renderer->AddActor2D(m_caption);
}

SceneView::~SceneView() = default;

QWidget* SceneView::renderWidget() const { return m_widget; }

void SceneView::setStudy(const study::Study* study) {
  m_study = study;
  m_storeys.clear();
  m_storey = 0;
  m_selectedLuminaire = m_selectedRoom = -1;
  m_cameraSet = false;
  if (study) {
    std::map<std::string, double> lowest;
    for (const Room& r : study->scene().rooms) {
      auto [it, added] = lowest.try_emplace(r.storey, r.floorZ);
      if (!added) it->second = std::min(it->second, r.floorZ);
    }
    std::vector<std::pair<double, std::string>> order;
    for (const auto& [name, z] : lowest) order.emplace_back(z, name);
    std::sort(order.begin(), order.end());
    for (const auto& [z, name] : order) m_storeys << QString::fromStdString(name);
  }
  refresh();
}

bool SceneView::onStorey(int room) const {
  if (!m_study || room < 0) return false;
  if (m_storey < 0 || m_storey >= m_storeys.size()) return true;
  return QString::fromStdString(m_study->scene().rooms[static_cast<std::size_t>(room)].storey) ==
         m_storeys[m_storey];
}

void SceneView::setStorey(int index) {
  m_storey = index;
  m_cameraSet = false;
  refresh();
}

void SceneView::setCutaway(bool on) {
  m_cutaway = on;
  refresh();
}

void SceneView::setFalseColour(bool on) {
  m_falseColour = on;
  refresh();
}

void SceneView::setIsolux(bool on) {
  m_isoluxLines = on;
  refresh();
}

void SceneView::setSelectedLuminaire(int index) {
  if (index == m_selectedLuminaire) return;
  m_selectedLuminaire = index;
  buildLuminaires();
  render();
}

void SceneView::setSelectedRoom(int index) {
  if (index == m_selectedRoom) return;
  m_selectedRoom = index;
  buildIlluminance();
  render();
}

void SceneView::refresh() {
  buildBuilding();
  buildIlluminance();
  buildLuminaires();
  if (!m_cameraSet && m_study) resetCamera();
  render();
}

void SceneView::buildBuilding() {
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  auto colours = vtkSmartPointer<vtkUnsignedCharArray>::New();
  colours->SetNumberOfComponents(3);
  colours->SetName("colour");
  auto rooms = vtkSmartPointer<vtkIntArray>::New();
  rooms->SetName("room");
  if (m_study) {
    const Scene& scene = m_study->scene();
    // The storey's height range: faces without a room are shown when they lie within it.
    double bottom = 1e300, top = -1e300;
    for (std::size_t r = 0; r < scene.rooms.size(); ++r)
      if (onStorey(static_cast<int>(r))) {
        bottom = std::min(bottom, scene.rooms[r].floorZ);
        top = std::max(top, scene.rooms[r].floorZ + scene.rooms[r].height);
      }
    for (const Vec3& v : scene.vertices()) points->InsertNextPoint(v.x(), v.y(), v.z());
    for (std::size_t t = 0; t < scene.triangleCount(); ++t) {
      const auto& tri = scene.triangles()[t];
      const Vec3 c =
          (scene.vertices()[tri[0]] + scene.vertices()[tri[1]] + scene.vertices()[tri[2]]) / 3;
      const int room = scene.faceRooms()[t];
      const SurfaceRole role = scene.faceRoles()[t];
      const bool inRange = c.z() >= bottom - 0.3 && c.z() <= top + 0.3;
      if (room >= 0 ? !onStorey(room) : !inRange) continue;
      if (m_cutaway) {
        if (role == SurfaceRole::Ceiling) continue;
        // Slabs and roofs above the rooms hide them from above.
        if (std::abs(scene.faceNormal(t).z()) > 0.7 && c.z() > top - 0.05) continue;
      }
      const vtkIdType ids[3] = {tri[0], tri[1], tri[2]};
      cells->InsertNextCell(3, ids);
      const auto rgb = roleColour(role);
      colours->InsertNextTypedTuple(rgb.data());
      rooms->InsertNextValue(room);
    }
  }
  poly->SetPoints(points);
  poly->SetPolys(cells);
  poly->GetCellData()->SetScalars(colours);
  poly->GetCellData()->AddArray(rooms);
  auto* mapper = vtkPolyDataMapper::SafeDownCast(m_building->GetMapper());
  mapper->SetInputData(poly);
  mapper->SetScalarModeToUseCellData();
  mapper->SetColorModeToDirectScalars();
  m_building->GetProperty()->SetAmbient(0.35);
  m_building->GetProperty()->SetDiffuse(0.7);
  m_building->GetProperty()->BackfaceCullingOff();
}

void SceneView::buildIlluminance() {
  const std::shared_ptr<const study::AnalysisResult> analysis =
      m_study ? m_study->analysis() : nullptr;
  const bool show = analysis && m_falseColour;
  // The scale: the same for walls and work planes, its top a round number near the brightest 2 %.
  m_scaleMax = 0;
  if (analysis) {
    std::vector<double> all;
    for (std::size_t r = 0; r < analysis->rooms.size(); ++r)
      if (onStorey(analysis->rooms[r].room))
        all.insert(all.end(), analysis->gridIlluminance[r].begin(),
                   analysis->gridIlluminance[r].end());
    m_scaleMax = niceScaleMaximum(all);
  }
  // A logarithmic scale over two decades: walls at tens of lx and desks at hundreds both read.
  const double top = m_scaleMax > 0 ? m_scaleMax : 1;
  const double lowest = top / 100;
  auto grids = vtkSmartPointer<vtkPolyData>::New();
  auto walls = vtkSmartPointer<vtkPolyData>::New();
  auto outline = vtkSmartPointer<vtkPolyData>::New();
  {
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    auto values = vtkSmartPointer<vtkDoubleArray>::New();
    values->SetName("illuminance_lx");
    auto rooms = vtkSmartPointer<vtkIntArray>::New();
    rooms->SetName("room");
    auto wallPoints = vtkSmartPointer<vtkPoints>::New();
    auto wallCells = vtkSmartPointer<vtkCellArray>::New();
    auto wallValues = vtkSmartPointer<vtkDoubleArray>::New();
    wallValues->SetName("illuminance_lx");
    if (show) {
      for (std::size_t r = 0; r < analysis->grids.size(); ++r) {
        const compliance::CalcGrid& g = analysis->grids[r];
        if (!onStorey(g.room)) continue;
        const Vec3 u = 0.5 * g.spacingU * Vec3(g.axisU.x(), g.axisU.y(), 0);
        const Vec3 v = 0.5 * g.spacingV * Vec3(g.axisV.x(), g.axisV.y(), 0);
        for (std::size_t k = 0; k < g.points.size(); ++k) {
          addQuad(points, cells, g.points[k], u, v);
          values->InsertNextValue(std::max(analysis->gridIlluminance[r][k], lowest));
          rooms->InsertNextValue(g.room);
        }
        if (r >= analysis->surfaces.size()) continue;
        const study::RoomSurfaces& s = analysis->surfaces[r];
        for (std::size_t k = 0; k < s.walls.size(); ++k) {
          const compliance::SurfaceSample& p = s.walls[k];
          const Vec3 n = p.normal.normalized();
          const Vec3 t1 = (std::abs(n.z()) < 0.9 ? n.cross(Vec3(0, 0, 1)) : n.cross(Vec3(1, 0, 0)))
                              .normalized();
          const Vec3 t2 = n.cross(t1);
          const double half = 0.75 * std::sqrt(std::max(p.area, 1e-6));
          addQuad(wallPoints, wallCells, p.position + 0.003 * n, half * t1, half * t2);
          wallValues->InsertNextValue(std::max(s.wallIlluminance[k], lowest));
        }
      }
    }
    grids->SetPoints(points);
    grids->SetPolys(cells);
    grids->GetCellData()->SetScalars(values);
    grids->GetCellData()->AddArray(rooms);
    walls->SetPoints(wallPoints);
    walls->SetPolys(wallCells);
    walls->GetCellData()->SetScalars(wallValues);
  }
  // The selected room's outline on its floor.
  {
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    if (m_study && m_selectedRoom >= 0 &&
        m_selectedRoom < static_cast<int>(m_study->scene().rooms.size()) &&
        onStorey(m_selectedRoom)) {
      const Room& room = m_study->scene().rooms[static_cast<std::size_t>(m_selectedRoom)];
      const double z = room.floorZ + 0.02;
      std::vector<vtkIdType> ids;
      for (const Vec2& p : room.footprint) ids.push_back(points->InsertNextPoint(p.x(), p.y(), z));
      if (!ids.empty()) ids.push_back(ids.front());
      lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    }
    outline->SetPoints(points);
    outline->SetLines(lines);
  }
  m_lut->SetTableRange(lowest, top);
  m_scalarBar->SetCustomLabels(scaleLabels(lowest, top));
  m_scalarBar->UseCustomLabelsOn();
  for (vtkActor* a : {m_grids.Get(), m_walls.Get()}) {
    auto* mapper = vtkPolyDataMapper::SafeDownCast(a->GetMapper());
    mapper->SetLookupTable(m_lut);
    mapper->SetScalarModeToUseCellData();
    mapper->UseLookupTableScalarRangeOn();
    mapper->ScalarVisibilityOn();
  }
  vtkPolyDataMapper::SafeDownCast(m_grids->GetMapper())->SetInputData(grids);
  vtkPolyDataMapper::SafeDownCast(m_walls->GetMapper())->SetInputData(walls);
  vtkPolyDataMapper::SafeDownCast(m_outline->GetMapper())->SetInputData(outline);
  m_scalarBar->SetVisibility(show);

  // Isolux lines: the grid points of each room joined into cells between neighbours, contoured
  // at the colour bar's labels (the interpolation is the contour filter's, linear per cell).
  auto isolux = vtkSmartPointer<vtkPolyData>::New();
  if (show && m_isoluxLines) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    auto values = vtkSmartPointer<vtkDoubleArray>::New();
    for (std::size_t r = 0; r < analysis->grids.size(); ++r) {
      const compliance::CalcGrid& g = analysis->grids[r];
      if (!onStorey(g.room) || g.points.empty()) continue;
      std::map<std::pair<int, int>, vtkIdType> id;
      for (std::size_t k = 0; k < g.points.size(); ++k) {
        const Vec3& p = g.points[k];
        id[{g.cells[k][0], g.cells[k][1]}] = points->InsertNextPoint(p.x(), p.y(), p.z() + 0.01);
        values->InsertNextValue(analysis->gridIlluminance[r][k]);
      }
      for (const auto& [cell, first] : id) {
        const auto right = id.find({cell.first + 1, cell.second});
        const auto up = id.find({cell.first, cell.second + 1});
        const auto diagonal = id.find({cell.first + 1, cell.second + 1});
        if (right == id.end() || up == id.end() || diagonal == id.end()) continue;
        const vtkIdType quad[4] = {first, right->second, diagonal->second, up->second};
        cells->InsertNextCell(4, quad);
      }
    }
    auto grid = vtkSmartPointer<vtkPolyData>::New();
    grid->SetPoints(points);
    grid->SetPolys(cells);
    grid->GetPointData()->SetScalars(values);
    auto contour = vtkSmartPointer<vtkContourFilter>::New();
    contour->SetInputData(grid);
    const auto labels = scaleLabels(lowest, top);
    for (vtkIdType k = 1; k + 1 < labels->GetNumberOfTuples(); ++k)
      contour->SetValue(static_cast<int>(k - 1), labels->GetValue(k));
    contour->Update();
    isolux->DeepCopy(contour->GetOutput());
  }
  vtkPolyDataMapper::SafeDownCast(m_isolux->GetMapper())->SetInputData(isolux);

  std::string caption;
  if (m_study) {
    const QString storey =
        m_storey >= 0 && m_storey < m_storeys.size() ? m_storeys[m_storey] : QString();
    caption = m_study->project().name +
              (storey.isEmpty() ? std::string() : " — storey " + storey.toStdString());
    if (show)
      caption += "\nMaintained illuminance (lx) on the work plane (grid cells) and on the walls";
    else if (!analysis)
      caption += "\nNot analysed yet: Analysis > Analyze (Ctrl+R) shows the illuminance";
  }
  m_caption->SetInput(caption.c_str());
}

void SceneView::buildLuminaires(int previewIndex, const Vec3& previewPosition) {
  auto append = vtkSmartPointer<vtkAppendPolyData>::New();
  int count = 0;
  if (m_study) {
    const auto& luminaires = m_study->scene().luminaires;
    double bottom = 1e300, top = -1e300;
    for (std::size_t r = 0; r < m_study->scene().rooms.size(); ++r)
      if (onStorey(static_cast<int>(r))) {
        const Room& room = m_study->scene().rooms[r];
        bottom = std::min(bottom, room.floorZ);
        top = std::max(top, room.floorZ + room.height);
      }
    for (std::size_t j = 0; j < luminaires.size(); ++j) {
      const Luminaire& l = luminaires[j];
      const Vec3 p = static_cast<int>(j) == previewIndex ? previewPosition : l.position;
      if (m_storey >= 0 && (p.z() < bottom - 0.1 || p.z() > top + 0.3)) continue;
      const bool selected = static_cast<int>(j) == m_selectedLuminaire;
      auto sphere = vtkSmartPointer<vtkSphereSource>::New();
      sphere->SetCenter(p.x(), p.y(), p.z());
      sphere->SetRadius(selected ? 0.16 : 0.11);
      sphere->SetThetaResolution(16);
      sphere->SetPhiResolution(12);
      auto line = vtkSmartPointer<vtkLineSource>::New();
      const Vec3 end = p + 0.6 * l.aim.normalized();
      line->SetPoint1(p.x(), p.y(), p.z());
      line->SetPoint2(end.x(), end.y(), end.z());
      auto tube = vtkSmartPointer<vtkTubeFilter>::New();
      tube->SetInputConnection(line->GetOutputPort());
      tube->SetRadius(0.025);
      tube->SetNumberOfSides(8);
      tube->CappingOn();
      for (vtkAlgorithm* source :
           {static_cast<vtkAlgorithm*>(sphere.Get()), static_cast<vtkAlgorithm*>(tube.Get())}) {
        source->Update();
        auto piece = vtkSmartPointer<vtkPolyData>::New();
        piece->DeepCopy(vtkPolyData::SafeDownCast(source->GetOutputDataObject(0)));
        auto index = vtkSmartPointer<vtkIntArray>::New();
        index->SetName("luminaire");
        auto colours = vtkSmartPointer<vtkUnsignedCharArray>::New();
        colours->SetNumberOfComponents(3);
        colours->SetName("colour");
        const unsigned char rgb[3] = {static_cast<unsigned char>(selected ? 230 : 255),
                                      static_cast<unsigned char>(selected ? 40 : 200),
                                      static_cast<unsigned char>(selected ? 20 : 0)};
        for (vtkIdType c = 0; c < piece->GetNumberOfCells(); ++c) {
          index->InsertNextValue(static_cast<int>(j));
          colours->InsertNextTypedTuple(rgb);
        }
        piece->GetCellData()->SetScalars(colours);
        piece->GetCellData()->AddArray(index);
        piece->GetPointData()->SetNormals(nullptr);
        append->AddInputData(piece);
        ++count;
      }
    }
  }
  auto* mapper = vtkPolyDataMapper::SafeDownCast(m_luminaires->GetMapper());
  if (count > 0) {
    append->Update();
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->DeepCopy(append->GetOutput());
    mapper->SetInputData(poly);
  } else {
    mapper->SetInputData(vtkSmartPointer<vtkPolyData>::New());
  }
  mapper->SetScalarModeToUseCellData();
  mapper->SetColorModeToDirectScalars();
}

void SceneView::resetCamera() {
  if (!m_study) return;
  double bounds[6];
  vtkPolyData* poly = polyOf(m_building);
  if (poly->GetNumberOfCells() == 0) return;
  poly->GetBounds(bounds);
  const Vec3 lo(bounds[0], bounds[2], bounds[4]), hi(bounds[1], bounds[3], bounds[5]);
  const Vec3 centre = 0.5 * (lo + hi);
  const double size = (hi - lo).norm();
  vtkCamera* camera = m_renderer->GetActiveCamera();
  camera->SetFocalPoint(centre.x(), centre.y(), centre.z());
  // From the south, high up: every room of the storey and its floor are in view.
  const Vec3 eye = centre + size * Vec3(0.15, -0.75, 1.15).normalized() * 1.25;
  camera->SetPosition(eye.x(), eye.y(), eye.z());
  camera->SetViewUp(0, 0, 1);
  camera->SetViewAngle(30);
  // Fit the storey (its bounding sphere) into the view along that direction.
  m_renderer->ResetCamera(bounds);
  camera->Zoom(1.05);
  m_renderer->ResetCameraClippingRange();
  m_cameraSet = true;
  render();
}

void SceneView::render() {
  if (m_window) m_window->Render();
  m_widget->update();
}

QImage SceneView::renderImage() {
  m_renderer->ResetCameraClippingRange();
  return m_widget->grabFramebuffer();
}

Vec3 SceneView::luminairePosition(int index) const {
  if (!m_study || index < 0 || index >= static_cast<int>(m_study->scene().luminaires.size()))
    return Vec3::Zero();
  return m_study->scene().luminaires[static_cast<std::size_t>(index)].position;
}

int SceneView::luminaireAt(int x, int y) {
  auto picker = vtkSmartPointer<vtkCellPicker>::New();
  picker->SetTolerance(0.004);
  picker->PickFromListOn();
  picker->AddPickList(m_luminaires);
  if (!picker->Pick(x, y, 0, m_renderer) || picker->GetCellId() < 0) return -1;
  auto* index =
      vtkIntArray::SafeDownCast(polyOf(m_luminaires)->GetCellData()->GetArray("luminaire"));
  return index ? index->GetValue(picker->GetCellId()) : -1;
}

void SceneView::pickAt(int x, int y) {
  const int luminaire = luminaireAt(x, y);
  if (luminaire >= 0) {
    emit luminairePicked(luminaire);
    return;
  }
  auto picker = vtkSmartPointer<vtkCellPicker>::New();
  picker->SetTolerance(0.001);
  picker->PickFromListOn();
  picker->AddPickList(m_grids);
  picker->AddPickList(m_building);
  if (!picker->Pick(x, y, 0, m_renderer) || picker->GetCellId() < 0) return;
  vtkActor* actor = picker->GetActor();
  if (!actor) return;
  auto* rooms = vtkIntArray::SafeDownCast(polyOf(actor)->GetCellData()->GetArray("room"));
  if (!rooms) return;
  const int room = rooms->GetValue(picker->GetCellId());
  if (room >= 0) emit roomPicked(room);
}

QPoint SceneView::displayPosition(const Vec3& point) {
  m_renderer->SetWorldPoint(point.x(), point.y(), point.z(), 1);
  m_renderer->WorldToDisplay();
  double display[3];
  m_renderer->GetDisplayPoint(display);
  return {static_cast<int>(std::lround(display[0])), static_cast<int>(std::lround(display[1]))};
}

bool SceneView::pointOnPlane(int x, int y, double z, Vec3& point) {
  double near[4], far[4];
  m_renderer->SetDisplayPoint(x, y, 0);
  m_renderer->DisplayToWorld();
  m_renderer->GetWorldPoint(near);
  m_renderer->SetDisplayPoint(x, y, 1);
  m_renderer->DisplayToWorld();
  m_renderer->GetWorldPoint(far);
  if (std::abs(near[3]) < 1e-12 || std::abs(far[3]) < 1e-12) return false;
  const Vec3 a(near[0] / near[3], near[1] / near[3], near[2] / near[3]);
  const Vec3 b(far[0] / far[3], far[1] / far[3], far[2] / far[3]);
  if (std::abs(b.z() - a.z()) < 1e-12) return false;
  const double t = (z - a.z()) / (b.z() - a.z());
  if (t < 0 || t > 1) return false;
  point = a + t * (b - a);
  point.z() = z;
  return true;
}

void SceneView::previewLuminaire(int index, const Vec3& position) {
  buildLuminaires(index, position);
  render();
}

void SceneView::finishDrag(int index, const Vec3& position) {
  emit luminaireMoved(index, position.x(), position.y(), position.z());
}

}  // namespace luxplan::gui
