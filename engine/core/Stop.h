// A request to stop, from a signal handler or another thread, that the
// engine's long builds honour: the optical network's frequencies and paths,
// a seismic design, a continuous group's exact hold. A front end that
// catches SIGINT/SIGTERM/SIGHUP calls RequestStop from its handler (the flag
// is a lock-free atomic, safe there); the builds call ThrowIfStopRequested,
// which throws StopRequested for the front end to word.
#pragma once

#include <exception>

namespace e2e {

// The first signal asked for is kept; 0 clears it.
void RequestStop(int signo);
void ClearStopRequest();
// The signal asked for, or 0.
int StopRequestedBy();

struct StopRequested : std::exception {
  explicit StopRequested(int s) : signo(s) {}
  const char* what() const noexcept override { return "stopped while building the model"; }
  int signo;
};

inline void ThrowIfStopRequested() {
  if (const int s = StopRequestedBy()) throw StopRequested(s);
}

}  // namespace e2e
