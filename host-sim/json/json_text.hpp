#pragma once
// The JSON files the host programs write (summary.json of alley-sim and of alley-model): values
// built as nlohmann::ordered_json (the keys stay in the order they were set), written in one
// layout, with the numbers the files have always had (rounded to so many decimals, whole
// numbers without a fraction). Every string is escaped by the library.
#include <nlohmann/json.hpp>

#include <string>

namespace sim {

using Json = nlohmann::ordered_json;

// x as printed with `decimals` digits after the point ("{:.3f}") and read back: the number a
// reader of the file gets (the library writes it in its shortest form, 0.1 for 0.100).
double rounded(double x, int decimals);

// x as fmt's "{}" prints it: a whole number as an integer (1, not 1.0), any other as a double.
Json number(double x);

// The file's text: the top object's keys one a line; a top-level array of objects one object a
// line; every other value on one line ({"id": 1, "on": true}); a final newline.
std::string json_text(const Json& top);

}  // namespace sim
