#pragma once
// "Did you mean": the known name nearest to a misspelt one, for the errors that list what is
// accepted (scenario keys, plugin parameters).

#include <string>
#include <vector>

namespace pdeode {

/// The number of single-character insertions, deletions, substitutions and adjacent swaps that
/// turn `a` into `b` (optimal string alignment distance).
std::size_t EditDistance(const std::string& a, const std::string& b);

/// " (did you mean 'name'?)" for the one candidate nearest to `word` when it is close enough to
/// be a slip (at most 1 edit for words up to 4 characters, 2 up to 8, then 3) and no other is as
/// near; "" otherwise.
std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace pdeode
