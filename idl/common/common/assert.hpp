// SWARM_ASSERT: invariant checks on indices and states. On in debug and test
// builds (SWARM_ASSERTS defined, or NDEBUG not defined); compiled out in release.
// A failed check prints the condition, file and line, and aborts.
#pragma once

#include <cstdio>
#include <cstdlib>

#if defined(SWARM_ASSERTS) || !defined(NDEBUG)
#define SWARM_ASSERT(cond)                                                                       \
  do {                                                                                           \
    if (!(cond)) {                                                                               \
      std::fprintf(stderr, "SWARM_ASSERT failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__);     \
      std::abort();                                                                              \
    }                                                                                            \
  } while (false)
#else
#define SWARM_ASSERT(cond) \
  do {                     \
    (void)sizeof(cond);    \
  } while (false)
#endif
