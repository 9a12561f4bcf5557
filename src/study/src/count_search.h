// SPDX-License-Identifier: MIT
// The count search of `design --lights auto`: the fewest lights with which a room's design
// passes, from a few designs. Internal to the study library; a template over the design, so the
// tests can drive it with closed-form rooms.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace luxplan::study::detail {

template <class Design>
struct CountSearch {
  Design best;  ///< the design at `lights`: the fewest that passed, else the most tried
  int lights = 0;
  std::vector<int> counts;  ///< the counts designed, in order
};

/// The fewest lights in [lowest, most] with which `design(n)` passes, from `from`. A design has
/// `pass` and `em` (its Em, lx; `target` is the Em it must reach).
///
/// Up while it fails: a design short of its Em (its lights at their output) needs about
/// n × target / Em lights, since Em grows with the count, and goes there (a secant step: from
/// 10 lights at 120 lx of 500, 42); one short of U0 alone takes 1, 2, 4, ... more. Then down:
/// from a secant step's count, which is near the fewest, 1, 2, 4, ... fewer until one fails;
/// last, bisection between the most lights known to fail and the fewest known to pass (from
/// `from` when it passed at once: the lumen method's count can be far over). About 2 log2 of
/// the distance from the estimate to the count, whatever the count.
template <class Design, class Make>
CountSearch<Design> searchCount(int from, int lowest, int most, double target, Make&& design) {
  CountSearch<Design> s;
  int n = std::clamp(from, std::max(1, lowest), std::max(1, most));
  int failing = std::max(0, lowest - 1);  // the most lights known to fail (or not allowed)
  s.counts.push_back(n);
  s.best = design(n);
  bool secant = false;  // n is a secant step's estimate of the count
  for (int step = 1; !s.best.pass && n < most;) {
    failing = n;
    int next = n + step;
    if (s.best.em > 0 && s.best.em < target * 0.999) {
      const double estimate = std::ceil(n * target / s.best.em);
      next = estimate < most ? std::max(n + 1, static_cast<int>(estimate)) : most;
      step = 1;
      secant = true;
    } else {
      step *= 2;
      secant = false;
    }
    n = std::min(most, next);
    s.counts.push_back(n);
    s.best = design(n);
  }
  for (int step = 1; secant && s.best.pass && n - 1 > failing; step *= 2) {
    const int fewer = std::max(failing + 1, n - step);
    s.counts.push_back(fewer);
    Design d = design(fewer);
    if (!d.pass) {
      failing = fewer;
      break;
    }
    n = fewer;
    s.best = std::move(d);
  }
  while (s.best.pass && n - 1 > failing) {
    const int middle = failing + (n - failing) / 2;
    s.counts.push_back(middle);
    Design fewer = design(middle);
    if (fewer.pass) {
      n = middle;
      s.best = std::move(fewer);
    } else {
      failing = middle;
    }
  }
  s.lights = n;
  return s;
}

}  // namespace luxplan::study::detail
