// SPDX-License-Identifier: MIT
#include "luxplan/study/room_selection.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <set>

#include "luxplan/core/error.h"
#include "luxplan/core/setting.h"

namespace luxplan::study {
namespace {

// "A", "B", "C" and 17 more: the names a model has, for an error message.
std::string listed(std::vector<std::string> names) {
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  constexpr std::size_t kShown = 12;
  std::vector<std::string> quoted;
  for (std::size_t i = 0; i < names.size() && i < kShown; ++i)
    quoted.push_back("\"" + names[i] + "\"");
  std::string text = fmt::format("{}", fmt::join(quoted, ", "));
  if (names.size() > kShown)
    text += fmt::format(" and {} more (luxplan info lists them)", names.size() - kShown);
  return text;
}

}  // namespace

std::vector<std::int32_t> selectRooms(const Scene& scene, const RoomSelection& selection,
                                      const std::string& model) {
  std::set<std::int32_t> chosen;
  for (const std::string& storey : selection.storeys) {
    bool holdsRooms = false;
    for (std::size_t r = 0; r < scene.rooms.size(); ++r)
      if (scene.rooms[r].storey == storey) {
        chosen.insert(static_cast<std::int32_t>(r));
        holdsRooms = true;
      }
    if (holdsRooms) continue;
    std::vector<std::string> names;
    for (const Storey& s : scene.storeys) names.push_back(s.name);
    if (std::find(names.begin(), names.end(), storey) != names.end())
      throw SettingError(Setting::Storey,
                         fmt::format("storey \"{}\" of {} has no rooms", storey, model));
    for (const Room& room : scene.rooms)
      if (!room.storey.empty()) names.push_back(room.storey);
    throw SettingError(Setting::Storey,
                       fmt::format("no storey \"{}\" in {}; its storeys are {}", storey, model,
                                   names.empty() ? std::string("none") : listed(names)));
  }
  for (const std::string& name : selection.rooms) {
    bool found = false;
    for (std::size_t r = 0; r < scene.rooms.size(); ++r) {
      const Room& room = scene.rooms[r];
      if (room.name == name || room.label() == name ||
          (!room.longName.empty() && room.longName == name) ||
          (!room.guid.empty() && room.guid == name)) {
        chosen.insert(static_cast<std::int32_t>(r));
        found = true;
      }
    }
    if (!found) {
      std::vector<std::string> names;
      for (const Room& room : scene.rooms) names.push_back(room.label());
      throw SettingError(Setting::Rooms,
                         fmt::format("no room \"{}\" in {}; its rooms are {}", name, model,
                                     names.empty() ? std::string("none") : listed(names)));
    }
  }
  return {chosen.begin(), chosen.end()};
}

std::string describe(const Scene& scene, const RoomSelection& selection,
                     const std::vector<std::int32_t>& rooms) {
  if (selection.all()) return fmt::format("all {} rooms", scene.rooms.size());
  std::vector<std::string> parts;
  if (!selection.storeys.empty())
    parts.push_back(fmt::format("storey{} {}", selection.storeys.size() == 1 ? "" : "s",
                                fmt::join(selection.storeys, ", ")));
  if (!selection.rooms.empty())
    parts.push_back(fmt::format("room{} {}", selection.rooms.size() == 1 ? "" : "s",
                                fmt::join(selection.rooms, ", ")));
  return fmt::format("{} ({} of {} rooms)", fmt::join(parts, " and "), rooms.size(),
                     scene.rooms.size());
}

std::vector<char> roomMask(const Scene& scene, const std::vector<std::int32_t>& rooms) {
  std::vector<char> mask(scene.rooms.size(), rooms.empty() ? 1 : 0);
  for (std::int32_t r : rooms)
    if (r >= 0 && static_cast<std::size_t>(r) < mask.size()) mask[static_cast<std::size_t>(r)] = 1;
  return mask;
}

}  // namespace luxplan::study
