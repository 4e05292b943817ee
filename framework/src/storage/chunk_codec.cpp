#include "chunk_codec.h"

#include <fmt/format.h>
#include <zlib.h>

#include <cstring>

#include "pdeode/core/error.h"

namespace pdeode::storage_detail {

std::vector<std::uint8_t> ShuffleDeflate(const std::vector<double>& values, int level) {
  constexpr std::size_t kSize = sizeof(double);
  const std::size_t n = values.size();
  std::vector<std::uint8_t> shuffled(n * kSize);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(values.data());
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < kSize; ++j) shuffled[j * n + i] = bytes[i * kSize + j];
  }
  uLongf length = compressBound(static_cast<uLong>(shuffled.size()));
  std::vector<std::uint8_t> packed(length);
  const int status = compress2(packed.data(), &length, shuffled.data(), static_cast<uLong>(shuffled.size()), level);
  if (status != Z_OK) throw IoError(fmt::format("zlib compress2 failed (status {})", status));
  packed.resize(length);
  return packed;
}

}  // namespace pdeode::storage_detail
