// SPDX-License-Identifier: MIT
// A4 pages in millimetres over QPdfWriter: text, wrapped paragraphs, tables that continue on the
// next page, and a footer on every page.
#pragma once

#include <QColor>
#include <QFont>
#include <QPainter>
#include <QPdfWriter>
#include <QString>
#include <functional>
#include <vector>

namespace luxplan::report::detail {

/// One table column: heading, width in mm, alignment.
struct Column {
  QString heading;
  double width = 20;  ///< mm
  Qt::Alignment align = Qt::AlignLeft;
};

/// One table cell: text and, optionally, a text colour and bold.
struct Cell {
  QString text;
  QColor colour = Qt::black;
  bool bold = false;
  Cell(const QString& t) : text(t) {}                  // NOLINT: cells are written as plain strings
  Cell(const char* t) : text(QString::fromUtf8(t)) {}  // NOLINT
  Cell(const QString& t, QColor c, bool b) : text(t), colour(c), bold(b) {}
};

class PageWriter {
 public:
  static constexpr double kPageWidth = 210, kPageHeight = 297;                 ///< A4, mm
  static constexpr double kLeft = 18, kRight = 192, kTop = 18, kBottom = 280;  ///< mm

  /// Starts painting the first page; `footer` is printed at the bottom of every page.
  PageWriter(QPdfWriter& writer, QString footer);
  ~PageWriter();
  PageWriter(const PageWriter&) = delete;
  PageWriter& operator=(const PageWriter&) = delete;

  QPainter& painter() { return m_painter; }
  /// Length in mm to device units.
  double u(double mm) const { return mm * m_unit; }
  QPointF at(double x, double top) const { return {u(x), u(top)}; }
  QRectF rect(double x, double top, double w, double h) const { return {u(x), u(top), u(w), u(h)}; }
  /// The font used for `sizePt` points (DejaVu Sans).
  QFont font(double sizePt, bool bold = false) const;

  /// The cursor: distance of the next line from the top of the page, mm.
  double y = kTop;
  int page() const { return m_page; }

  void newPage();
  /// Starts a new page when fewer than `mm` are left above the bottom margin.
  void ensureSpace(double mm);
  /// Text in one line at (x, cursor) without moving the cursor.
  void text(double x, double yTop, double width, double height, const QString& s, double sizePt,
            Qt::Alignment align = Qt::AlignLeft | Qt::AlignVCenter, bool bold = false,
            QColor colour = Qt::black);
  void heading(const QString& s, double sizePt = 15);
  /// Word-wrapped text over `width` mm (the text width by default); moves the cursor below it.
  void paragraph(const QString& s, double sizePt = 9, double width = kRight - kLeft,
                 QColor colour = Qt::black);
  /// Two columns: labels and values, wrapped; moves the cursor.
  void keyValues(const std::vector<std::pair<QString, QString>>& rows, double labelWidth = 48,
                 double sizePt = 9);
  /// A table with a heading row repeated on every page it spans; `rowHeight` in mm.
  void table(const std::vector<Column>& columns, const std::vector<std::vector<Cell>>& rows,
             double sizePt = 8, double rowHeight = 5.2);
  /// Finishes the document.
  void finish();

 private:
  void drawFooter();
  void tableHeader(const std::vector<Column>& columns, double sizePt, double rowHeight);

  QPdfWriter& m_writer;
  QPainter m_painter;
  QString m_footer;
  double m_unit = 1;
  int m_page = 1;
  bool m_finished = false;
};

}  // namespace luxplan::report::detail
