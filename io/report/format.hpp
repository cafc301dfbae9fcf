// How the HTML pages (report.html, sweep_report.html, schedule_report.html) print numbers, on top
// of the one formatter fem/number_format.hpp: 5 significant digits by default, short exponents
// ("1.2346e-5"), an em dash for a non-finite number; and the HTML escaping of every page.
#pragma once
#include <string>

namespace sloshfem {

// HTML-escapes & < > " ' (for element text and quoted attribute values).
std::string html_escape(const std::string& text);

namespace report {

inline constexpr const char* kDash = "&mdash;";

// x with `significant` digits, trailing zeros and exponent padding removed; "0" for 0; kDash
// (HTML) when x is not finite.
std::string fmt(double x, int significant = 5);

// Fixed-point with one decimal, for SVG coordinates (0 for a non-finite value).
std::string px(double x);

std::string fmt_int(long long n);

}  // namespace report
}  // namespace sloshfem
