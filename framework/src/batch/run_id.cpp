#include "pdeode/batch/run_id.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

namespace pdeode::batch {

namespace {

constexpr std::size_t kPrefixLength = 48;

bool IsPlainFileNameCharacter(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '_' || c == '+' || c == '-';
}

/// `[-0.5, -1]` -> `-0.5,-1`: file-name safe, runs of other characters collapse to one comma.
std::string FileNameSafe(const std::string& value) {
  std::string safe;
  for (const char c : value) {
    if (IsPlainFileNameCharacter(c)) {
      safe += c;
    } else if (!safe.empty() && safe.back() != ',') {
      safe += ',';
    }
  }
  while (!safe.empty() && safe.back() == ',') safe.pop_back();
  return safe;
}

std::string LastKey(const std::string& key_path) {
  const auto dot = key_path.rfind('.');
  return dot == std::string::npos ? key_path : key_path.substr(dot + 1);
}

}  // namespace

std::uint64_t Fnv1a64(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ULL;  // the FNV-1a 64-bit offset basis
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ULL;  // the FNV 64-bit prime
  }
  return hash;
}

std::string StableRunId(std::vector<std::pair<std::string, std::string>> assignments) {
  std::sort(assignments.begin(), assignments.end());
  std::string canonical, prefix;
  for (const auto& [key_path, value] : assignments) {
    canonical += key_path + "=" + value + "\n";
    prefix += (prefix.empty() ? "" : "_") + FileNameSafe(LastKey(key_path)) + "=" + FileNameSafe(value);
  }
  if (prefix.size() > kPrefixLength) prefix.resize(kPrefixLength);
  // 48 bits: a collision within a sweep of 10^5 runs has probability ~2e-5 (and is checked).
  const std::uint64_t hash = Fnv1a64(canonical) >> 16;
  return fmt::format("{}__{:012x}", prefix, hash);
}

}  // namespace pdeode::batch
