// SPDX-License-Identifier: MIT
#include "plan_drawing.h"

#include <QFontMetricsF>
#include <QPainterPath>
#include <QPolygonF>
#include <algorithm>
#include <cmath>

#include "contours.h"

namespace luxplan::report::detail {
namespace {

// A perceptually ordered ramp from dark blue through green and yellow to dark red, the usual
// false-colour reading of lighting software (low = cold, high = warm).
constexpr double kRamp[][3] = {{0.19, 0.07, 0.43}, {0.15, 0.38, 0.88}, {0.10, 0.70, 0.80},
                               {0.30, 0.82, 0.40}, {0.85, 0.88, 0.25}, {0.98, 0.62, 0.15},
                               {0.85, 0.22, 0.10}, {0.55, 0.05, 0.05}};
constexpr int kRampSize = sizeof(kRamp) / sizeof(kRamp[0]);

}  // namespace

QColor falseColour(double e, double top) {
  const double t = std::clamp(top > 0 ? e / top : 0.0, 0.0, 1.0) * (kRampSize - 1);
  const int i = std::min(static_cast<int>(t), kRampSize - 2);
  const double f = t - i;
  auto mix = [&](int c) { return (1 - f) * kRamp[i][c] + f * kRamp[i + 1][c]; };
  return QColor::fromRgbF(mix(0), mix(1), mix(2));
}

double drawRoomPlan(PageWriter& page, const RoomResult& room,
                    const std::vector<Luminaire>& luminaires, double x, double y, double w,
                    double h) {
  QPainter& p = page.painter();
  const double scaleWidth = 24;  // colour scale and its labels, mm
  const double planW = w - scaleWidth - 4;
  const double barHeight = 9;  // scale bar below the plan, mm

  // Plan extent: the outline and every grid point, with a small margin.
  Eigen::AlignedBox2d box;
  for (const Vec2& v : room.outline) box.extend(v);
  for (const GridPoint& g : room.grid.points) box.extend(g.position.head<2>());
  if (box.isEmpty()) return 0;
  const Vec2 size = box.sizes().cwiseMax(Vec2(0.5, 0.5));
  // A plan much longer east-west than the box (a corridor) is cut into up to four bands drawn one
  // below the other, each a stretch of the plan, when that draws it at a larger scale.
  const double gap = 4;  // between bands, mm
  int bands = 1;
  double metre = std::min(planW / size.x(), (h - barHeight) / size.y());  // mm per m
  for (int k = 2; k <= 4; ++k) {
    const double scale =
        std::min(planW * k / size.x(), (h - barHeight - (k - 1) * gap) / (k * size.y()));
    if (scale > 1.25 * metre) bands = k, metre = scale;
  }
  const double bandLength = size.x() / bands;  // m of plan per band
  const double usedW = bandLength * metre, bandH = size.y() * metre;
  const double usedH = bands * bandH + (bands - 1) * gap;
  const double ox = x + (planW - usedW) / 2, oy = y;
  int band = 0;
  // Plan y grows to the north, page y downwards.
  auto toPage = [&](const Vec2& v) {
    return page.at(ox + (v.x() - box.min().x() - band * bandLength) * metre,
                   oy + band * (bandH + gap) + (box.max().y() - v.y()) * metre);
  };

  // Whether plan point v (m) lies in the current band's stretch, widened by `pad` m: what lies
  // outside is clipped away, so it is not drawn at all (a smaller file).
  auto inBand = [&](const Vec2& v, double pad) {
    if (bands == 1) return true;
    const double from = box.min().x() + band * bandLength;
    return v.x() >= from - pad && v.x() <= from + bandLength + pad;
  };
  const double cellPad = room.grid.spacingU + room.grid.spacingV;

  const double top = roundUp(std::max(room.maximum, 1.0));
  p.save();
  for (band = 0; band < bands; ++band) {
    if (bands > 1) {
      const double margin = 2.5;  // mm: discs and labels at a band edge stay whole
      p.setClipRect(
          QRectF(page.at(ox - (band == 0 ? margin : 0), oy + band * (bandH + gap) - margin),
                 page.at(ox + usedW + (band == bands - 1 ? margin : 0),
                         oy + band * (bandH + gap) + bandH + margin)));
    }
    // Cells: each point colours the rectangle it stands for.
    const Vec2 du = room.grid.axisU * room.grid.spacingU / 2,
               dv = room.grid.axisV * room.grid.spacingV / 2;
    for (const GridPoint& g : room.grid.points) {
      const Vec2 c = g.position.head<2>();
      if (!inBand(c, cellPad)) continue;
      const QPolygonF cell(
          {toPage(c - du - dv), toPage(c + du - dv), toPage(c + du + dv), toPage(c - du + dv)});
      const QColor colour = falseColour(g.illuminance, top);
      p.setPen(QPen(colour, page.u(0.05)));  // closes hairline gaps between neighbouring cells
      p.setBrush(colour);
      p.drawPolygon(cell);
    }

    // Furniture: upward faces, grey, over the grid (points inside furniture are not computed).
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(150, 150, 150, 150));
    for (const auto& t : room.furniture)
      if (inBand(t[0], 5) || inBand(t[1], 5) || inBand(t[2], 5))
        p.drawPolygon(QPolygonF({toPage(t[0]), toPage(t[1]), toPage(t[2])}));

    // Luminaires of the room, on the page.
    std::vector<QPointF> lamps;
    for (const Luminaire& l : luminaires)
      if (std::find(room.luminaireIds.begin(), room.luminaireIds.end(), l.id) !=
          room.luminaireIds.end())
        lamps.push_back(toPage(l.position.head<2>()));

    // Isolux lines, each level labelled once: on one of its longer pieces, the one farthest from
    // the luminaires and the labels already placed (so that no label hides a luminaire or another).
    std::vector<QPointF> taken = lamps;
    for (const QPointF& l : lamps) taken.push_back(l + QPointF(page.u(6), -page.u(2.5)));  // its id
    const std::vector<double> levels = contourLevels(room.minimum, room.maximum, 6);
    p.setBrush(Qt::NoBrush);
    for (double level : levels) {
      const auto segments = isoline(room.grid, level);
      if (segments.empty()) continue;
      QPainterPath path;
      double longest = 0;
      for (const ContourSegment& s : segments) {
        if (!inBand(s.a, cellPad)) continue;
        path.moveTo(toPage(s.a));
        path.lineTo(toPage(s.b));
        longest = std::max(longest, (s.b - s.a).norm());
      }
      p.setPen(QPen(QColor(20, 20, 20), page.u(0.25)));
      p.drawPath(path);
      QPointF mid;
      double best = -1;
      for (const ContourSegment& s : segments) {
        if ((s.b - s.a).norm() < 0.5 * longest || !inBand((s.a + s.b) / 2, 0)) continue;
        const QPointF m = (toPage(s.a) + toPage(s.b)) / 2;
        double clearance = page.u(12);
        for (const QPointF& t : taken)
          clearance = std::min(clearance, std::hypot(m.x() - t.x(), m.y() - t.y()));
        if (clearance > best) best = clearance, mid = m;
      }
      // A small loop around a luminaire has no free place for its label: it stays unlabelled (its
      // neighbours' labels tell its level).
      if (best < page.u(7)) continue;
      taken.push_back(mid);
      const QString label = QString::number(level, 'f', 0);
      p.setFont(page.font(5.5));
      const QRectF labelBox(mid.x() - page.u(4), mid.y() - page.u(1.4), page.u(8), page.u(2.8));
      p.setPen(Qt::NoPen);
      p.setBrush(QColor(255, 255, 255, 215));
      p.drawRoundedRect(labelBox.adjusted(page.u(1.2), 0, -page.u(1.2), 0), page.u(0.5),
                        page.u(0.5));
      p.setPen(QColor(20, 20, 20));
      p.drawText(labelBox, Qt::AlignCenter, label);
      p.setBrush(Qt::NoBrush);
    }

    // The room outline.
    QPolygonF outline;
    for (const Vec2& v : room.outline) outline << toPage(v);
    p.setPen(QPen(Qt::black, page.u(0.5)));
    p.setBrush(Qt::NoBrush);
    p.drawPolygon(outline);

    // Glare observers: small grey rings; the worst view (the room's UGR) as a red ring with an
    // arrow along its direction of view.
    if (!room.ugrEyes.empty()) {
      const double ring = page.u(0.7);
      p.setBrush(Qt::NoBrush);
      p.setPen(QPen(QColor(110, 110, 110), page.u(0.2)));
      for (const Vec2& e : room.ugrEyes) p.drawEllipse(toPage(e), ring, ring);
      if (room.ugrMaximum) {
        const QPointF eye = toPage(room.ugrObserver.head<2>());
        const QPointF tip = toPage(room.ugrObserver.head<2>() + 0.8 * room.ugrDirection.head<2>());
        p.setPen(QPen(QColor(200, 30, 30), page.u(0.45)));
        p.drawEllipse(eye, 1.6 * ring, 1.6 * ring);
        p.drawLine(eye, tip);
        const QPointF back = eye - tip;
        const double length = std::hypot(back.x(), back.y());
        if (length > 0) {
          const QPointF unit = back / length, normal(-unit.y(), unit.x());
          p.drawLine(tip, tip + page.u(1.2) * unit + page.u(0.7) * normal);
          p.drawLine(tip, tip + page.u(1.2) * unit - page.u(0.7) * normal);
        }
      }
    }

    // Luminaires: a white disc with a cross, and the id where it finds room (beside the disc, not
    // over another disc or id; every id is listed under the plan anyway).
    const double r = page.u(1.6);
    std::vector<QRectF> occupied;
    for (const QPointF& c : lamps) occupied.emplace_back(c - QPointF(r, r), c + QPointF(r, r));
    p.setFont(page.font(5.5));
    const QFontMetricsF metrics(p.font(), p.device());
    for (const Luminaire& l : luminaires) {
      if (std::find(room.luminaireIds.begin(), room.luminaireIds.end(), l.id) ==
          room.luminaireIds.end())
        continue;
      const QPointF c = toPage(l.position.head<2>());
      p.setPen(QPen(Qt::black, page.u(0.3)));
      p.setBrush(Qt::white);
      p.drawEllipse(c, r, r);
      p.drawLine(c - QPointF(r, 0), c + QPointF(r, 0));
      p.drawLine(c - QPointF(0, r), c + QPointF(0, r));
      const QString id = QString::fromStdString(l.id);
      const double idWidth = metrics.horizontalAdvance(id) + page.u(1);
      const double right = page.u(x + planW);
      for (const QRectF& idBox :
           {QRectF(c.x() + r * 1.2, c.y() - page.u(3.8), idWidth, page.u(2.6)),
            QRectF(c.x() - r * 1.2 - idWidth, c.y() - page.u(3.8), idWidth, page.u(2.6)),
            QRectF(c.x() + r * 1.2, c.y() + page.u(1.2), idWidth, page.u(2.6))}) {
        if (idBox.right() > right || idBox.left() < page.u(x)) continue;
        if (std::any_of(occupied.begin(), occupied.end(),
                        [&](const QRectF& o) { return o.intersects(idBox); }))
          continue;
        occupied.push_back(idBox);
        p.setPen(Qt::NoPen);
        p.setBrush(QColor(255, 255, 255, 200));
        p.drawRect(idBox);
        p.setPen(Qt::black);
        p.drawText(idBox, Qt::AlignCenter, id);
        break;
      }
    }

    if (bands > 1) {
      // Where the plan continues in the next band: dashed cuts.
      p.setClipping(false);
      p.setPen(QPen(QColor(90, 90, 90), page.u(0.25), Qt::DashLine));
      const double bandTop = oy + band * (bandH + gap);
      if (band > 0) p.drawLine(page.at(ox, bandTop - 1), page.at(ox, bandTop + bandH + 1));
      if (band < bands - 1)
        p.drawLine(page.at(ox + usedW, bandTop - 1), page.at(ox + usedW, bandTop + bandH + 1));
    }
  }
  band = 0;
  p.setClipping(false);

