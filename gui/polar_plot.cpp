// SPDX-License-Identifier: MIT
#include "polar_plot.h"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

#include "luxplan/photometry/photometry.h"

namespace luxplan::gui {
namespace {

// A round value for the outer circle: 1, 2, 2.5 or 5 × 10^n at or above `peak`.
double roundUp(double peak) {
  if (!(peak > 0)) return 1;
  const double decade = std::pow(10.0, std::floor(std::log10(peak)));
  for (double step : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (step * decade >= peak) return step * decade;
  return 10 * decade;
}

}  // namespace

PolarPlot::PolarPlot(QWidget* parent) : QWidget(parent) {
  setMinimumSize(240, 220);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void PolarPlot::setPhotometry(std::shared_ptr<const photometry::Photometry> photometry,
                              const QString& title) {
  m_photometry = std::move(photometry);
  m_title = title;
  if (m_photometry) {
    m_c0 = study::polarCurve(*m_photometry, 0);
    m_c90 = study::polarCurve(*m_photometry, 90);
  }
  update();
}

void PolarPlot::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), palette().base());
  const QFontMetrics fm(font());
  p.setPen(palette().text().color());
  if (!m_photometry) {
    p.drawText(rect(), Qt::AlignCenter,
               tr("Select a luminaire to see its\nintensity distribution"));
    return;
  }
  const int titleHeight = fm.height() + 4;
  const int legendHeight = fm.height() + 6;
  p.drawText(QRect(4, 2, width() - 8, titleHeight), Qt::AlignLeft | Qt::AlignVCenter,
             fm.elidedText(m_title, Qt::ElideRight, width() - 8));
  // cd per 1000 lm of the luminaire's flux, as catalogues plot it.
  const double perKlm = m_photometry->flux() > 0 ? 1000.0 / m_photometry->flux() : 1.0;
  double peak = 0;
  for (const auto* c : {&m_c0, &m_c90})
    for (const auto* side : {&c->front, &c->back})
      for (double v : *side) peak = std::max(peak, v * perKlm);
  const double outer = roundUp(peak);
  const QRectF area(4, titleHeight, width() - 8, height() - titleHeight - legendHeight);
  const double radius = 0.46 * std::min(area.width(), area.height());
  const QPointF centre = area.center();

  // Circles at quarters of the outer value, rays every 30°; γ = 0 (nadir) points down.
  p.setPen(QPen(QColor(200, 200, 200), 1));
  for (int k = 1; k <= 4; ++k) p.drawEllipse(centre, radius * k / 4, radius * k / 4);
  for (int a = 0; a < 360; a += 30) {
    const double t = a * M_PI / 180;
    p.drawLine(centre, centre + QPointF(radius * std::sin(t), radius * std::cos(t)));
  }
  p.setPen(palette().text().color());
  for (int k = 2; k <= 4; k += 2)
    p.drawText(centre + QPointF(4, -radius * k / 4 - 2), QString::number(outer * k / 4, 'g', 4));
  p.drawText(
      centre + QPointF(-fm.horizontalAdvance(QStringLiteral("0°")) / 2.0, radius + fm.ascent() + 1),
      QStringLiteral("0°"));

  // Right half: C0 (or C90); left half: C180 (or C270); γ from the nadir.
  auto curve = [&](const study::PolarCurve& c) {
    QPainterPath path;
    bool first = true;
    for (std::size_t k = 0; k < c.gammaDeg.size(); ++k) {
      const double g = c.gammaDeg[k] * M_PI / 180, r = radius * c.front[k] * perKlm / outer;
      const QPointF q = centre + QPointF(r * std::sin(g), r * std::cos(g));
      first ? path.moveTo(q) : path.lineTo(q);
      first = false;
    }
    for (std::size_t k = c.gammaDeg.size(); k-- > 0;) {
      const double g = c.gammaDeg[k] * M_PI / 180, r = radius * c.back[k] * perKlm / outer;
      path.lineTo(centre + QPointF(-r * std::sin(g), r * std::cos(g)));
    }
    path.closeSubpath();
    return path;
  };
  p.setBrush(Qt::NoBrush);
  p.setPen(QPen(QColor(20, 80, 200), 2));
  p.drawPath(curve(m_c0));
  p.setPen(QPen(QColor(210, 40, 40), 2, Qt::DashLine));
  p.drawPath(curve(m_c90));

  const int y = height() - legendHeight / 2;
  p.setPen(QPen(QColor(20, 80, 200), 2));
  p.drawLine(8, y, 30, y);
  p.setPen(palette().text().color());
  const QString c0 = tr("C0/C180");
  p.drawText(34, y + fm.ascent() / 2 - 1, c0);
  const int x2 = 44 + fm.horizontalAdvance(c0);
  p.setPen(QPen(QColor(210, 40, 40), 2, Qt::DashLine));
  p.drawLine(x2, y, x2 + 22, y);
  p.setPen(palette().text().color());
  p.drawText(x2 + 26, y + fm.ascent() / 2 - 1, tr("C90/C270    cd/klm"));
}

}  // namespace luxplan::gui
