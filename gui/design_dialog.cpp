// SPDX-License-Identifier: MIT
#include "design_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>

#include "luxplan/photometry/formats.h"

namespace luxplan::gui {

DesignDialog::DesignDialog(QWidget* parent)
    : QDialog(parent),
      m_auto(new QCheckBox(tr("Auto: the fewest that meet every room"), this)),
      m_lights(new QSpinBox(this)),
      m_method(new QComboBox(this)),
      m_mount(new QComboBox(this)),
      m_photometry(new QLineEdit(this)),
      m_iterations(new QSpinBox(this)) {
  setWindowTitle(tr("Design luminaire layout"));
  auto* form = new QFormLayout(this);
  m_auto->setChecked(true);
  m_lights->setRange(1, study::kMostLights);
  m_lights->setValue(10);
  m_lights->setEnabled(false);
  connect(m_auto, &QCheckBox::toggled, m_lights, [this](bool on) { m_lights->setEnabled(!on); });
  form->addRow(tr("Luminaires"), m_auto);
  form->addRow(tr("Number of luminaires"), m_lights);
  m_method->addItem(tr("Coverage-guided annealing (paper)"), "coverage-sa");
  m_method->addItem(tr("Random-mutation annealing"), "random-sa");
  m_method->addItem(tr("Uniform array per room"), "uniform");
  m_method->addItem(tr("Lin et al. 2013 coarse-to-fine NNLS"), "lin2013");
  form->addRow(tr("Method"), m_method);
  m_mount->addItem(tr("Ceiling"), "ceiling");
  m_mount->addItem(tr("Free (anywhere in the room)"), "free");
  m_mount->addItem(tr("Pendant, 0.5 m below the ceiling"), "pendant:0.5");
  form->addRow(tr("Mounting"), m_mount);
  auto* row = new QHBoxLayout();
  m_photometry->setPlaceholderText(tr("the project's first luminaire"));
  auto* browse = new QPushButton(tr("Browse…"), this);
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString file =
        QFileDialog::getOpenFileName(this, tr("Luminaire photometry"), QString(),
                                     QString::fromStdString(photometry::fileDialogFilter()));
    if (!file.isEmpty()) m_photometry->setText(file);
  });
  row->addWidget(m_photometry, 1);
  row->addWidget(browse);
  form->addRow(tr("Luminaire"), row);
  m_iterations->setRange(10, 1000000);
  m_iterations->setValue(1000);
  form->addRow(tr("Annealing iterations"), m_iterations);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  buttons->button(QDialogButtonBox::Ok)->setText(tr("Design"));
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  form->addRow(buttons);
}

study::DesignRequest DesignDialog::request() const {
  study::DesignRequest r;
  if (!m_auto->isChecked()) r.lights = m_lights->value();
  r.method = optimize::parseMethod(m_method->currentData().toString().toStdString());
  r.request.mount = m_mount->currentData().toString().toStdString();
  r.request.photometry = m_photometry->text().trimmed().toStdString();
  r.iterations = m_iterations->value();
  return r;
}

}  // namespace luxplan::gui
