// What the machine has, for limits that refuse an input rather than let it
// exhaust the machine (a dataset, a sweep member's series).
#pragma once

#include <unistd.h>

namespace e2e {

// Physical memory in bytes.
inline double MachineMemoryBytes() {
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
}

}  // namespace e2e
