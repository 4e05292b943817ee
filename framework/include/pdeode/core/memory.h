#pragma once
/// @file
/// A request that would not fit in memory is refused before it allocates, with the estimate:
/// on Linux an allocation beyond what is free does not fail, the out-of-memory killer ends the
/// process (or a neighbour) later. The estimates are measured costs per grid node, stated where
/// they are used.

#include <string>

namespace pdeode {

/// The memory this machine can still give without swapping (MemAvailable of /proc/meminfo), in
/// bytes; 0 when unknown.
double AvailableMemoryBytes();

/// @throws InputError "<what>: needs about X GB (<basis>); this machine has Y GB available"
///         when `bytes` exceeds what is available (nothing is checked when that is unknown).
void RefuseBeyondMemory(double bytes, const std::string& what, const std::string& basis);

}  // namespace pdeode