  // Scale bar: a round length near a fifth of the plan width.
  const double barMetres = roundUp(std::max(0.5, bandLength / 5));
  const double barY = oy + usedH + 3;
  p.setPen(QPen(Qt::black, page.u(0.3)));
  p.setBrush(Qt::black);
  p.drawRect(QRectF(page.at(ox, barY), page.at(ox + barMetres * metre, barY + 1.2)));
  page.text(ox, barY + 1.4, 40, 3.5, QString("0"), 6.5, Qt::AlignLeft | Qt::AlignVCenter);
  page.text(ox + barMetres * metre - 20, barY + 1.4, 40, 3.5, QString("%1 m").arg(barMetres), 6.5,
            Qt::AlignHCenter | Qt::AlignVCenter);

  // Colour scale with ticks in lx.
  const double sx = x + w - scaleWidth + 2, sw = 5, sh = std::clamp(usedH, 40.0, 70.0), sy = oy;
  const int steps = 64;
  p.setPen(Qt::NoPen);
  for (int i = 0; i < steps; ++i) {
    const double e = top * (i + 0.5) / steps;
    p.setBrush(falseColour(e, top));
    const double y0 = sy + sh * (1 - static_cast<double>(i + 1) / steps);
    p.drawRect(QRectF(page.at(sx, y0), page.at(sx + sw, y0 + sh / steps + 0.05)));
  }
  p.setPen(QPen(Qt::black, page.u(0.2)));
  p.setBrush(Qt::NoBrush);
  p.drawRect(QRectF(page.at(sx, sy), page.at(sx + sw, sy + sh)));
  const std::vector<double> ticks = [&] {
    std::vector<double> t = contourLevels(0, top, 4);
    t.insert(t.begin(), 0.0);
    t.push_back(top);
    return t;
  }();
  for (double t : ticks) {
    const double ty = sy + sh * (1 - t / top);
    p.setPen(QPen(Qt::black, page.u(0.2)));
    p.drawLine(page.at(sx + sw, ty), page.at(sx + sw + 1.2, ty));
    page.text(sx + sw + 1.6, ty - 1.6, 14, 3.2, QString::number(t, 'f', 0), 6.5,
              Qt::AlignLeft | Qt::AlignVCenter);
  }
  page.text(sx - 1, sy + sh + 1, 20, 3.5, QStringLiteral("E in lx"), 6.5,
            Qt::AlignLeft | Qt::AlignVCenter, true);
  p.restore();
  return std::max(usedH + barHeight, sh + 5);
}

}  // namespace luxplan::report::detail
