// SPDX-License-Identifier: MIT
// Asks for a design's settings: the number of lights (or auto), the method, the candidate
// mounting, the luminaire to place and the annealing iterations.
#pragma once

#include <QDialog>

#include "luxplan/study/design.h"

class QCheckBox;
class QComboBox;
class QLineEdit;
class QSpinBox;

namespace luxplan::gui {

class DesignDialog : public QDialog {
  Q_OBJECT
 public:
  explicit DesignDialog(QWidget* parent = nullptr);
  /// The request as the user set it; throws luxplan::Error for a bad photometry path.
  study::DesignRequest request() const;

 private:
  QCheckBox* m_auto;
  QSpinBox* m_lights;
  QComboBox* m_method;
  QComboBox* m_mount;
  QLineEdit* m_photometry;
  QSpinBox* m_iterations;
};

}  // namespace luxplan::gui
