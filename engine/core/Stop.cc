#include "engine/core/Stop.h"

#include <atomic>

namespace e2e {

namespace {
std::atomic<int> requested{0};
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler sets it");
}  // namespace

void RequestStop(int signo) {
  int none = 0;
  requested.compare_exchange_strong(none, signo);
}

void ClearStopRequest() { requested.store(0); }

int StopRequestedBy() { return requested.load(std::memory_order_relaxed); }

}  // namespace e2e
