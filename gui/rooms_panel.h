// SPDX-License-Identifier: MIT
// The rooms table: name, storey, type, required Em / U0 (editable), achieved Em / Emin / U0
// and the verdict, coloured.
#pragma once

#include <QWidget>
#include <optional>

#include "luxplan/study/study.h"

class QTableWidget;
class QTableWidgetItem;

namespace luxplan::gui {

class RoomsPanel : public QWidget {
  Q_OBJECT
 public:
  /// Table columns. Achieved values keep their full value in Qt::UserRole (lx, or 1 for U0).
  enum Column {
    kName,
    kStorey,
    kType,
    kTargetEm,
    kTargetU0,
    kEm,
    kEmin,
    kU0,
    kRa,
    kUgr,
    kVerdict,
    kColumnCount
  };

  explicit RoomsPanel(QWidget* parent = nullptr);
  void setStudy(const study::Study* study);
  /// Refills the table from the study's rooms and its analysis of the current state.
  void refresh();
  void selectRoom(int room);
  QTableWidget* table() const { return m_table; }

 signals:
  void roomSelected(int room);
  /// The user typed a new target for `room`: Em in lx and U0 (empty: the requirements table's).
  void targetEdited(int room, std::optional<double> illuminance, std::optional<double> uniformity);
  /// A typed value was not a number in range.
  void invalidInput(const QString& message);

 private:
  void onItemChanged(QTableWidgetItem* item);
  const study::Study* m_study = nullptr;
  QTableWidget* m_table;
  bool m_filling = false;
};

}  // namespace luxplan::gui
