#include "engine/project/json_document.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "engine/core/error.hpp"
#include "engine/project/json_reader.hpp"
#include "engine/project/project.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::errorOf;
using ::testing::HasSubstr;
using json = nlohmann::json;

std::string nested(int depth, const std::string& inner = "") {
  return std::string(static_cast<std::size_t>(depth), '[') + inner + std::string(static_cast<std::size_t>(depth), ']');
}

TEST(JsonDocument, ParsesWhatNlohmannParses) {
  const std::string text = R"({"a": [1, -2, 3.5, 18446744073709551615, true, null, "s\u00e9"], "b": {"c": {}}})";
  EXPECT_EQ(parseJsonDocument(text, "x.json"), json::parse(text));
  EXPECT_EQ(parseJsonDocument("  7 ", "x.json"), json(7));
}

TEST(JsonDocument, NestingUpToTheLimitParsesAndBeyondNamesLineAndColumn) {
  EXPECT_EQ(parseJsonDocument(nested(kMaxJsonNesting), "x.json"), json::parse(nested(kMaxJsonNesting)));
  const std::string deep = "{\"a\":\n  " + nested(kMaxJsonNesting) + "}";  // 257 levels: one object, 256 arrays
  EXPECT_EQ(errorOf([&] { parseJsonDocument(deep, "x.json"); }),
            "x.json:2:" + std::to_string(3 + kMaxJsonNesting - 1) +
                ": JSON nested too deeply: got more than 256 levels of arrays and objects, expected at most 256");
  // Brackets inside strings do not count.
  EXPECT_NO_THROW(parseJsonDocument("[\"" + std::string(1000, '[') + "\\\"{\"]", "x.json"));
}

TEST(JsonDocument, OffsetBeyondNestingSkipsStrings) {
  EXPECT_EQ(offsetBeyondNesting("[[]]", 2), std::nullopt);
  EXPECT_EQ(offsetBeyondNesting("[[[]]]", 2), 2u);
  EXPECT_EQ(offsetBeyondNesting(R"(["[[[\"[[", {"k[": [[]]}])", 2), 19u);
}

TEST(JsonDocument, NumbersBeyondADoubleNameLineAndColumn) {
  EXPECT_EQ(errorOf([] { parseJsonDocument("{\n  \"x\": [1, -1e400]}", "p.json"); }),
            "p.json:2:12: number out of range: got -1e400, expected a number within the range of a double "
            "(magnitude below 1.8e308)");
  const std::string long_literal = "1" + std::string(400, '0');
  EXPECT_THAT(errorOf([&] { parseJsonDocument(long_literal, "p.json"); }),
              HasSubstr("p.json:1:1: number out of range: got 1000000000000000000000000000000000000..."));
  EXPECT_EQ(parseJsonDocument("[1e308, 1e-400]", "p.json"), json::parse("[1e308, 0.0]"));
}

TEST(JsonDocument, SyntaxErrorsAndDuplicateKeys) {
  EXPECT_THAT(errorOf([] { parseJsonDocument("{\"a\": ,}", "p.json"); }), HasSubstr("p.json:1:7: JSON syntax error"));
  EXPECT_THAT(errorOf([] { parseJsonDocument("", "p.json"); }), HasSubstr("p.json:1:1: JSON syntax error"));
  EXPECT_THAT(errorOf([] { parseJsonDocument("\"\xff\"", "p.json"); }), HasSubstr("p.json:1:2: JSON syntax error"));
  EXPECT_EQ(errorOf([] { parseJsonDocument(R"({"a": [0, {"b~/": {"c": 1, "c": 2}}]})", "p.json"); }),
            "p.json: /a/1/b~0~1/c: duplicate key \"c\": got it twice in one object, expected each key once");
}

TEST(JsonDocument, OverridesRefuseDeeplyNestedValues) {
  json document = {{"name", "x"}};
  applyOverride(document, "name=" + nested(kMaxJsonNesting - 1));
  EXPECT_TRUE(document["name"].is_array());
  EXPECT_THAT(errorOf([&] { applyOverride(document, "name=" + nested(100000)); }),
              HasSubstr("override \"name=...\": the value is nested deeper than 256 levels"));
}

TEST(JsonReader, MessagesQuoteAShortPrefixOfAHugeOrDeepValue) {
  const json deep = json::parse(nested(kMaxJsonNesting, "1"));
  EXPECT_EQ(project_detail::describeValue(deep), std::string(77, '[') + "...");
  json huge = json::array();
  for (int i = 0; i < 100000; ++i) huge.push_back(i);
  EXPECT_EQ(project_detail::describeValue(huge).size(), 80u);
  EXPECT_EQ(project_detail::describeValue(json::parse(R"({"a":[1,2],"b":"\u00e9"})")), R"({"a":[1,2],"b":"é"})");
  EXPECT_EQ(project_detail::describeValue(json(std::string(200, 'z'))), "\"" + std::string(76, 'z') + "...");
}

}  // namespace
}  // namespace stewart
