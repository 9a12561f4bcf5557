// SPDX-License-Identifier: MIT
// Polar plot of a luminaire's intensity distribution in cd/klm: C0/C180 and C90/C270.
#pragma once

#include <QWidget>
#include <memory>

#include "luxplan/study/study.h"

namespace luxplan::gui {

class PolarPlot : public QWidget {
  Q_OBJECT
 public:
  explicit PolarPlot(QWidget* parent = nullptr);
  /// Plots `photometry` (null: empty), spun by `spinDeg` (its C0 plane's rotation), titled `title`.
  void setPhotometry(std::shared_ptr<const photometry::Photometry> photometry,
                     const QString& title);
  QSize sizeHint() const override { return {320, 300}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  std::shared_ptr<const photometry::Photometry> m_photometry;
  study::PolarCurve m_c0, m_c90;
  QString m_title;
};

}  // namespace luxplan::gui
