#include "pdeode/core/spelling.h"

#include <algorithm>
#include <limits>

namespace pdeode {

std::size_t EditDistance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  // d[i][j]: the distance between a's first i and b's first j characters, row by row.
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t substitution = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + substitution});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  // A key is at most a few dozen characters; a longer word is no slip of one (and stays cheap).
  if (word.empty() || word.size() > 64) return {};
  const std::size_t allowed = word.size() <= 4 ? 1 : word.size() <= 8 ? 2 : 3;
  std::size_t best = std::numeric_limits<std::size_t>::max();
  const std::string* nearest = nullptr;
  bool tie = false;
  for (const auto& candidate : candidates) {
    if (candidate.size() > 64) continue;
    const std::size_t distance = EditDistance(word, candidate);
    if (distance < best) {
      best = distance, nearest = &candidate, tie = false;
    } else if (distance == best) {
      tie = true;
    }
  }
  if (nearest == nullptr || best == 0 || best > allowed || tie) return {};
  return " (did you mean '" + *nearest + "'?)";
}

}  // namespace pdeode
