#include "firmware_bridge/params/parameter_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

using firmware_bridge::params::ParameterError;
using firmware_bridge::params::ParameterNode;
using ::testing::HasSubstr;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ParameterFile, ReadsPlainAndMetadataValues) {
  auto root = ParameterNode::load_text(
      "mass_kg: {value: 2.355, unit: kg, min: 0.5, max: 3.6, description: m}\n"
      "name: m100\nrotors: [1, 2.5, 3]\n",
      "v.yaml");
  EXPECT_DOUBLE_EQ(root.number("mass_kg"), 2.355);
  EXPECT_EQ(root.text("name"), "m100");
  EXPECT_EQ(root.numbers("rotors", 3), (std::vector<double>{1, 2.5, 3}));
}

TEST(ParameterFile, OutOfRangeNamesFileLineKeyAndRange) {
  auto root = ParameterNode::load_text(
      "vehicle:\n  mass_kg: {value: 9.0, unit: kg, min: 0.5, max: 3.6, description: m}\n",
      "v.yaml");
  const std::string msg = error_of([&] { root.child("vehicle").number("mass_kg"); });
  EXPECT_THAT(msg, HasSubstr("v.yaml:2"));
  EXPECT_THAT(msg, HasSubstr("vehicle.mass_kg"));
  EXPECT_THAT(msg, HasSubstr("[0.5, 3.6]"));
}

TEST(ParameterFile, MissingKeyAndWrongTypeAreReported) {
  auto root = ParameterNode::load_text("a: 1\nb: hello\n", "x.yaml");
  EXPECT_THAT(error_of([&] { root.number("c"); }), HasSubstr("c: missing"));
  const std::string msg = error_of([&] { root.number("b"); });
  EXPECT_THAT(msg, HasSubstr("x.yaml:2"));
  EXPECT_THAT(msg, HasSubstr("expected a finite number, got 'hello'"));
  EXPECT_THAT(error_of([&] { root.numbers("a", 3); }), HasSubstr("a list of 3 numbers"));
}

TEST(ParameterFile, ChoiceListsTheAllowedValues) {
  auto root = ParameterNode::load_text("clock: sideways\n", "s.yaml");
  EXPECT_THAT(error_of([&] {
                root.choice("clock", {"lockstep", "realtime"});
              }),
              HasSubstr("one of lockstep, realtime"));
}

TEST(ParameterFile, SyntaxErrorNamesTheLine) {
  EXPECT_THAT(error_of([] { ParameterNode::load_text("a: 1\nb: [1, 2\nc: 3\n", "bad.yaml"); }),
              HasSubstr("bad.yaml:"));
}

TEST(ParameterFile, IntegerRejectsFractions) {
  auto root = ParameterNode::load_text("n: 2.5\nm: 4\n", "i.yaml");
  EXPECT_EQ(root.integer("m", 0, 10), 4);
  EXPECT_THAT(error_of([&] { root.integer("n", 0, 10); }), HasSubstr("an integer"));
}

// Found by fuzz_parameter_file: a range that is not a number threw
// YAML::BadConversion past ParameterError.
TEST(ParameterFile, ARangeThatIsNotANumberIsAParameterError) {
  auto root =
      ParameterNode::load_text("m: {value: 1, unit: kg, min: one, description: m}\n", "r.yaml");
  const std::string msg = error_of([&] { root.number("m"); });
  EXPECT_THAT(msg, HasSubstr("r.yaml:1: m.min: expected a number"));
}

// What YAML allows and a parameter file must not hold, refused with the line.
TEST(ParameterFile, AliasesDuplicatesAndSecondDocumentsAreRefused) {
  EXPECT_THAT(error_of([] { ParameterNode::load_text("a: &x 1\nb: *x\n", "f.yaml"); }),
              HasSubstr("f.yaml:2: an alias"));
  EXPECT_THAT(error_of([] { ParameterNode::load_text("a: 1\nb: 2\na: 3\n", "f.yaml"); }),
              HasSubstr("f.yaml:3: duplicate key 'a' (first at line 1)"));
  EXPECT_THAT(error_of([] { ParameterNode::load_text("a: 1\n---\na: 2\n", "f.yaml"); }),
              HasSubstr("a second document"));
  EXPECT_THAT(error_of([] {
                ParameterNode::load_text(std::string(40, '[') + std::string(40, ']'), "f.yaml");
              }),
              HasSubstr("nesting deeper than 32"));
  EXPECT_THAT(error_of([] { ParameterNode::load_text("? [a]\n: 1\n", "f.yaml"); }),
              HasSubstr("keys are plain text"));
}

TEST(ParameterFile, UnknownKeysAreNamed) {
  auto root = ParameterNode::load_text("a: 1\nbb: 2\n", "k.yaml");
  EXPECT_NO_THROW(root.expect_keys({"a", "bb"}));
  EXPECT_THAT(error_of([&] {
                root.expect_keys({"a", "b"});
              }),
              HasSubstr("k.yaml:2: bb: unknown key (expected one of a, b)"));
}

}  // namespace
