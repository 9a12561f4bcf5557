// SPDX-License-Identifier: MIT
#include "rooms_panel.h"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include "luxplan/compliance/statistics.h"
#include "luxplan/photometry/ugr.h"

namespace luxplan::gui {
namespace {

QTableWidgetItem* readOnly(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  return item;
}

QTableWidgetItem* number(double value, int decimals) {
  auto* item = readOnly(QString::number(value, 'f', decimals));
  item->setData(Qt::UserRole, value);
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return item;
}

const QColor kPass(198, 239, 206), kFail(255, 199, 206), kStale(235, 235, 235);

QColor verdictColour(compliance::Verdict v) {
  return v == compliance::Verdict::Pass ? kPass : v == compliance::Verdict::Fail ? kFail : kStale;
}

// Ra: lowest / required; "?" where a luminaire's file gives none (unknown, grey: not a pass).
QTableWidgetItem* colourRenderingItem(const compliance::ColourRendering& c) {
  if (!c.required) return readOnly(QStringLiteral("–"));
  const QString lowest =
      c.unknown > 0 || !c.lowest ? QStringLiteral("?") : QString::number(*c.lowest, 'f', 0);
  auto* item = readOnly(QStringLiteral("%1 / %2").arg(
      c.verdict == compliance::Verdict::Fail ? QString::number(*c.lowest, 'f', 0) : lowest,
      QString::number(*c.required, 'f', 0)));
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  item->setBackground(verdictColour(c.verdict));
  item->setToolTip(
      c.unknown > 0
          ? QObject::tr("%1 luminaire(s) whose photometry gives no Ra: unknown, not a pass")
                .arg(c.unknown)
          : QObject::tr("Lowest colour rendering index of the room's luminaires / required"));
  return item;
}

// UGR: the worst observer view / UGR_L (CIE 117), "<10" under 10, "?" where it cannot be rated.
QTableWidgetItem* glareItem(const compliance::RoomGlare& g) {
  if (!g.limit) return readOnly(QStringLiteral("–"));
  const QString value =
      g.maximum ? QString::fromStdString(photometry::formatUgr(*g.maximum)) : QStringLiteral("?");
  auto* item = readOnly(QStringLiteral("%1 / %2").arg(value, QString::number(*g.limit, 'f', 0)));
  item->setData(Qt::UserRole, g.maximum ? *g.maximum : -1.0);
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  item->setBackground(verdictColour(g.verdict));
  item->setToolTip(g.maximum ? QObject::tr("Worst of %1 observer views at (%2, %3) m")
                                   .arg(g.views.size())
                                   .arg(g.worst.eye.x(), 0, 'f', 2)
                                   .arg(g.worst.eye.y(), 0, 'f', 2)
                             : QString::fromStdString(g.note));
  return item;
}

}  // namespace

RoomsPanel::RoomsPanel(QWidget* parent) : QWidget(parent), m_table(new QTableWidget(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* title = new QLabel(tr("<b>Rooms</b> — maintained illuminance on the work plane; "
                              "double-click a target to edit it"),
                           this);
  title->setWordWrap(true);
  layout->addWidget(title);
  layout->addWidget(m_table);
  m_table->setColumnCount(kColumnCount);
  m_table->setHorizontalHeaderLabels({tr("Room"), tr("Storey"), tr("Type"), tr("Target Em\nlx"),
                                      tr("Target\nU0"), tr("Em\nlx"), tr("Emin\nlx"), tr("U0"),
                                      tr("Ra\nmin/req."), tr("UGR\nmax/limit"), tr("Verdict")});
  m_table->verticalHeader()->hide();
  m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
  m_table->setSelectionMode(QAbstractItemView::SingleSelection);
  m_table->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
  m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  m_table->horizontalHeader()->setSectionResizeMode(kType, QHeaderView::Stretch);
  m_table->verticalHeader()->setDefaultSectionSize(fontMetrics().height() + 6);
  m_table->setWordWrap(false);
  connect(m_table, &QTableWidget::itemChanged, this, &RoomsPanel::onItemChanged);
  connect(m_table, &QTableWidget::currentCellChanged, this, [this](int row, int, int, int) {
    if (!m_filling && row >= 0) emit roomSelected(row);
  });
}

void RoomsPanel::setStudy(const study::Study* study) {
  m_study = study;
  refresh();
}

void RoomsPanel::refresh() {
  m_filling = true;
  const int current = m_table->currentRow();
  m_table->setRowCount(0);
  if (m_study) {
    const Scene& scene = m_study->scene();
    const auto analysis = m_study->analysis();
    m_table->setRowCount(static_cast<int>(scene.rooms.size()));
    for (std::size_t r = 0; r < scene.rooms.size(); ++r) {
      const Room& room = scene.rooms[r];
      const int row = static_cast<int>(r);
      const compliance::RoomResult required = compliance::requirementFor(room);
      m_table->setItem(row, kName, readOnly(QString::fromStdString(room.label())));
      m_table->setItem(row, kStorey, readOnly(QString::fromStdString(room.storey)));
      m_table->setItem(row, kType, readOnly(QString::fromStdString(room.type)));
      auto* em = new QTableWidgetItem(QString::number(required.targetIlluminance, 'f', 0));
      em->setData(Qt::UserRole, required.targetIlluminance);
      em->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      em->setToolTip(tr("Required maintained illuminance, lx (EN 12464-1: %1). Clear it for the "
                        "table's value.")
                         .arg(QString::fromStdString(required.requirement.reference)));
      auto* u0 = new QTableWidgetItem(QString::number(required.targetUniformity, 'f', 2));
      u0->setData(Qt::UserRole, required.targetUniformity);
      u0->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      u0->setToolTip(tr("Required uniformity U0 = Emin / Em. Clear it for the table's value."));
      m_table->setItem(row, kTargetEm, em);
      m_table->setItem(row, kTargetU0, u0);
      const compliance::RoomResult* result = nullptr;
      if (analysis)
        for (const auto& rr : analysis->rooms)
          if (rr.room == row) result = &rr;
      if (result) {
        m_table->setItem(row, kEm, number(result->average, 0));
        m_table->setItem(row, kEmin, number(result->minimum, 0));
        m_table->setItem(row, kU0, number(result->uniformity, 2));
        auto* verdict = readOnly(result->pass ? tr("pass") : tr("FAIL"));
        verdict->setBackground(result->pass ? kPass : kFail);
        m_table->item(row, kEm)->setBackground(
            result->average >= result->targetIlluminance ? kPass : kFail);
        m_table->item(row, kU0)->setBackground(
            result->uniformity >= result->targetUniformity ? kPass : kFail);
        if (!result->passWalls || !result->passCeiling)
          verdict->setToolTip(tr("Walls or ceiling below their required mean illuminance"));
        m_table->setItem(row, kVerdict, verdict);
        m_table->setItem(row, kRa, colourRenderingItem(result->colourRendering));
        m_table->setItem(row, kUgr, glareItem(result->glare));
      } else {
        for (int c : {kEm, kEmin, kU0, kRa, kUgr})
          m_table->setItem(row, c, readOnly(QStringLiteral("–")));
        auto* verdict = readOnly(analysis ? QString() : tr("not analysed"));
        verdict->setBackground(kStale);
        m_table->setItem(row, kVerdict, verdict);
      }
    }
  }
  if (current >= 0 && current < m_table->rowCount()) m_table->selectRow(current);
  m_filling = false;
}

void RoomsPanel::selectRoom(int room) {
  if (room < 0 || room >= m_table->rowCount() || room == m_table->currentRow()) return;
  m_filling = true;
  m_table->selectRow(room);
  m_table->scrollToItem(m_table->item(room, kName));
  m_filling = false;
}

void RoomsPanel::onItemChanged(QTableWidgetItem* item) {
  if (m_filling || !m_study) return;
  const int column = item->column();
  if (column != kTargetEm && column != kTargetU0) return;
  const int row = item->row();
  const RoomCalculation& calc = m_study->scene().rooms[static_cast<std::size_t>(row)].calculation;
  std::optional<double> em = calc.targetIlluminance, u0 = calc.targetUniformity;
  const QString text = item->text().trimmed();
  std::optional<double> value;
  if (!text.isEmpty()) {
    bool ok = false;
    const double v = text.toDouble(&ok);
    const double highest = column == kTargetEm ? 1e5 : 1;
    if (!ok || !(v >= 0) || v > highest) {
      emit invalidInput(
          tr("Room %1: \"%2\" is not a %3 between 0 and %4")
              .arg(m_table->item(row, kName)->text(), text,
                   column == kTargetEm ? tr("maintained illuminance in lx") : tr("uniformity"))
              .arg(highest));
      refresh();
      return;
    }
    value = v;
  }
  if (column == kTargetEm)
    em = value;
  else
    u0 = value;
  emit targetEdited(row, em, u0);
}

}  // namespace luxplan::gui
