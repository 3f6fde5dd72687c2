// The JSON files' writer (host-sim/json): what it writes parses back to the value it was given,
// whatever the strings hold; the layout of summary.json; numbers rounded as the files print them.
#include "json/json_text.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using sim::Json;

TEST(JsonText, AnyStringComesBackExactly) {
    const std::string awkward = "a \"quoted\" \\ name \xc3\xa9\t\x01\n\x7f </b> \\u0041";
    const Json value = {{"scenario", awkward},
                        {awkward, {{"nested", awkward}}},
                        {"robots", Json::array({{{"id", 1}, {"name", awkward}}, {{"id", 2}, {"name", ""}}})}};
    const std::string text = sim::json_text(value);
    EXPECT_EQ(Json::parse(text), value) << text;
    EXPECT_NE(text.find("\\\"quoted\\\" \\\\ name \xc3\xa9\\t\\u0001\\n"), std::string::npos) << text;
}

TEST(JsonText, AnInvalidUtf8ByteIsReplacedNotThrown) {
    const std::string text = sim::json_text({{"name", std::string("bad \xff byte")}});
    EXPECT_EQ(Json::parse(text)["name"], "bad \xef\xbf\xbd byte") << text;
}

TEST(JsonText, TopKeysAndArraysOfObjectsOneALine) {
    const Json value = {{"seed", 1},
                        {"robots", Json::array({{{"id", 1}, {"resets", Json::array({{{"at_s", 0.5}}})}}, {{"id", 2}}})},
                        {"faults", Json::array()},
                        {"leds", Json::object()},
                        {"position", {1, 2.5}}};
    EXPECT_EQ(sim::json_text(value),
              "{\n"
              "  \"seed\": 1,\n"
              "  \"robots\": [\n"
              "    {\"id\": 1, \"resets\": [{\"at_s\": 0.5}]},\n"
              "    {\"id\": 2}\n"
              "  ],\n"
              "  \"faults\": [],\n"
              "  \"leds\": {},\n"
              "  \"position\": [1, 2.5]\n"
              "}\n");
}

TEST(JsonText, NumbersAsTheFilesPrintThem) {
    EXPECT_EQ(Json(sim::rounded(0.12345678, 4)).dump(), "0.1235");
    EXPECT_EQ(Json(sim::rounded(0.1, 6)).dump(), "0.1");
    EXPECT_EQ(Json(sim::rounded(185.0, 1)).dump(), "185.0");
    EXPECT_EQ(Json(sim::rounded(0.125, 2)).dump(), "0.12");   // as "{:.2f}" prints it (a half to even), not 0.13
    EXPECT_EQ(sim::number(40.0).dump(), "40");
    EXPECT_EQ(sim::number(-3.0).dump(), "-3");
    EXPECT_EQ(sim::number(5.5).dump(), "5.5");
    EXPECT_EQ(sim::number(1e300).dump(), "1e+300");
}

}  // namespace
