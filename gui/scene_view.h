// SPDX-License-Identifier: MIT
// The 3D view: one storey of the building with its ceilings cut away, false-colour illuminance on
// the walls and on each room's work-plane grid, a lux colour bar, luminaires as glyphs with their
// aim. Clicking picks a room or a luminaire; dragging a luminaire moves it on its mounting plane.
#pragma once

#include <vtkSmartPointer.h>

#include <QImage>
#include <QStringList>
#include <QWidget>
#include <memory>
#include <vector>

#include "luxplan/core/geometry.h"
#include "luxplan/study/study.h"

class QVTKOpenGLNativeWidget;
class vtkActor;
class vtkTextActor;
class vtkGenericOpenGLRenderWindow;
class vtkLookupTable;
class vtkRenderer;
class vtkScalarBarActor;

namespace luxplan::gui {

class SceneView : public QWidget {
  Q_OBJECT
 public:
  explicit SceneView(QWidget* parent = nullptr);
  ~SceneView() override;

  /// Shows `study` (null: nothing); keeps the pointer, call refresh() after it changes.
  void setStudy(const study::Study* study);
  /// Rebuilds every actor from the study, its current luminaires and analysis.
  void refresh();
  /// The storeys the view can show, bottom up (a room's storey name, "" when it has none).
  QStringList storeys() const { return m_storeys; }
  /// Shows storey `index` of storeys() (−1: all).
  void setStorey(int index);
  int storey() const { return m_storey; }
  void setCutaway(bool on);
  void setFalseColour(bool on);
  /// Lines of equal illuminance on the work planes, at the colour bar's labelled values.
  void setIsolux(bool on);
  bool falseColour() const { return m_falseColour; }
  void setSelectedLuminaire(int index);
  void setSelectedRoom(int index);
  /// The top of the lux colour scale, lx (0 before any analysis).
  double colourScaleMaximum() const { return m_scaleMax; }
  void resetCamera();
  /// Renders the view and returns its image (what the GL window shows).
  QImage renderImage();
  /// The VTK widget, for composing screenshots.
  QWidget* renderWidget() const;

  /// Where world point `point` (m) appears in the view, in VTK display coordinates (pixels
  /// from the lower left).
  QPoint displayPosition(const Vec3& point);
  /// Called by the interactor: a click at display coordinates (x, y).
  void pickAt(int x, int y);
  /// Called by the interactor: index of the luminaire under (x, y), or −1.
  int luminaireAt(int x, int y);
  /// Called by the interactor: where the ray through (x, y) meets the plane z = `z`.
  bool pointOnPlane(int x, int y, double z, Vec3& point);
  /// Called by the interactor while dragging: shows luminaire `index` at `position`.
  void previewLuminaire(int index, const Vec3& position);
  /// Called by the interactor when a drag ends.
  void finishDrag(int index, const Vec3& position);
  /// The position of luminaire `index`, m.
  Vec3 luminairePosition(int index) const;

 signals:
  void roomPicked(int room);
  void luminairePicked(int index);
  /// A luminaire was dragged to `position` (m).
  void luminaireMoved(int index, double x, double y, double z);

 private:
  void buildBuilding();
  void buildIlluminance();
  void buildLuminaires(int previewIndex = -1, const Vec3& previewPosition = Vec3::Zero());
  bool onStorey(int room) const;
  void render();

  const study::Study* m_study = nullptr;
  QVTKOpenGLNativeWidget* m_widget;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> m_window;
  vtkSmartPointer<vtkRenderer> m_renderer;
  vtkSmartPointer<vtkActor> m_building, m_walls, m_grids, m_luminaires, m_outline, m_isolux;
  vtkSmartPointer<vtkLookupTable> m_lut;
  vtkSmartPointer<vtkScalarBarActor> m_scalarBar;
  vtkSmartPointer<vtkTextActor> m_caption;
  QStringList m_storeys;
  int m_storey = 0;
  bool m_cutaway = true;
  bool m_falseColour = true;
  bool m_isoluxLines = false;
  int m_selectedLuminaire = -1;
  int m_selectedRoom = -1;
  double m_scaleMax = 0;
  bool m_cameraSet = false;
};

}  // namespace luxplan::gui
