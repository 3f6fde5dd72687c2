#include "json/json_text.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <system_error>

namespace sim {

namespace {

// A scalar as the library writes it: UTF-8 kept as it is, an invalid byte replaced (U+FFFD)
// rather than thrown on.
std::string scalar_text(const Json& v) { return v.dump(-1, ' ', false, Json::error_handler_t::replace); }

std::string one_line(const Json& v) {
    if (!v.is_structured()) return scalar_text(v);
    std::string s;
    for (auto it = v.begin(); it != v.end(); ++it) {
        if (it != v.begin()) s += ", ";
        if (v.is_object()) s += scalar_text(Json(it.key())) + ": ";
        s += one_line(*it);
    }
    return v.is_object() ? "{" + s + "}" : "[" + s + "]";
}

bool objects_array(const Json& v) {
    if (!v.is_array() || v.empty()) return false;
    for (const Json& e : v)
        if (!e.is_object()) return false;
    return true;
}

}  // namespace

double rounded(double x, int decimals) {
    if (!std::isfinite(x)) return x;
    const std::string text = fmt::format("{:.{}f}", x, decimals);
    double back = x;   // from_chars, not strtod: no locale's decimal comma
    const auto [end, err] = std::from_chars(text.data(), text.data() + text.size(), back);
    return err == std::errc() && end == text.data() + text.size() ? back : x;
}

Json number(double x) {
    constexpr double kExactWhole = 9007199254740992.0;   // 2^53: below it a double's whole numbers are exact integers
    if (std::isfinite(x) && x == std::trunc(x) && std::fabs(x) < kExactWhole) return Json(int64_t(x));
    return Json(x);
}

std::string json_text(const Json& top) {
    if (!top.is_object() || top.empty()) return one_line(top) + "\n";
    std::string s = "{";
    for (auto it = top.begin(); it != top.end(); ++it) {
        s += std::string(it == top.begin() ? "\n" : ",\n") + "  " + scalar_text(Json(it.key())) + ": ";
        if (!objects_array(*it)) {
            s += one_line(*it);
            continue;
        }
        for (auto e = it->begin(); e != it->end(); ++e)
            s += std::string(e == it->begin() ? "[\n    " : ",\n    ") + one_line(*e);
        s += "\n  ]";
    }
    return s + "\n}\n";
}

}  // namespace sim
