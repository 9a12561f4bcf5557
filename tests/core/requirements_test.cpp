// SPDX-License-Identifier: MIT
// The compiled-in EN 12464-1 table: every row sourced, the rows issue 7 lists at their values.
#include "luxplan/compliance/requirements.h"

#include <gtest/gtest.h>

#include <set>

#include "luxplan/compliance/statistics.h"

namespace luxplan::compliance {
namespace {

TEST(Requirements, EveryRowHasASourceAndPlausibleValues) {
  std::set<std::string> types;
  for (const Requirement& r : requirementsTable()) {
    EXPECT_TRUE(types.insert(r.type).second) << "duplicate type " << r.type;
    EXPECT_FALSE(r.reference.empty()) << r.type;
    EXPECT_FALSE(r.task.empty()) << r.type;
    EXPECT_GT(r.maintainedIlluminance, 0) << r.type;
    EXPECT_GT(r.uniformity, 0) << r.type;
    EXPECT_LT(r.uniformity, 1) << r.type;
    if (r.withinStandard) {
      EXPECT_NE(r.reference.find("EN 12464-1"), std::string::npos) << r.type;
      EXPECT_TRUE(r.ugrLimit && r.colourRendering)
          << r.type << ": rows of the standard give UGR_L and Ra";
    } else {
      EXPECT_FALSE(r.ugrLimit) << r.type;
    }
    if (r.wallIlluminance || r.ceilingIlluminance) {
      EXPECT_FALSE(r.wallCeilingReference.empty()) << r.type;
      EXPECT_TRUE(r.wallCeilingUniformity) << r.type;
    }
  }
}

struct Expected {
  const char* type;
  double em, u0, ugr, ra;
};

TEST(Requirements, OfficeAndTrafficRowsHaveTheStandardsValues) {
  // EN 12464-1:2011 Tables 5.1 and 5.26 (unchanged in 2021 for these tasks).
  const Expected rows[] = {
      {"office", 500, 0.60, 19, 80},     {"office.technical_drawing", 750, 0.70, 16, 80},
      {"conference", 500, 0.60, 19, 80}, {"reception", 300, 0.60, 22, 80},
      {"archive", 200, 0.40, 25, 80},    {"corridor", 100, 0.40, 28, 40},
      {"stairs", 100, 0.40, 25, 40},     {"canteen", 200, 0.40, 22, 80},
      {"rest_room", 100, 0.40, 22, 80},  {"sanitary", 200, 0.40, 25, 80},
      {"classroom", 300, 0.60, 19, 80}};
  for (const Expected& e : rows) {
    const auto r = findRequirement(e.type);
    ASSERT_TRUE(r) << e.type;
    EXPECT_TRUE(r->withinStandard) << e.type;
    EXPECT_DOUBLE_EQ(r->maintainedIlluminance, e.em) << e.type;
    EXPECT_DOUBLE_EQ(r->uniformity, e.u0) << e.type;
    EXPECT_DOUBLE_EQ(r->ugrLimit.value_or(-1), e.ugr) << e.type;
    EXPECT_DOUBLE_EQ(r->colourRendering.value_or(-1), e.ra) << e.type;
  }
}

TEST(Requirements, OfficesAndSchoolsAskForLitWallsAndCeilings) {
  for (const char* type :
       {"office", "office.technical_drawing", "conference", "reception", "archive", "classroom"}) {
    const auto r = findRequirement(type);
    ASSERT_TRUE(r) << type;
    EXPECT_DOUBLE_EQ(r->wallIlluminance.value_or(-1), 75) << type;
    EXPECT_DOUBLE_EQ(r->ceilingIlluminance.value_or(-1), 50) << type;
    EXPECT_DOUBLE_EQ(r->wallCeilingUniformity.value_or(-1), 0.10) << type;
  }
  for (const char* type : {"corridor", "residential.living"})
    EXPECT_FALSE(findRequirement(type)->wallIlluminance);
}

TEST(Requirements, DwellingsAreGuidanceOutsideTheStandard) {
  int residential = 0;
  for (const Requirement& r : requirementsTable())
    if (r.type.rfind("residential.", 0) == 0) {
      ++residential;
      EXPECT_FALSE(r.withinStandard) << r.type;
      EXPECT_NE(r.reference.find("guidance"), std::string::npos) << r.type;
    }
  EXPECT_GE(residential, 5);
}

TEST(Requirements, RoomOverridesReplaceTheTableValues) {
  Room room;
  room.type = "office";
  room.calculation.targetIlluminance = 650;
  room.calculation.targetWallIlluminance = 0;  // 0: walls not checked
  room.calculation.targetCeilingIlluminance = 120;
  const RoomResult r = requirementFor(room);
  EXPECT_DOUBLE_EQ(r.targetIlluminance, 650);
  EXPECT_DOUBLE_EQ(r.targetUniformity, 0.60);
  EXPECT_DOUBLE_EQ(r.targetWallIlluminance, 0);
  EXPECT_DOUBLE_EQ(r.targetCeilingIlluminance, 120);
}

}  // namespace
}  // namespace luxplan::compliance
