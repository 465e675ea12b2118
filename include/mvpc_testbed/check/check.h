// Programming-error checks that stay on in every build. Release and RelWithDebInfo define
// NDEBUG, which compiles assert() out; a broken invariant must instead stop the process
// at once, saying where and what, rather than compute on (and command a robot from) a
// state the code was never meant to reach. Bad *input* is not a programming error: it is
// refused with a message or logged, never checked with these.
//
//   MVPC_CHECK(plan.speeds.size() == plan.arc_lengths.size());
//   MVPC_CHECK_MSG(n < others.size(), "link to robot " + std::to_string(id) + ", not a neighbour");
//
// On failure: "FILE:LINE: check failed: CONDITION[: MESSAGE]" on stderr, then abort().
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace mvpc::check {

[[noreturn]] inline void fail(const char* file, int line, const char* condition,
                              const std::string& message) {
  std::fprintf(stderr, "%s:%d: check failed: %s%s%s\n", file, line, condition,
               message.empty() ? "" : ": ", message.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace mvpc::check

#define MVPC_CHECK(condition)                                                  \
  do {                                                                         \
    if (!(condition)) ::mvpc::check::fail(__FILE__, __LINE__, #condition, ""); \
  } while (false)

// The message is only built when the check fails.
#define MVPC_CHECK_MSG(condition, message)                                            \
  do {                                                                                \
    if (!(condition)) ::mvpc::check::fail(__FILE__, __LINE__, #condition, (message)); \
  } while (false)
