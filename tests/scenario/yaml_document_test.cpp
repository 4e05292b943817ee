// The strict YAML reader: every malformed input gives one message with file:line:column and the
// key path of the offending node.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pdeode/core/error.h"
#include "pdeode/scenario/yaml_document.h"

using ::testing::AllOf;
using ::testing::HasSubstr;

namespace pdeode {
namespace {

ScenarioNode Parse(const std::string& text) { return ScenarioNode::LoadString(text, "bad.yaml"); }

template <typename Action>
std::string ErrorOf(Action action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(YamlDocument, ReadsMatricesVectorsAndScalars) {
  const auto root = Parse(
      "plant:\n"
      "  E: [[0, 1], [-1, 0]]\n"
      "  F: [0, 1]\n"
      "  w0: [1, 1]\n"
      "  name: ex\n"
      "  steps: 12\n"
      "  strict: true\n");
  const auto plant = root.Required("plant");
  plant.ExpectKeys({"E", "F", "w0", "name", "steps", "strict"});
  Eigen::MatrixXd expected_e(2, 2);
  expected_e << 0, 1, -1, 0;
  EXPECT_EQ(plant.Required("E").AsMatrix(2, 2), expected_e);
  EXPECT_EQ(plant.Required("F").AsMatrix(1, 2), Eigen::RowVector2d(0, 1));
  EXPECT_EQ(plant.Required("w0").AsVector(2), Eigen::Vector2d(1, 1));
  EXPECT_EQ(plant.Required("name").AsString(), "ex");
  EXPECT_EQ(plant.Required("steps").AsInteger(), 12);
  EXPECT_TRUE(plant.Required("strict").AsBoolean());
  EXPECT_EQ(plant.Required("E").path(), "plant.E");
  EXPECT_EQ(plant.Required("E").Elements()[1].path(), "plant.E[1]");
}

TEST(YamlDocument, SyntaxErrorNamesLineAndColumn) {
  // An unclosed bracket is reported where it opens (yaml-cpp gives up a line later).
  EXPECT_THAT(ErrorOf([] { Parse("plant:\n  E: [1, 2\n  F: 3\n"); }),
              AllOf(HasSubstr("bad.yaml:2:6:"), HasSubstr("YAML syntax error")));
  EXPECT_THAT(ErrorOf([] { Parse("plant:\n  E: 1\n  F: : 3\n"); }), HasSubstr("bad.yaml:3:"));
}

TEST(YamlDocument, ANulByteIsRefusedAtItsLine) {
  // yaml-cpp itself would read past it inside a comment.
  EXPECT_EQ(ErrorOf([] { Parse(std::string("plant:\n  E: 1  # a\0b\n", 21)); }),
            "bad.yaml:2: contains a NUL byte; a scenario is YAML text");
}

TEST(YamlDocument, UnknownKeyIsAnErrorAtItsLine) {
  const auto root = Parse("plant:\n  E: 1\n  Q: 2\n");
  EXPECT_EQ(ErrorOf([&] { root.Required("plant").ExpectKeys({"E", "F"}); }),
            "bad.yaml:3:3: plant.Q: unknown key; expected one of: E, F");
}

TEST(YamlDocument, DuplicateKeyIsAnError) {
  const auto root = Parse("plant:\n  E: 1\n  E: 2\n");
  EXPECT_THAT(ErrorOf([&] { root.Required("plant").ExpectKeys({"E"}); }),
              AllOf(HasSubstr("bad.yaml:3:3"), HasSubstr("plant.E: duplicate key")));
}

TEST(YamlDocument, MissingRequiredKeyNamesTheParent) {
  const auto root = Parse("plant:\n  E: 1\n");
  EXPECT_EQ(ErrorOf([&] { root.Required("plant").Required("F"); }),
            "bad.yaml:2:3: plant: missing required key 'F'");
  EXPECT_THAT(ErrorOf([&] { root.Required("design"); }), HasSubstr("missing required key 'design'"));
}

TEST(YamlDocument, ScalarWhereAMapIsExpected) {
  const auto root = Parse("plant: 5\n");
  EXPECT_EQ(ErrorOf([&] { root.Required("plant").ExpectKeys({"E"}); }),
            "bad.yaml:1:8: plant: expected a map with keys E, got the scalar '5'");
}

TEST(YamlDocument, TextWhereANumberIsExpected) {
  const auto root = Parse("t_end: ten\n");
  EXPECT_EQ(ErrorOf([&] { root.Required("t_end").AsReal(); }),
            "bad.yaml:1:8: t_end: expected a number, got 'ten'");
}

TEST(YamlDocument, RaggedMatrixNamesTheRow) {
  const auto root = Parse("plant:\n  E: [[1, 2],\n      [3]]\n");
  EXPECT_EQ(ErrorOf([&] { root.Required("plant").Required("E").AsMatrix(); }),
            "bad.yaml:3:7: plant.E[1]: row 2 has 1 entries, expected 2 (rows must have equal "
            "length)");
}

TEST(YamlDocument, WrongMatrixDimensions) {
  const auto root = Parse("E: [[1, 2], [3, 4]]\nF: [[1, 2, 3], [4, 5, 6]]\n");
  EXPECT_EQ(ErrorOf([&] { root.Required("E").AsMatrix(3, 3); }),
            "bad.yaml:1:4: E: has 2 rows, expected 3");
  EXPECT_EQ(ErrorOf([&] { root.Required("F").AsMatrix(2, 2); }),
            "bad.yaml:2:5: F[0]: row 1 has 3 entries, expected 2");
}

TEST(YamlDocument, NonFiniteNumbersAreRefused) {
  const auto root = Parse("a: .inf\nb: [1, nan]\nc: 1e999\n");
  EXPECT_EQ(ErrorOf([&] { root.Required("a").AsReal(); }),
            "bad.yaml:1:4: a: expected a finite number, got '.inf'");
  EXPECT_EQ(ErrorOf([&] { root.Required("b").AsVector(); }),
            "bad.yaml:2:8: b[1]: expected a finite number, got 'nan'");
  EXPECT_EQ(ErrorOf([&] { root.Required("c").AsReal(); }),
            "bad.yaml:3:4: c: expected a finite number, got '1e999'");
}

// A subnormal is a number (strtod flags it with ERANGE too, and it was refused as "not finite");
// a literal that underflows to 0 is refused as what it is.
TEST(YamlDocument, SubnormalNumbersReadAndUnderflowsAreRefused) {
  const auto root = Parse("a: 4e-320\nb: 1e-400\n");
  EXPECT_EQ(root.Required("a").AsReal(), 4e-320);
  EXPECT_EQ(ErrorOf([&] { root.Required("b").AsReal(); }),
            "bad.yaml:2:4: b: '1e-400' is smaller than any double (it would be 0): write 0, or a number of at "
            "least 1e-307");
}

// CR-only line ends (classic Mac OS) are line breaks, as YAML says (yaml-cpp read one long line,
// and the scenario was "empty"); CR LF reads as LF, line numbers unchanged.
TEST(YamlDocument, CrAndCrLfLineEndsAreLineBreaks) {
  for (const char* text : {"a: 1\rb: [2, 3]\rc: x\r", "a: 1\r\nb: [2, 3]\r\nc: x\r\n"}) {
    const auto root = Parse(text);
    EXPECT_EQ(root.Required("a").AsReal(), 1.0);
    EXPECT_EQ(root.Required("b").AsVector().size(), 2);
    EXPECT_EQ(ErrorOf([&] { root.Required("c").AsReal(); }), "bad.yaml:3:4: c: expected a number, got 'x'");
  }
}

// "2" and '2' are strings in YAML (JSON's "2" too), and !!str 2 says so: refused where a number,
// an integer or a boolean is wanted, saying why; YAML's own tags of the kind read.
TEST(YamlDocument, QuotedOrTaggedNumbersAreRefused) {
  const auto root = Parse("a: \"2\"\nb: [1, '2']\nc: !!str 3\nd: !unit 4\ne: \"true\"\nf: !!float 5\ng: !!int 6\n"
                          "h: !!bool false\ni: \"x\"\n");
  EXPECT_EQ(ErrorOf([&] { root.Required("a").AsReal(); }),
            "bad.yaml:1:4: a: expected a number, got the quoted string \"2\" (a quoted scalar is text: write it "
            "without quotes)");
  EXPECT_THAT(ErrorOf([&] { root.Required("b").AsVector(); }), HasSubstr("b[1]: expected a number, got the quoted"));
  EXPECT_EQ(ErrorOf([&] { root.Required("c").AsInteger(); }),
            "bad.yaml:3:4: c: expected an integer, got '3' tagged !!str (leave the tag out)");
  EXPECT_THAT(ErrorOf([&] { root.Required("d").AsReal(); }), HasSubstr("got '4' tagged !unit"));
  EXPECT_THAT(ErrorOf([&] { root.Required("e").AsBoolean(); }), HasSubstr("expected true or false, got the quoted"));
  EXPECT_EQ(root.Required("f").AsReal(), 5.0);
  EXPECT_EQ(root.Required("g").AsInteger(), 6);
  EXPECT_EQ(root.Required("g").AsReal(), 6.0);
  EXPECT_FALSE(root.Required("h").AsBoolean());
  EXPECT_EQ(root.Required("i").AsString(), "x");  // text stays text
}

TEST(YamlDocument, WrongVectorSize) {
  const auto root = Parse("w0: [1, 2, 3]\n");
  EXPECT_EQ(ErrorOf([&] { root.Required("w0").AsVector(2); }),
            "bad.yaml:1:5: w0: has 3 entries, expected 2");
}

TEST(YamlDocument, IntegersBooleansAndChoices) {
  const auto root = Parse("n: 3.5\nflag: yes\nmethod: sylvestr\n");
  EXPECT_EQ(ErrorOf([&] { root.Required("n").AsInteger(); }),
            "bad.yaml:1:4: n: expected an integer, got '3.5'");
  EXPECT_EQ(ErrorOf([&] { root.Required("flag").AsBoolean(); }),
            "bad.yaml:2:7: flag: expected true or false, got 'yes'");
  EXPECT_EQ(ErrorOf([&] { root.Required("method").AsChoice({"sylvester", "backstepping"}); }),
            "bad.yaml:3:9: method: unknown value 'sylvestr'; expected one of: sylvester, "
            "backstepping");
}

TEST(YamlDocument, ParameterMapsMustHoldScalars) {
  const auto root = Parse("parameters:\n  a: 1\n  b: [1, 2]\n");
  EXPECT_EQ(ErrorOf([&] { root.Required("parameters").AsRawParameters(); }),
            "bad.yaml:3:6: parameters.b: expected a single value, got a sequence");
  const auto good = Parse("parameters:\n  a: 1 + x\n").Required("parameters").AsRawParameters();
  EXPECT_EQ(good.at("a").text, "1 + x");
  EXPECT_EQ(good.at("a").location, "bad.yaml:2:6");
}

TEST(YamlDocument, MissingFileIsNamed) {
  EXPECT_EQ(ErrorOf([] { ScenarioNode::LoadFile("/nonexistent/ex.yaml"); }),
            "/nonexistent/ex.yaml: cannot open scenario file");
}

}  // namespace
}  // namespace pdeode
