#pragma once
/// @file
/// Internal: one HDF5 chunk of doubles encoded exactly as HDF5's shuffle + deflate filter pipeline
/// would store it, so that it can be compressed off the integrator's thread and written with
/// H5Dwrite_chunk. HDF5 decodes it with its own filters on read.

#include <cstdint>
#include <vector>

namespace pdeode::storage_detail {

/// HDF5's shuffle (H5Z_FILTER_SHUFFLE) for 8-byte elements: byte j of element i goes to
/// position j·n + i; then zlib's compress2 at `level` (H5Z_FILTER_DEFLATE's format).
/// @throws IoError when zlib fails.
std::vector<std::uint8_t> ShuffleDeflate(const std::vector<double>& values, int level);

}  // namespace pdeode::storage_detail
