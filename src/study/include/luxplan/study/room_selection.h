// SPDX-License-Identifier: MIT
// A part of the building: the rooms of some storeys and some rooms named, which `analyze`,
// `operator` and `design` work on while the whole model still carries the light (`--storey`,
// `--rooms`).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "luxplan/core/scene.h"

namespace luxplan::study {

/// What the user named. Both empty: the whole building.
struct RoomSelection {
  std::vector<std::string> storeys;  ///< storey names (Storey::name, Room::storey)
  std::vector<std::string>
      rooms;  ///< room names: Room::name, Room::label(), long name or IFC GlobalId
  bool all() const { return storeys.empty() && rooms.empty(); }
};

/// The rooms `selection` names, as sorted scene indices: every room of each named storey and
/// every room a name matches (one name may match rooms on several storeys: all are taken).
/// Empty when the selection is all(). Throws luxplan::Error naming `model` (the file), the option
/// and the names the model has when a name matches nothing.
std::vector<std::int32_t> selectRooms(const Scene& scene, const RoomSelection& selection,
                                      const std::string& model);

/// One line for logs and reports: "storey Level 2 (12 of 36 rooms)", "rooms A, B (2 of 36)".
std::string describe(const Scene& scene, const RoomSelection& selection,
                     const std::vector<std::int32_t>& rooms);

/// Membership of the sorted indices `rooms` (empty: every room) as one flag per scene room.
std::vector<char> roomMask(const Scene& scene, const std::vector<std::int32_t>& rooms);

}  // namespace luxplan::study
