// SPDX-License-Identifier: MIT
// Undoable edits of a study: luminaire moves, additions, deletions, a design's layout, room
// targets. Each calls `changed` after it is done or undone, so the window refreshes.
#pragma once

#include <QUndoCommand>
#include <functional>
#include <optional>
#include <vector>

#include "luxplan/study/study.h"

namespace luxplan::gui {

using Changed = std::function<void()>;

class MoveLuminaireCommand : public QUndoCommand {
 public:
  MoveLuminaireCommand(study::Study& study, std::size_t index, const Vec3& to, Changed changed);
  void redo() override;
  void undo() override;

 private:
  study::Study& m_study;
  std::size_t m_index;
  Vec3 m_from, m_to;
  Changed m_changed;
};

class AddLuminaireCommand : public QUndoCommand {
 public:
  AddLuminaireCommand(study::Study& study, Luminaire luminaire, Changed changed);
  void redo() override;
  void undo() override;

 private:
  study::Study& m_study;
  Luminaire m_luminaire;
  std::size_t m_index;
  Changed m_changed;
};

class RemoveLuminaireCommand : public QUndoCommand {
 public:
  RemoveLuminaireCommand(study::Study& study, std::size_t index, Changed changed);
  void redo() override;
  void undo() override;

 private:
  study::Study& m_study;
  std::size_t m_index;
  Luminaire m_luminaire;
  Changed m_changed;
};

/// Replaces every luminaire (a design's layout).
class SetLayoutCommand : public QUndoCommand {
 public:
  SetLayoutCommand(study::Study& study, std::vector<Luminaire> layout, const QString& text,
                   Changed changed);
  void redo() override;
  void undo() override;

 private:
  study::Study& m_study;
  std::vector<Luminaire> m_before, m_after;
  Changed m_changed;
};

class SetRoomTargetCommand : public QUndoCommand {
 public:
  SetRoomTargetCommand(study::Study& study, std::size_t room, std::optional<double> illuminance,
                       std::optional<double> uniformity, Changed changed);
  void redo() override;
  void undo() override;

 private:
  study::Study& m_study;
  std::size_t m_room;
  std::optional<double> m_oldEm, m_oldU0, m_newEm, m_newU0;
  Changed m_changed;
};

}  // namespace luxplan::gui
