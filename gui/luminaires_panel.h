// SPDX-License-Identifier: MIT
// The luminaires list (photometry, flux, power, position), typed coordinates for a move, add
// from an IES/LDT file, delete, and the selected luminaire's polar plot.
#pragma once

#include <QWidget>

#include "luxplan/study/study.h"

class QDoubleSpinBox;
class QPushButton;
class QTableWidget;

namespace luxplan::gui {

class PolarPlot;

class LuminairesPanel : public QWidget {
  Q_OBJECT
 public:
  enum Column { kId, kPhotometry, kFlux, kPower, kX, kY, kZ, kColumnCount };

  explicit LuminairesPanel(QWidget* parent = nullptr);
  void setStudy(const study::Study* study);
  /// Refills the list and the coordinate fields from the study.
  void refresh();
  void selectLuminaire(int index);
  int selectedLuminaire() const;
  QTableWidget* table() const { return m_table; }

 signals:
  void luminaireSelected(int index);
  /// The user asked to move luminaire `index` to the typed coordinates (m).
  void moveRequested(int index, double x, double y, double z);
  void addRequested();
  void deleteRequested(int index);

 private:
  void showSelected();
  const study::Study* m_study = nullptr;
  QTableWidget* m_table;
  QDoubleSpinBox *m_x, *m_y, *m_z;
  QPushButton *m_move, *m_add, *m_delete;
  PolarPlot* m_plot;
  bool m_filling = false;
};

}  // namespace luxplan::gui
