// A scenario fuzzer: mutants of the shipped scenarios (byte flips, deleted, duplicated and
// swapped lines, swapped keys, extreme numbers), each run through `pdeode design` with a time
// limit. Every outcome must be exit 0, or exit 2 with exactly one `pdeode: error:` line; a
// signal, a timeout, exit 3 or a multi-line error fails the test and prints the mutant.
//
// The seed is fixed, so a failure reproduces. CI runs two shards of PDEODE_FUZZ_MUTANTS / 2
// mutants (default 100 each); a longer run is
//   PDEODE_FUZZ_MUTANTS=5000 PDEODE_FUZZ_SEED=7 build/release/tests/fuzz/scenario_fuzz_test

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "tests/fuzz/fuzz_util.h"

namespace pdeode::testing {
namespace {

using simulation::testing::ReadText;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  for (char c : text) {
    if (c == '\n') {
      lines.push_back(line);
      line.clear();
    } else {
      line += c;
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  return text;
}

/// One random edit of the kind a typo, a bad merge or a hostile user makes.
std::string Mutate(const std::string& text, std::mt19937& random) {
  const auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(random); };
  std::vector<std::string> lines = Lines(text);
  if (lines.empty()) return text;
  static const char* const kExtremes[] = {"0", "-1", "1e308", "-1e308", "1e-308", "2147483648", "-2147483649",
                                          "1e7", ".nan", ".inf", "99999", "1e-300", "[]", "{}", "~", "\"\"", "x"};
  static const char kBytes[] = "[]{}:-, \t#&*!|>'\"09e.\\";
  switch (pick(7)) {
    case 0: {  // a byte replaced
      std::string mutated = text;
      const std::size_t at = pick(mutated.size());
      mutated[at] = pick(4) == 0 ? static_cast<char>(1 + pick(255)) : kBytes[pick(sizeof kBytes - 1)];
      return mutated;
    }
    case 1: lines.erase(lines.begin() + static_cast<long>(pick(lines.size()))); break;
    case 2: {
      const std::size_t at = pick(lines.size());
      lines.insert(lines.begin() + static_cast<long>(at), lines[at]);
      break;
    }
    case 3: std::swap(lines[pick(lines.size())], lines[pick(lines.size())]); break;
    case 4: {  // two keys swapped, values kept
      const std::size_t a = pick(lines.size()), b = pick(lines.size());
      const auto ca = lines[a].find(':'), cb = lines[b].find(':');
      if (ca != std::string::npos && cb != std::string::npos) {
        const std::string key_a = lines[a].substr(0, ca), key_b = lines[b].substr(0, cb);
        lines[a] = key_b + lines[a].substr(ca);
        lines[b] = key_a + lines[b].substr(cb);
      }
      break;
    }
    default: {  // a number replaced by an extreme value
      static const std::regex number(R"(-?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?)");
      std::vector<std::pair<std::size_t, std::smatch>> found;
      for (std::size_t i = 0; i < lines.size(); ++i) {
        const auto hash = lines[i].find('#');
        const std::string code = lines[i].substr(0, hash);
        for (std::sregex_iterator it(code.begin(), code.end(), number), end; it != end; ++it) found.push_back({i, *it});
      }
      if (found.empty()) break;
      const auto& [line, match] = found[pick(found.size())];
      lines[line].replace(static_cast<std::size_t>(match.position(0)), static_cast<std::size_t>(match.length(0)),
                          kExtremes[pick(sizeof kExtremes / sizeof kExtremes[0])]);
      break;
    }
  }
  return Joined(lines);
}

Outcome Design(const fs::path& scenario, const fs::path& scratch, double limit_seconds) {
  return RunCliWithin({"design", scenario.string()}, scratch, limit_seconds);
}

void RunShard(int shard) {
  std::vector<fs::path> sources;
  for (const auto& entry : fs::directory_iterator(fs::path(PDEODE_SOURCE_DIR) / "scenarios")) {
    if (entry.path().extension() == ".yaml") sources.push_back(entry.path());
  }
  std::sort(sources.begin(), sources.end());
  ASSERT_FALSE(sources.empty());
  const long mutants = EnvOr("PDEODE_FUZZ_MUTANTS", 200) / 2;
  std::mt19937 random(static_cast<unsigned>(EnvOr("PDEODE_FUZZ_SEED", 20261215) * 2 + shard));
  const ScratchDir scratch;
  int accepted = 0, refused = 0;
  for (long i = 0; i < mutants; ++i) {
    const fs::path& source = sources[static_cast<std::size_t>(i) % sources.size()];
    std::string text = ReadText(source);
    const int edits = 1 + static_cast<int>(random() % 3);
    for (int e = 0; e < edits; ++e) text = Mutate(text, random);
    const fs::path mutant = scratch / source.filename();
    std::ofstream(mutant, std::ios::binary) << text;
    const Outcome outcome = Design(mutant, scratch.path(), 120.0);
    const bool clean_refusal = outcome.CleanRefusal();
    if (outcome.exit_code == 0) ++accepted;
    if (clean_refusal) ++refused;
    if (outcome.exit_code != 0 && !clean_refusal) {
      const fs::path kept = fs::temp_directory_path() / ("pdeode-fuzz-failure-" + std::to_string(shard) + "-" +
                                                         std::to_string(i) + ".yaml");
      std::ofstream(kept, std::ios::binary) << text;
      ADD_FAILURE() << "mutant " << i << " of " << source.filename() << " (kept as " << kept << "): "
                    << outcome.Describe()
                    << "\nstderr:\n" << outcome.err;
    }
  }
  std::printf("[fuzz] shard %d: %ld mutants: %d designed, %d refused cleanly\n", shard, mutants, accepted, refused);
}

TEST(ScenarioFuzz, ShardOne) { RunShard(0); }
TEST(ScenarioFuzz, ShardTwo) { RunShard(1); }

}  // namespace
}  // namespace pdeode::testing
