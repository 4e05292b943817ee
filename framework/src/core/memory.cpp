#include "pdeode/core/memory.h"

#include <fmt/format.h>

#include <fstream>
#include <string>

#include "pdeode/core/error.h"

namespace pdeode {

double AvailableMemoryBytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kilobytes = 0;
  std::string unit;
  while (meminfo >> key >> kilobytes >> unit) {
    if (key == "MemAvailable:") return kilobytes * 1024.0;
  }
  return 0.0;
}

void RefuseBeyondMemory(double bytes, const std::string& what, const std::string& basis) {
  const double available = AvailableMemoryBytes();
  if (available <= 0.0 || bytes <= available) return;
  throw InputError(fmt::format("{}: needs about {:.3g} GB ({}); this machine has {:.3g} GB available", what,
                               bytes / 1e9, basis, available / 1e9));
}

}  // namespace pdeode
