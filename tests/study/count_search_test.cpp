// SPDX-License-Identifier: MIT
// The count search of `design --lights auto` on closed-form rooms: a room whose Em grows in
// proportion to its lights, one limited by its uniformity, and the bounds.
#include "count_search.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace luxplan::study::detail {
namespace {

using ::testing::ElementsAre;

struct Trial {
  bool pass = false;
  double em = 0;
  int lights = 0;
};

// A room whose lights at their rated output give `perLight` lx each, and which passes from
// `uniformFrom` lights on by its uniformity: Em is met from ceil(500 / perLight) lights.
auto room(double perLight, int uniformFrom, int& designs) {
  return [=, &designs](int n) {
    ++designs;
    const double em = std::min(500.0, perLight * n);  // outputs dimmed to the target once it is met
    return Trial{em >= 500.0 && n >= uniformFrom, em, n};
  };
}

TEST(CountSearch, ARoomShortOfItsEmGoesToTheCountItsEmAsksFor) {
  // 12 lx a light: 42 lights. From the lumen method's 10 (120 lx): 42 by the secant, then 41
  // fails (492 lx). Stepping one, two, four ... lights from 10 took 11 designs.
  int designs = 0;
  const CountSearch<Trial> s = searchCount<Trial>(10, 1, 48, 500.0, room(12.0, 0, designs));
  EXPECT_EQ(s.lights, 42);
  EXPECT_TRUE(s.best.pass);
  EXPECT_EQ(s.best.lights, 42);
  EXPECT_THAT(s.counts, ElementsAre(10, 42, 41));
  EXPECT_EQ(designs, 3);
}

TEST(CountSearch, ASecantStepThatFallsShortIsFollowedByAnother) {
  // Em a light falling with the count (the lights crowd the room): 30 lights give 300 lx, 50
  // give 480, 53 give 505.6 and 52 497.1; the secant from 30 asks 50, from 50 asks 53.
  int designs = 0;
  auto crowded = [&](int n) {
    ++designs;
    const double em = std::min(500.0, 10.0 * n * (1.0 - 0.002 * (n - 30)));
    return Trial{em >= 500.0, em, n};
  };
  const CountSearch<Trial> s = searchCount<Trial>(30, 1, 200, 500.0, crowded);
  EXPECT_EQ(s.lights, 53);
  EXPECT_THAT(s.counts, ElementsAre(30, 50, 53, 52));
  EXPECT_FALSE(crowded(52).pass);
}

TEST(CountSearch, ARoomShortOfItsUniformityDoublesItsStepsThenBisects) {
  // Em met from 5 lights, U0 from 23 on: 5, 6, 8, 12, 20, 36, then bisection down to 23.
  int designs = 0;
  const CountSearch<Trial> s = searchCount<Trial>(5, 1, 100, 500.0, room(100.0, 23, designs));
  EXPECT_EQ(s.lights, 23);
  EXPECT_THAT(s.counts, ElementsAre(5, 6, 8, 12, 20, 36, 28, 24, 22, 23));
}

TEST(CountSearch, AStartThatPassesIsBisectedDown) {
  // The lumen method over-estimates: 20 pass, 12 is the fewest. Bisection between 0 and 20.
  int designs = 0;
  const CountSearch<Trial> s = searchCount<Trial>(20, 1, 100, 500.0, room(50.0, 12, designs));
  EXPECT_EQ(s.lights, 12);
  EXPECT_THAT(s.counts, ElementsAre(20, 10, 15, 12, 11));
}

TEST(CountSearch, NeverGoesBelowTheLowestNorAboveTheMost) {
  int designs = 0;
  // Passes only from 80 lights; the most allowed is 40: the search stops there, failing.
  const CountSearch<Trial> high = searchCount<Trial>(10, 1, 40, 500.0, room(12.0, 80, designs));
  EXPECT_EQ(high.lights, 40);
  EXPECT_FALSE(high.best.pass);
  EXPECT_EQ(high.counts.back(), 40);
  // A room searched again with no fewer than its 7 lights, which pass: 7 alone.
  const CountSearch<Trial> again = searchCount<Trial>(7, 7, 40, 500.0, room(100.0, 1, designs));
  EXPECT_EQ(again.lights, 7);
  EXPECT_THAT(again.counts, ElementsAre(7));
  // A tiny Em asks for a huge secant step: capped at the most.
  const CountSearch<Trial> dark = searchCount<Trial>(1, 1, 30, 500.0, room(1e-9, 0, designs));
  EXPECT_THAT(dark.counts, ElementsAre(1, 30));
}

}  // namespace
}  // namespace luxplan::study::detail
