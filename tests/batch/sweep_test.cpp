// The sweep section: grid and zip expansion, ranges, values that are lists, stable run ids, and
// every malformed sweep refused at its file:line:column with the key path.
#include "pdeode/batch/sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "pdeode/batch/canonical_yaml.h"
#include "pdeode/batch/run_id.h"
#include "pdeode/core/error.h"

using ::testing::AllOf;
using ::testing::HasSubstr;

namespace pdeode::batch {
namespace {

Sweep Expand(const std::string& text) {
  return ExpandSweep(ScenarioNode::LoadString(text, "sweep.yaml").Required("sweep"));
}

std::string ErrorOf(const std::string& text) {
  try {
    Expand(text);
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

/// The values of one run, as `key=value` strings.
std::vector<std::string> Values(const SweepRun& run) {
  std::vector<std::string> values;
  for (const auto& assignment : run.assignments) values.push_back(assignment.Override());
  return values;
}

TEST(Sweep, GridIsTheProductWithTheFirstKeySlowest) {
  const Sweep sweep = Expand(
      "sweep:\n"
      "  mode: grid\n"
      "  values:\n"
      "    pde.parameters.length: [1.0, 2.0, 3.0]\n"
      "    simulation.t_end: [5, 10]\n");
  EXPECT_EQ(sweep.mode, SweepMode::kGrid);
  EXPECT_EQ(sweep.key_paths, (std::vector<std::string>{"pde.parameters.length", "simulation.t_end"}));
  ASSERT_EQ(sweep.runs.size(), 6u);
  EXPECT_EQ(Values(sweep.runs[0]),
            (std::vector<std::string>{"pde.parameters.length=1.0", "simulation.t_end=5"}));
  EXPECT_EQ(Values(sweep.runs[1]),
            (std::vector<std::string>{"pde.parameters.length=1.0", "simulation.t_end=10"}));
  EXPECT_EQ(Values(sweep.runs[5]),
            (std::vector<std::string>{"pde.parameters.length=3.0", "simulation.t_end=10"}));
  std::set<std::string> ids;
  for (const auto& run : sweep.runs) ids.insert(run.id);
  EXPECT_EQ(ids.size(), 6u);
}

TEST(Sweep, GridIsTheDefaultMode) {
  EXPECT_EQ(Expand("sweep:\n  values:\n    a.b: [1, 2]\n    a.c: [3, 4]\n").runs.size(), 4u);
}

TEST(Sweep, ZipTakesTheIthValueOfEveryKey) {
  const Sweep sweep = Expand(
      "sweep:\n"
      "  mode: zip\n"
      "  values:\n"
      "    pde.parameters.a: [1, 2, 3]\n"
      "    design.controller.poles: [[-1, -2], [-2, -3], [-3, -4]]\n");
  ASSERT_EQ(sweep.runs.size(), 3u);
  EXPECT_EQ(Values(sweep.runs[1]),
            (std::vector<std::string>{"pde.parameters.a=2", "design.controller.poles=[-2, -3]"}));
}

TEST(Sweep, ValuesMayBeListsAndMapsInCanonicalFlowForm) {
  const Sweep sweep = Expand(
      "sweep:\n"
      "  values:\n"
      "    design.controller:\n"
      "      - poles: [-1, [-2, 1],   [-2, -1]]   # a comment\n"
      "      - {lqr: {R: [[1]], Q: [[1, 0], [0, 1]]}}\n"
      "    simulation.disturbance: [[\"sin(5*t)\"], ['0.1, 2']]\n");
  ASSERT_EQ(sweep.runs.size(), 4u);
  EXPECT_EQ(sweep.runs[0].assignments[0].value, "{poles: [-1, [-2, 1], [-2, -1]]}");
  EXPECT_EQ(sweep.runs[2].assignments[0].value, "{lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}}");  // keys sorted
  EXPECT_EQ(sweep.runs[0].assignments[1].value, "[sin(5*t)]");
  EXPECT_EQ(sweep.runs[1].assignments[1].value, "[\"0.1, 2\"]");  // quoted: it holds a comma
  // The canonical text reads back as the same value.
  const auto reread = ScenarioNode::LoadString("v: " + sweep.runs[1].assignments[1].value, "x.yaml");
  EXPECT_EQ(reread.Required("v").Elements()[0].AsString(), "0.1, 2");
}

TEST(Sweep, RangesByCountAndByStep) {
  const Sweep sweep = Expand(
      "sweep:\n"
      "  mode: zip\n"
      "  values:\n"
      "    a.count: {from: 1, to: 2, count: 4}\n"
      "    a.step: {from: 0, to: 0.3, step: 0.1}\n"
      "    a.down: {from: 200, to: 50, step: -50}\n");
  ASSERT_EQ(sweep.runs.size(), 4u);
  const std::vector<std::vector<std::string>> expected = {
      {"a.count=1", "a.step=0", "a.down=200"},
      {"a.count=1.33333333333", "a.step=0.1", "a.down=150"},  // 12 significant digits
      {"a.count=1.66666666667", "a.step=0.2", "a.down=100"},
      {"a.count=2", "a.step=0.3", "a.down=50"}};  // 0.1 * 3 is written 0.3, and `to` is reached
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(Values(sweep.runs[i]), expected[i]) << "run " << i;
  EXPECT_EQ(Expand("sweep:\n  values:\n    a.b: {from: 1.5, to: 1.5, count: 1}\n").runs.size(), 1u);
  EXPECT_EQ(
      Expand("sweep:\n  values:\n    a.b: {from: 1e-8, to: 1e-6, count: 3}\n").runs[0].assignments[0].value,
      "1e-08");
}

TEST(Sweep, IdsAreStableAcrossKeyOrderAndMachines) {
  const Sweep one =
      Expand("sweep:\n  values:\n    pde.parameters.length: [1.5]\n    simulation.t_end: [10]\n");
  const Sweep two =
      Expand("sweep:\n  values:\n    simulation.t_end: [10]\n    pde.parameters.length: [1.5]\n");
  EXPECT_EQ(one.runs[0].id, two.runs[0].id);
  // A fixed value: the id must not change between builds, compilers or machines (it names the
  // files a rerun looks for). The hash part is FNV-1a 64 of
  // "pde.parameters.length=1.5\nsimulation.t_end=10\n" without its low 16 bits, computed
  // independently (Python).
  EXPECT_EQ(one.runs[0].id, "length=1.5_t_end=10__ef27274412d9");
  EXPECT_NE(one.runs[0].id,
            Expand("sweep:\n  values:\n    pde.parameters.length: [1.25]\n    simulation.t_end: [10]\n")
                .runs[0]
                .id);
  // Lists become file-name safe in the readable part.
  EXPECT_EQ(Expand("sweep:\n  values:\n    design.controller.poles: [[-1, -2.5]]\n").runs[0].id.substr(0, 15),
            "poles=-1,-2.5__");
}

TEST(Sweep, Fnv1aMatchesThePublishedTestVectors) {
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(Sweep, ErrorsNameTheFileLineAndKey) {
  struct Case {
    std::string text;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"sweep:\n  values:\n    a.b: 3\n",
       {"sweep.yaml:3:10", "sweep.values.a.b", "expected a list of values"}},
      {"sweep:\n  values:\n    a.b: []\n", {"sweep.yaml:3:10", "expected at least one value"}},
      {"sweep:\n  modes: grid\n  values:\n    a.b: [1]\n", {"sweep.yaml:2", "modes"}},
      {"sweep:\n  mode: diagonal\n  values:\n    a.b: [1]\n",
       {"sweep.yaml:2:9", "sweep.mode", "grid", "zip"}},
      {"sweep:\n  mode: grid\n", {"sweep.yaml:2:3", "values"}},
      {"sweep:\n  values: {}\n", {"sweep.yaml:2:11", "at least one swept key path"}},
      {"sweep:\n  values:\n    a.b: {from: 0, to: 1, count: 3, step: 0.5}\n",
       {"sweep.yaml:3:10", "exactly one of 'count' and 'step'"}},
      {"sweep:\n  values:\n    a.b: {from: 0, to: 1}\n", {"sweep.yaml:3:10", "exactly one of"}},
      {"sweep:\n  values:\n    a.b: {from: 0, to: 1, step: -0.5}\n",
       {"sweep.yaml:3:33", "never goes from 0 to 1"}},
      {"sweep:\n  values:\n    a.b: {from: 0, to: 1, step: 0}\n", {"sweep.yaml:3", "non-zero step"}},
      {"sweep:\n  values:\n    a.b: {from: 0, to: 1, count: 0}\n", {"sweep.yaml:3", "count of at least 1"}},
      {"sweep:\n  values:\n    a.b: {from: 0, to: 1, count: 1}\n", {"sweep.yaml:3", "from == to"}},
      {"sweep:\n  values:\n    a.b: {from: 0, upto: 1, count: 2}\n", {"sweep.yaml:3", "upto"}},
      {"sweep:\n  values:\n    a.b: {from: x, to: 1, count: 2}\n", {"sweep.yaml:3", "sweep.values.a.b.from"}},
      {"sweep:\n  values:\n    pde.parameters: [{a: 1}]\n    pde.parameters.a: [2]\n",
       {"sweep.yaml:4:23", "overlaps the swept key 'pde.parameters' (sweep.yaml:3"}},
      {"sweep:\n  values:\n    sweep.mode: [zip]\n",
       {"sweep.yaml:3", "sweep section is not a scenario value"}},
      {"sweep:\n  values:\n    a..b: [1]\n", {"sweep.yaml:3", "expected a key path"}},
      {"sweep:\n  values:\n    \"a=b\": [1]\n", {"sweep.yaml:3", "expected a key path"}},
      {"sweep:\n  mode: zip\n  values:\n    a.b: [1, 2, 3]\n    a.c: [1, 2]\n",
       {"sweep.yaml:5:10",
        "zip needs equally many values for every key: 2 here, 3 for 'a.b' (sweep.yaml:4:10)"}},
      {"sweep:\n  values:\n    a.b: [1, 2, 1]\n", {"sweep.yaml:3", "runs 1 and 3 are the same run (a.b=1)"}},
      {"sweep:\n  values:\n    a.b: {from: 0, to: 1, count: 1000}\n    a.c: {from: 0, to: 1, count: 1001}\n",
       {"sweep.yaml:3:5", "more than 1000000 runs"}},
  };
  for (const auto& c : cases) {
    const std::string error = ErrorOf(c.text);
    for (const auto& part : c.expected) EXPECT_THAT(error, HasSubstr(part)) << c.text;
  }
}

TEST(CanonicalYaml, DocumentMarkersAreQuotedAndReadBackAsTheString) {
  // Plain, "..." ends a YAML document and "---" starts one: a swept name '...' would reach the
  // run's --set as nothing.
  for (const std::string text : {"...", "---", "...x", "--- a"}) {
    const std::string flow = FlowScalar(text);
    EXPECT_EQ(flow.front(), '"') << text;
    EXPECT_EQ(ScenarioNode::LoadString("v: " + flow, "x.yaml").Required("v").AsString(), text);
  }
  EXPECT_EQ(FlowScalar("-1.5"), "-1.5");  // numbers stay plain
}

// A quoted "null" in a sweep is the string null; written plain into the run's override it became
// YAML's null and the run never saw the string. A plain null stays null (~).
TEST(CanonicalYaml, AQuotedNullStaysTheStringAndAPlainOneStaysNull) {
  const auto root = ScenarioNode::LoadString("v: [\"null\", 'Null', NULL, null]\n", "x.yaml");
  const auto values = root.Required("v").Elements();
  for (int i = 0; i < 2; ++i) {
    const std::string flow = CanonicalYaml(values[static_cast<std::size_t>(i)]);
    EXPECT_EQ(flow.front(), '"') << flow;
    const auto reread = ScenarioNode::LoadString("w: " + flow, "y.yaml").Required("w");
    EXPECT_FALSE(reread.IsNull()) << flow;
    EXPECT_EQ(reread.AsString(), i == 0 ? "null" : "Null");
  }
  EXPECT_EQ(CanonicalYaml(values[2]), "~");
  EXPECT_EQ(CanonicalYaml(values[3]), "~");
}

TEST(CanonicalYaml, IgnoresLayoutCommentsAndKeyOrderAndCanSkipAKey) {
  const auto one =
      ScenarioNode::LoadString("b: [1,   2]  # note\na: {y: 1, x: 'q'}\nsweep: {values: {}}\n", "one.yaml");
  const auto two = ScenarioNode::LoadString("a:\n  x: q\n  y: 1\nb:\n  - 1\n  - 2\n", "two.yaml");
  EXPECT_EQ(CanonicalYaml(one, "sweep"), CanonicalYaml(two));
  EXPECT_EQ(CanonicalYaml(two), "{a: {x: q, y: 1}, b: [1, 2]}");
  EXPECT_NE(CanonicalYaml(one), CanonicalYaml(two));  // the sweep counts unless skipped
}

}  // namespace
}  // namespace pdeode::batch
