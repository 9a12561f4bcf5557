// SPDX-License-Identifier: MIT
// A part of the building (`--storey`, `--rooms`): which rooms a selection takes, and the errors
// that name the model, the setting and the names it has (and no CLI flag: the CLI adds those).
#include "luxplan/study/room_selection.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "luxplan/core/setting.h"

namespace {

using luxplan::Room;
using luxplan::Scene;
using luxplan::study::RoomSelection;
using luxplan::study::selectRooms;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Two storeys: 0.01 and 0.02 on the ground floor, 1.01 and 1.02 above, and a stair hall on each
// storey with the same name.
Scene twoStoreys() {
  Scene scene;
  scene.storeys = {{"Ground floor", 0.0, 3.0}, {"First floor", 3.0, 3.0}, {"Roof", 6.0, 0.0}};
  auto room = [&](const std::string& name, const std::string& longName, const std::string& storey,
                  double z) {
    Room r;
    r.name = name;
    r.longName = longName;
    r.guid = "guid-" + name;
    r.storey = storey;
    r.footprint = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
    r.floorZ = z;
    r.height = 2.7;
    scene.rooms.push_back(r);
  };
  room("0.01", "Office", "Ground floor", 0.0);
  room("0.02", "Meeting", "Ground floor", 0.0);
  room("Stair", "", "Ground floor", 0.0);
  room("1.01", "Office", "First floor", 3.0);
  room("1.02", "", "First floor", 3.0);
  room("Stair", "", "First floor", 3.0);
  return scene;
}

TEST(RoomSelection, StoreysAndNamesTakeTheirUnion) {
  const Scene scene = twoStoreys();
  EXPECT_TRUE(selectRooms(scene, {}, "m.ifc").empty());
  EXPECT_THAT(selectRooms(scene, {{"First floor"}, {}}, "m.ifc"), ElementsAre(3, 4, 5));
  // By name, label ("0.01 Office") and GlobalId; a name on two storeys takes both rooms.
  EXPECT_THAT(selectRooms(scene, {{}, {"0.01 Office", "guid-0.02"}}, "m.ifc"), ElementsAre(0, 1));
  EXPECT_THAT(selectRooms(scene, {{}, {"Stair"}}, "m.ifc"), ElementsAre(2, 5));
  EXPECT_THAT(selectRooms(scene, {{"Ground floor"}, {"1.02", "0.01"}}, "m.ifc"),
              ElementsAre(0, 1, 2, 4));
  const RoomSelection selection{{"First floor"}, {"0.02"}};
  EXPECT_EQ(luxplan::study::describe(scene, selection, selectRooms(scene, selection, "m.ifc")),
            "storey First floor and room 0.02 (4 of 6 rooms)");
  EXPECT_THAT(luxplan::study::roomMask(scene, {1, 4}), ElementsAre(0, 1, 0, 0, 1, 0));
}

TEST(RoomSelection, UnknownNamesAreErrorsThatListTheModelsNames) {
  const Scene scene = twoStoreys();
  try {
    selectRooms(scene, {{"Second floor"}, {}}, "office.ifc");
    FAIL() << "no error";
  } catch (const luxplan::SettingError& e) {
    EXPECT_EQ(e.setting(), luxplan::Setting::Storey);
    EXPECT_THAT(e.what(),
                ::testing::StartsWith(
                    "storey: no storey \"Second floor\" in office.ifc; its storeys are "));
    EXPECT_THAT(e.what(), HasSubstr("\"First floor\", \"Ground floor\", \"Roof\""));
  }
  try {
    selectRooms(scene, {{"Roof"}, {}}, "office.ifc");
    FAIL() << "no error";
  } catch (const luxplan::SettingError& e) {
    EXPECT_EQ(e.setting(), luxplan::Setting::Storey);
    EXPECT_THAT(e.what(), HasSubstr("storey \"Roof\" of office.ifc has no rooms"));
  }
  try {
    selectRooms(scene, {{}, {"0.03"}}, "office.ifc");
    FAIL() << "no error";
  } catch (const luxplan::SettingError& e) {
    EXPECT_EQ(e.setting(), luxplan::Setting::Rooms);
    EXPECT_THAT(e.what(), HasSubstr("rooms: no room \"0.03\" in office.ifc"));
    EXPECT_THAT(
        e.what(),
        HasSubstr("\"0.01 Office\", \"0.02 Meeting\", \"1.01 Office\", \"1.02\", \"Stair\""));
  }
}

TEST(RoomSelection, LongListsOfNamesAreCut) {
  Scene scene;
  for (int i = 0; i < 20; ++i) {
    Room r;
    r.name = "R" + std::to_string(100 + i);
    scene.rooms.push_back(r);
  }
  try {
    selectRooms(scene, {{}, {"R999"}}, "big.ifc");
    FAIL() << "no error";
  } catch (const luxplan::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("\"R111\" and 8 more (luxplan info lists them)"));
  }
}

}  // namespace
