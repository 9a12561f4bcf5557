// SPDX-License-Identifier: MIT
#include "luminaires_panel.h"

#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "luxplan/photometry/photometry.h"
#include "polar_plot.h"

namespace luxplan::gui {
namespace {

QTableWidgetItem* cell(const QString& text, bool number = false) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  if (number) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return item;
}

QString photometryName(const Luminaire& l) {
  const std::string& name = l.photometry->metadata().name;
  const QString file = QFileInfo(QString::fromStdString(l.photometrySource)).fileName();
  return name.empty() ? file : QStringLiteral("%1 (%2)").arg(QString::fromStdString(name), file);
}

QDoubleSpinBox* coordinate(QWidget* parent) {
  auto* box = new QDoubleSpinBox(parent);
  box->setRange(-1e5, 1e5);
  box->setDecimals(3);
  box->setSingleStep(0.1);
  box->setSuffix(QStringLiteral(" m"));
  return box;
}

}  // namespace

LuminairesPanel::LuminairesPanel(QWidget* parent)
    : QWidget(parent),
      m_table(new QTableWidget(this)),
      m_x(coordinate(this)),
      m_y(coordinate(this)),
      m_z(coordinate(this)),
      m_move(new QPushButton(tr("Move"), this)),
      m_add(new QPushButton(tr("Add from IES/LDT…"), this)),
      m_delete(new QPushButton(tr("Delete"), this)),
      m_plot(new PolarPlot(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(
      new QLabel(tr("<b>Luminaires</b> — drag one in the 3D view, or type its position"), this));
  layout->addWidget(m_table, 5);
  m_table->setColumnCount(kColumnCount);
  m_table->setHorizontalHeaderLabels({tr("Id"), tr("Photometry"), tr("Flux\nlm"), tr("Power\nW"),
                                      tr("x\nm"), tr("y\nm"), tr("z\nm")});
  m_table->verticalHeader()->hide();
  m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
  m_table->setSelectionMode(QAbstractItemView::SingleSelection);
  m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  m_table->horizontalHeader()->setSectionResizeMode(kPhotometry, QHeaderView::Stretch);
  m_table->setWordWrap(false);
  m_table->verticalHeader()->setDefaultSectionSize(fontMetrics().height() + 6);

  auto* edit = new QHBoxLayout();
  for (auto [label, box] : {std::pair{"x", m_x}, std::pair{"y", m_y}, std::pair{"z", m_z}}) {
    edit->addWidget(new QLabel(QString::fromLatin1(label), this));
    edit->addWidget(box, 1);
  }
  edit->addWidget(m_move);
  layout->addLayout(edit);
  auto* buttons = new QHBoxLayout();
  buttons->addWidget(m_add);
  buttons->addWidget(m_delete);
  buttons->addStretch(1);
  layout->addLayout(buttons);
  layout->addWidget(m_plot, 4);

  connect(m_table, &QTableWidget::currentCellChanged, this, [this](int row, int, int, int) {
    showSelected();
    if (!m_filling && row >= 0) emit luminaireSelected(row);
  });
  connect(m_move, &QPushButton::clicked, this, [this] {
    const int index = selectedLuminaire();
    if (index >= 0) emit moveRequested(index, m_x->value(), m_y->value(), m_z->value());
  });
  connect(m_add, &QPushButton::clicked, this, &LuminairesPanel::addRequested);
  connect(m_delete, &QPushButton::clicked, this, [this] {
    const int index = selectedLuminaire();
    if (index >= 0) emit deleteRequested(index);
  });
  showSelected();
}

void LuminairesPanel::setStudy(const study::Study* study) {
  m_study = study;
  refresh();
}

void LuminairesPanel::refresh() {
  m_filling = true;
  const int current = m_table->currentRow();
  m_table->setRowCount(0);
  if (m_study) {
    const auto& luminaires = m_study->scene().luminaires;
    m_table->setRowCount(static_cast<int>(luminaires.size()));
    for (std::size_t j = 0; j < luminaires.size(); ++j) {
      const Luminaire& l = luminaires[j];
      const int row = static_cast<int>(j);
      m_table->setItem(row, kId, cell(QString::fromStdString(l.id)));
      m_table->setItem(row, kPhotometry, cell(photometryName(l)));
      m_table->item(row, kPhotometry)->setToolTip(QString::fromStdString(l.photometrySource));
      m_table->setItem(row, kFlux, cell(QString::number(l.photometry->flux(), 'f', 0), true));
      m_table->setItem(row, kPower,
                       cell(l.powerW > 0 ? QString::number(l.powerW, 'f', 1) : tr("–"), true));
      m_table->setItem(row, kX, cell(QString::number(l.position.x(), 'f', 2), true));
      m_table->setItem(row, kY, cell(QString::number(l.position.y(), 'f', 2), true));
      m_table->setItem(row, kZ, cell(QString::number(l.position.z(), 'f', 2), true));
    }
  }
  if (current >= 0 && current < m_table->rowCount()) m_table->selectRow(current);
  m_filling = false;
  showSelected();
}

int LuminairesPanel::selectedLuminaire() const { return m_table->currentRow(); }

void LuminairesPanel::selectLuminaire(int index) {
  if (index < 0 || index >= m_table->rowCount() || index == m_table->currentRow()) return;
  m_filling = true;
  m_table->selectRow(index);
  m_table->scrollToItem(m_table->item(index, kId));
  m_filling = false;
  showSelected();
}

void LuminairesPanel::showSelected() {
  const int index = selectedLuminaire();
  const bool any =
      m_study && index >= 0 && index < static_cast<int>(m_study->scene().luminaires.size());
  for (QWidget* w :
       {static_cast<QWidget*>(m_x), static_cast<QWidget*>(m_y), static_cast<QWidget*>(m_z),
        static_cast<QWidget*>(m_move), static_cast<QWidget*>(m_delete)})
    w->setEnabled(any);
  m_add->setEnabled(m_study != nullptr);
  if (!any) {
    m_plot->setPhotometry(nullptr, QString());
    return;
  }
  const Luminaire& l = m_study->scene().luminaires[static_cast<std::size_t>(index)];
  m_x->setValue(l.position.x());
  m_y->setValue(l.position.y());
  m_z->setValue(l.position.z());
  m_plot->setPhotometry(l.photometry, QStringLiteral("%1: %2, %3 lm")
                                          .arg(QString::fromStdString(l.id), photometryName(l))
                                          .arg(l.photometry->flux(), 0, 'f', 0));
}

}  // namespace luxplan::gui
