// Lowering the calling thread's scheduling priority, for work that should yield to request
// threads (the server's learners and its renderers). Linux schedules threads individually, so
// this changes the calling thread only; threads it creates afterwards inherit the priority
// (llvmpipe's, for an OSMesa context made on it).
#pragma once

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace rulelab {

// One past the lowest nice value: Linux's SCHED_IDLE class. The thread runs only on a core
// nothing else of its autogroup wants, and any thread that wakes preempts it at once.
inline constexpr int kIdlePriority = 20;

// `nice` in [1, 19] lowers the thread to that nice value, kIdlePriority puts it in SCHED_IDLE,
// anything else leaves it as it is. Best effort: a refusal leaves the priority unchanged.
inline void LowerThisThreadsPriority(int nice) {
  if (nice == kIdlePriority) {
    sched_param param{};
    pthread_setschedparam(pthread_self(), SCHED_IDLE, &param);
  } else if (nice > 0 && nice < kIdlePriority) {
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), nice);
  }
}

}  // namespace rulelab
