// SPDX-License-Identifier: MIT
// Checks of luxplan's own invariants (after pbrt-v4's util/check.h). A failed check is a bug in
// luxplan, never a fault of the user's files: those are luxplan::Error (error.h).
//
//   LUXPLAN_CHECK(cond)                       always on
//   LUXPLAN_CHECK_EQ(a, b), _NE, _LT, _LE, _GT, _GE   always on; the message shows both values
//   LUXPLAN_CHECK_MSG(cond, message)          always on, with a message (a std::string)
//   LUXPLAN_DCHECK(cond), LUXPLAN_DCHECK_EQ(a, b), ...   only in builds without NDEBUG (dev,
//                                             dev-asan): for checks inside the inner loops
//
// A failed check prints "luxplan: internal error: check failed at FILE:LINE: EXPRESSION" (with
// the values or the message) to stderr and ends the process with exit status 1, without
// unwinding: the state is broken, and outputs are written atomically, so nothing half-written
// is left under an output's name.
#pragma once

#include <sstream>
#include <string>

namespace luxplan::detail {

[[noreturn]] void checkFailed(const char* expression, const char* file, int line,
                              const std::string& detail = {});

/// "a = 3, b = 4": the operands of a failed comparison, streamed as `<<` writes them.
template <typename A, typename B>
[[noreturn]] void comparisonFailed(const char* expression, const char* file, int line,
                                   const char* nameA, const A& a, const char* nameB, const B& b) {
  std::ostringstream values;
  values << nameA << " = " << a << ", " << nameB << " = " << b;
  checkFailed(expression, file, line, values.str());
}

}  // namespace luxplan::detail

#define LUXPLAN_CHECK(cond) \
  ((cond) ? static_cast<void>(0) : ::luxplan::detail::checkFailed(#cond, __FILE__, __LINE__))

#define LUXPLAN_CHECK_MSG(cond, message) \
  ((cond) ? static_cast<void>(0)         \
          : ::luxplan::detail::checkFailed(#cond, __FILE__, __LINE__, (message)))

// The operands are evaluated once each.
#define LUXPLAN_CHECK_OP_(a, b, op)                                                  \
  do {                                                                               \
    const auto& luxplanCheckA_ = (a);                                                \
    const auto& luxplanCheckB_ = (b);                                                \
    if (!(luxplanCheckA_ op luxplanCheckB_))                                         \
      ::luxplan::detail::comparisonFailed(#a " " #op " " #b, __FILE__, __LINE__, #a, \
                                          luxplanCheckA_, #b, luxplanCheckB_);       \
  } while (false)

#define LUXPLAN_CHECK_EQ(a, b) LUXPLAN_CHECK_OP_(a, b, ==)
#define LUXPLAN_CHECK_NE(a, b) LUXPLAN_CHECK_OP_(a, b, !=)
#define LUXPLAN_CHECK_LT(a, b) LUXPLAN_CHECK_OP_(a, b, <)
#define LUXPLAN_CHECK_LE(a, b) LUXPLAN_CHECK_OP_(a, b, <=)
#define LUXPLAN_CHECK_GT(a, b) LUXPLAN_CHECK_OP_(a, b, >)
#define LUXPLAN_CHECK_GE(a, b) LUXPLAN_CHECK_OP_(a, b, >=)

#ifdef NDEBUG
// Compiled out; the operands are still parsed (and must compile) but never evaluated.
#define LUXPLAN_DCHECK(cond) static_cast<void>(sizeof(static_cast<bool>(cond)))
#define LUXPLAN_DCHECK_OP_(a, b, op) static_cast<void>(sizeof((a)op(b)))
#else
#define LUXPLAN_DCHECK(cond) LUXPLAN_CHECK(cond)
#define LUXPLAN_DCHECK_OP_(a, b, op) LUXPLAN_CHECK_OP_(a, b, op)
#endif
#define LUXPLAN_DCHECK_EQ(a, b) LUXPLAN_DCHECK_OP_(a, b, ==)
#define LUXPLAN_DCHECK_NE(a, b) LUXPLAN_DCHECK_OP_(a, b, !=)
#define LUXPLAN_DCHECK_LT(a, b) LUXPLAN_DCHECK_OP_(a, b, <)
#define LUXPLAN_DCHECK_LE(a, b) LUXPLAN_DCHECK_OP_(a, b, <=)
#define LUXPLAN_DCHECK_GT(a, b) LUXPLAN_DCHECK_OP_(a, b, >)
#define LUXPLAN_DCHECK_GE(a, b) LUXPLAN_DCHECK_OP_(a, b, >=)
