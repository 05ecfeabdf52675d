#include "io/formats/json_writer.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <string>

namespace handeye {
namespace {

// Every byte 0x01..0x7f, quotes and backslashes included.
std::string AllAscii() {
  std::string s;
  for (int c = 1; c < 0x80; ++c) s += static_cast<char>(c);
  return s + "\"\\\"";
}

TEST(JsonQuote, EscapesExactlyWhatJsonRequires) {
  EXPECT_EQ(JsonQuote(""), "\"\"");
  EXPECT_EQ(JsonQuote("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(JsonQuote("l1\nl2\tx\r"), "\"l1\\nl2\\tx\\r\"");
  EXPECT_EQ(JsonQuote(std::string("\x01\x1f\x7f", 3)),
            "\"\\u0001\\u001f\\u007f\"");
  // UTF-8 passes through unchanged.
  EXPECT_EQ(JsonQuote("σ̂ 95 °"), "\"σ̂ 95 °\"");
  // No raw control character is left in the output.
  for (char c : JsonQuote(AllAscii())) {
    EXPECT_GE(static_cast<unsigned char>(c), 0x20);
    EXPECT_NE(c, 0x7f);
  }
}

TEST(JsonQuote, ReadsBackAsTheSameStringInYaml) {
  // A JSON string is a YAML double-quoted scalar: yaml-cpp is an
  // independent reader of both.
  for (const std::string& s : {std::string("plain"),
                               std::string("with: colon, # hash"),
                               AllAscii(),
                               std::string("σ̂ 95 °")}) {
    EXPECT_EQ(YAML::Load(JsonQuote(s)).as<std::string>(), s);
  }
}

TEST(JsonObject, BuildsNestedObjectsInInsertionOrder) {
  JsonObject inner;
  inner.Add("x", 1.5).Add("nan", std::numeric_limits<double>::quiet_NaN());
  JsonObject o;
  o.Add("name", "a \"b\"")
      .Add("n", 3)
      .Add("ok", true)
      .Add("inf", std::numeric_limits<double>::infinity())
      .Add("inner", inner)
      .Raw("list", "[1, 2]");
  EXPECT_EQ(o.Str(),
            "{\"name\": \"a \\\"b\\\"\", \"n\": 3, \"ok\": true, "
            "\"inf\": null, \"inner\": {\"x\": 1.5, \"nan\": null}, "
            "\"list\": [1, 2]}");
  const YAML::Node doc = YAML::Load(o.Str());
  EXPECT_EQ(doc["name"].as<std::string>(), "a \"b\"");
  EXPECT_EQ(doc["n"].as<int>(), 3);
  EXPECT_TRUE(doc["ok"].as<bool>());
  EXPECT_TRUE(doc["inf"].IsNull());
  EXPECT_DOUBLE_EQ(doc["inner"]["x"].as<double>(), 1.5);
  EXPECT_TRUE(doc["inner"]["nan"].IsNull());
  EXPECT_EQ(doc["list"][1].as<int>(), 2);
  EXPECT_EQ(JsonObject().Str(), "{}");
}

TEST(JsonNumber, SixSignificantDigits) {
  EXPECT_EQ(JsonNumber(0.1234567), "0.123457");
  EXPECT_EQ(JsonNumber(-2.0), "-2");
  EXPECT_EQ(JsonNumber(1e-9), "1e-09");
  EXPECT_EQ(JsonNumber(-std::numeric_limits<double>::infinity()), "null");
}

}  // namespace
}  // namespace handeye
