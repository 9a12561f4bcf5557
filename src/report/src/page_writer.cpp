// SPDX-License-Identifier: MIT
#include "page_writer.h"

#include <QFontMetricsF>
#include <QTextLayout>
#include <algorithm>

namespace luxplan::report::detail {

PageWriter::PageWriter(QPdfWriter& writer, QString footer)
    : m_writer(writer), m_footer(std::move(footer)) {
  m_painter.begin(&m_writer);
  m_unit = m_writer.resolution() / 25.4;
  m_painter.setRenderHint(QPainter::Antialiasing);
}

PageWriter::~PageWriter() {
  if (m_painter.isActive()) m_painter.end();
}

QFont PageWriter::font(double sizePt, bool bold) const {
  QFont f(QStringLiteral("DejaVu Sans"));
  f.setPointSizeF(sizePt);
  f.setBold(bold);
  // No ligatures: "ffi" as one glyph would read back from the PDF as "ﬃ", and room names,
  // numbers and units must survive copy, search and pdftotext unchanged.
  f.setStyleStrategy(QFont::PreferNoShaping);
  return f;
}

void PageWriter::drawFooter() {
  m_painter.save();
  m_painter.setPen(QPen(QColor(120, 120, 120), u(0.2)));
  m_painter.drawLine(at(kLeft, 285), at(kRight, 285));
  text(kLeft, 286, 140, 5, m_footer, 7, Qt::AlignLeft | Qt::AlignVCenter, false,
       QColor(90, 90, 90));
  text(kRight - 30, 286, 30, 5, QStringLiteral("page %1").arg(m_page), 7,
       Qt::AlignRight | Qt::AlignVCenter, false, QColor(90, 90, 90));
  m_painter.restore();
}

void PageWriter::newPage() {
  drawFooter();
  m_writer.newPage();
  ++m_page;
  y = kTop;
}

void PageWriter::ensureSpace(double mm) {
  if (y + mm > kBottom) newPage();
}

void PageWriter::text(double x, double yTop, double width, double height, const QString& s,
                      double sizePt, Qt::Alignment align, bool bold, QColor colour) {
  m_painter.setFont(font(sizePt, bold));
  m_painter.setPen(colour);
  m_painter.drawText(rect(x, yTop, width, height), static_cast<int>(align), s);
}

void PageWriter::heading(const QString& s, double sizePt) {
  ensureSpace(sizePt * 0.6 + 20);
  const double h = sizePt * 0.55;
  text(kLeft, y, kRight - kLeft, h, s, sizePt, Qt::AlignLeft | Qt::AlignVCenter, true);
  y += h + 2.5;
}

void PageWriter::paragraph(const QString& s, double sizePt, double width, QColor colour) {
  const QFont f = font(sizePt);
  const QFontMetricsF metrics(f, &m_writer);
  // Lay the text out line by line so that a paragraph can continue on the next page.
  QTextLayout layout(s, f, &m_writer);
  layout.beginLayout();
  std::vector<QString> lines;
  while (true) {
    QTextLine line = layout.createLine();
    if (!line.isValid()) break;
    line.setLineWidth(u(width));
    lines.push_back(s.mid(line.textStart(), line.textLength()).trimmed());
  }
  layout.endLayout();
  const double lineHeight = metrics.lineSpacing() / m_unit;
  for (const QString& line : lines) {
    ensureSpace(lineHeight);
    text(kLeft, y, width, lineHeight, line, sizePt, Qt::AlignLeft | Qt::AlignVCenter, false,
         colour);
    y += lineHeight;
  }
  y += 1.5;
}

void PageWriter::keyValues(const std::vector<std::pair<QString, QString>>& rows, double labelWidth,
                           double sizePt) {
  const QFont f = font(sizePt);
  const QFontMetricsF metrics(f, &m_writer);
  const double lineHeight = metrics.lineSpacing() / m_unit;
  const double valueWidth = kRight - kLeft - labelWidth;
  for (const auto& [label, value] : rows) {
    QTextLayout layout(value, f, &m_writer);
    layout.beginLayout();
    std::vector<QString> lines;
    while (true) {
      QTextLine line = layout.createLine();
      if (!line.isValid()) break;
      line.setLineWidth(u(valueWidth));
      lines.push_back(value.mid(line.textStart(), line.textLength()).trimmed());
    }
    layout.endLayout();
    if (lines.empty()) lines.emplace_back();
    ensureSpace(lineHeight * static_cast<double>(lines.size()));
    text(kLeft, y, labelWidth - 2, lineHeight, label, sizePt, Qt::AlignLeft | Qt::AlignVCenter,
         true, QColor(60, 60, 60));
    for (const QString& line : lines) {
      text(kLeft + labelWidth, y, valueWidth, lineHeight, line, sizePt);
      y += lineHeight;
    }
    y += 0.6;
  }
  y += 1.5;
}

void PageWriter::tableHeader(const std::vector<Column>& columns, double sizePt, double rowHeight) {
  double x = kLeft;
  double total = 0;
  int lines = 1;  // headings may break with '\n' (name above unit)
  for (const Column& c : columns) {
    total += c.width;
    lines = std::max(lines, static_cast<int>(c.heading.count('\n')) + 1);
  }
  const double height = rowHeight + (lines - 1) * sizePt * 0.42;
  m_painter.fillRect(rect(kLeft, y, total, height), QColor(225, 230, 238));
  for (const Column& c : columns) {
    text(x + 0.8, y, c.width - 1.6, height, c.heading, sizePt, c.align | Qt::AlignVCenter, true);
    x += c.width;
  }
  y += height;
}

void PageWriter::table(const std::vector<Column>& columns,
                       const std::vector<std::vector<Cell>>& rows, double sizePt,
                       double rowHeight) {
  double total = 0;
  for (const Column& c : columns) total += c.width;
  ensureSpace(2 * rowHeight);
  tableHeader(columns, sizePt, rowHeight);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (y + rowHeight > kBottom) {
      newPage();
      tableHeader(columns, sizePt, rowHeight);
    }
    if (r % 2 == 1) m_painter.fillRect(rect(kLeft, y, total, rowHeight), QColor(246, 247, 250));
    double x = kLeft;
    for (std::size_t c = 0; c < columns.size() && c < rows[r].size(); ++c) {
      const Cell& cell = rows[r][c];
      // A cell never runs into the next one: too long a text ends in an ellipsis.
      const QFontMetricsF metrics(font(sizePt, cell.bold), &m_writer);
      const QString shown =
          metrics.elidedText(cell.text, Qt::ElideRight, u(columns[c].width - 1.6));
      text(x + 0.8, y, columns[c].width - 1.6, rowHeight, shown, sizePt,
           columns[c].align | Qt::AlignVCenter, cell.bold, cell.colour);
      x += columns[c].width;
    }
    y += rowHeight;
  }
  m_painter.setPen(QPen(QColor(160, 160, 160), u(0.2)));
  m_painter.drawLine(at(kLeft, y), at(kLeft + total, y));
  y += 3;
}

void PageWriter::finish() {
  if (m_finished) return;
  drawFooter();
  m_painter.end();
  m_finished = true;
}

}  // namespace luxplan::report::detail
