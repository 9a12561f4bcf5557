// SPDX-License-Identifier: MIT
#include "edit_commands.h"

#include <QCoreApplication>

namespace luxplan::gui {
namespace {

QString tr(const char* text) { return QCoreApplication::translate("EditCommands", text); }

}  // namespace

MoveLuminaireCommand::MoveLuminaireCommand(study::Study& study, std::size_t index, const Vec3& to,
                                           Changed changed)
    : m_study(study),
      m_index(index),
      m_from(study.scene().luminaires.at(index).position),
      m_to(to),
      m_changed(std::move(changed)) {
  setText(tr("Move %1").arg(QString::fromStdString(study.scene().luminaires[index].id)));
}
void MoveLuminaireCommand::redo() {
  m_study.moveLuminaire(m_index, m_to);
  m_changed();
}
void MoveLuminaireCommand::undo() {
  m_study.moveLuminaire(m_index, m_from);
  m_changed();
}

AddLuminaireCommand::AddLuminaireCommand(study::Study& study, Luminaire luminaire, Changed changed)
    : m_study(study),
      m_luminaire(std::move(luminaire)),
      m_index(study.scene().luminaires.size()),
      m_changed(std::move(changed)) {
  setText(tr("Add %1").arg(QString::fromStdString(m_luminaire.id)));
}
void AddLuminaireCommand::redo() {
  m_study.insertLuminaire(m_index, m_luminaire);
  m_changed();
}
void AddLuminaireCommand::undo() {
  m_study.removeLuminaire(m_index);
  m_changed();
}

RemoveLuminaireCommand::RemoveLuminaireCommand(study::Study& study, std::size_t index,
                                               Changed changed)
    : m_study(study),
      m_index(index),
      m_luminaire(study.scene().luminaires.at(index)),
      m_changed(std::move(changed)) {
  setText(tr("Delete %1").arg(QString::fromStdString(m_luminaire.id)));
}
void RemoveLuminaireCommand::redo() {
  m_study.removeLuminaire(m_index);
  m_changed();
}
void RemoveLuminaireCommand::undo() {
  m_study.insertLuminaire(m_index, m_luminaire);
  m_changed();
}

SetLayoutCommand::SetLayoutCommand(study::Study& study, std::vector<Luminaire> layout,
                                   const QString& text, Changed changed)
    : m_study(study),
      m_before(study.scene().luminaires),
      m_after(std::move(layout)),
      m_changed(std::move(changed)) {
  setText(text);
}
void SetLayoutCommand::redo() {
  m_study.setLuminaires(m_after);
  m_changed();
}
void SetLayoutCommand::undo() {
  m_study.setLuminaires(m_before);
  m_changed();
}

SetRoomTargetCommand::SetRoomTargetCommand(study::Study& study, std::size_t room,
                                           std::optional<double> illuminance,
                                           std::optional<double> uniformity, Changed changed)
    : m_study(study),
      m_room(room),
      m_oldEm(study.scene().rooms.at(room).calculation.targetIlluminance),
      m_oldU0(study.scene().rooms.at(room).calculation.targetUniformity),
      m_newEm(illuminance),
      m_newU0(uniformity),
      m_changed(std::move(changed)) {
  setText(tr("Target of %1").arg(QString::fromStdString(study.scene().rooms[room].label())));
}
void SetRoomTargetCommand::redo() {
  m_study.setRoomTarget(m_room, m_newEm, m_newU0);
  m_changed();
}
void SetRoomTargetCommand::undo() {
  m_study.setRoomTarget(m_room, m_oldEm, m_oldU0);
  m_changed();
}

}  // namespace luxplan::gui
