#include "io/report_html.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

namespace sloshfem {

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

using json = nlohmann::json;
constexpr const char* kDash = "&mdash;";
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// Number formatting: 5 significant digits, short exponents ("1.2346e-5"), dash for non-finite.

std::string tidy_exponent(std::string s) {
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
  if (mantissa.find('.') != std::string::npos) {
    while (!mantissa.empty() && mantissa.back() == '0') mantissa.pop_back();
    if (!mantissa.empty() && mantissa.back() == '.') mantissa.pop_back();
  }
  std::string sign;
  std::size_t i = 0;
  if (i < exponent.size() && (exponent[i] == '+' || exponent[i] == '-')) {
    if (exponent[i] == '-') sign = "-";
    ++i;
  }
  while (i + 1 < exponent.size() && exponent[i] == '0') ++i;
  return mantissa + "e" + sign + exponent.substr(i);
}

std::string fmt(double x, int significant = 5) {
  if (!std::isfinite(x)) return kDash;
  if (x == 0.0) return "0";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", significant, x);
  return tidy_exponent(buffer);
}

// Fixed-point for SVG coordinates.
std::string px(double x) {
  if (!std::isfinite(x)) x = 0.0;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", x);
  return buffer;
}

std::string fmt_int(long long n) { return std::to_string(n); }

// ---------------------------------------------------------------------------------------------
// Tolerant JSON access: nullptr / nullopt for a missing key or a value of the wrong type.

const json* at(const json* j, std::string_view key) {
  if (j == nullptr || !j->is_object()) return nullptr;
  const auto it = j->find(std::string(key));
  return it == j->end() ? nullptr : &*it;
}
const json* at(const json& j, std::string_view key) { return at(&j, key); }
const json* at_path(const json* j, std::initializer_list<std::string_view> path) {
  for (const auto key : path) j = at(j, key);
  return j;
}
// First of several alternative key names.
const json* at_any(const json* j, std::initializer_list<std::string_view> keys) {
  for (const auto key : keys)
    if (const json* v = at(j, key)) return v;
  return nullptr;
}

std::optional<double> num(const json* j) {
  if (j == nullptr || !j->is_number()) return std::nullopt;
  return j->get<double>();
}
std::optional<bool> boolean(const json* j) {
  if (j == nullptr || !j->is_boolean()) return std::nullopt;
  return j->get<bool>();
}
std::optional<std::string> str(const json* j) {
  if (j == nullptr || !j->is_string()) return std::nullopt;
  return j->get<std::string>();
}

// A list of numbers (nulls become NaN).
std::optional<Eigen::VectorXd> vec(const json* j) {
  if (j == nullptr || !j->is_array()) return std::nullopt;
  Eigen::VectorXd v(static_cast<Eigen::Index>(j->size()));
  for (std::size_t i = 0; i < j->size(); ++i) {
    const json& e = (*j)[i];
    if (e.is_number()) v[Eigen::Index(i)] = e.get<double>();
    else if (e.is_null()) v[Eigen::Index(i)] = std::numeric_limits<double>::quiet_NaN();
    else return std::nullopt;
  }
  return v;
}
std::optional<Eigen::Vector3d> vec3(const json* j) {
  const auto v = vec(j);
  if (!v || v->size() != 3) return std::nullopt;
  return Eigen::Vector3d(*v);
}

// A matrix as a list of rows of numbers (all rows the same length).
std::optional<Eigen::MatrixXd> mat(const json* j) {
  if (j == nullptr || !j->is_array()) return std::nullopt;
  if (j->empty()) return Eigen::MatrixXd(0, 0);
  if (!(*j)[0].is_array()) return std::nullopt;
  const std::size_t cols = (*j)[0].size();
  Eigen::MatrixXd m(Eigen::Index(j->size()), Eigen::Index(cols));
  for (std::size_t r = 0; r < j->size(); ++r) {
    const auto row = vec(&(*j)[r]);
    if (!row || std::size_t(row->size()) != cols) return std::nullopt;
    m.row(Eigen::Index(r)) = row->transpose();
  }
  return m;
}

std::vector<std::string> strings(const json* j) {
  std::vector<std::string> out;
  if (j == nullptr || !j->is_array()) return out;
  for (const json& e : *j)
    if (e.is_string()) out.push_back(e.get<std::string>());
  return out;
}

std::string num_cell(const json* j) {
  if (const auto v = num(j)) return (j->is_number_integer() ? fmt_int(j->get<long long>()) : fmt(*v));
  if (const auto s = str(j)) return html_escape(*s);
  if (const auto b = boolean(j)) return *b ? "yes" : "no";
  return kDash;
}

// Entries of a vector or matrix below kChop times its largest entry are rounding noise of the
// mesh (e.g. 1e-13 off-diagonal inertia of a tank of revolution) and print as 0.
constexpr double kChop = 1e-8;
double max_abs(const Eigen::MatrixXd& m) {
  double a = 0.0;
  for (Eigen::Index i = 0; i < m.size(); ++i)
    if (std::isfinite(m.data()[i])) a = std::max(a, std::abs(m.data()[i]));
  return a;
}
std::string fmt_chop(double x, double scale) {
  if (std::isfinite(x) && std::abs(x) <= kChop * scale) return "0";
  return fmt(x);
}

std::string vec_text(const Eigen::VectorXd& v) {
  const double scale = max_abs(v);
  std::string s = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt_chop(v[i], scale);
  return s + ")";
}

std::string matrix_html(const Eigen::MatrixXd& m, const std::vector<std::string>& row_names = {},
                        const std::vector<std::string>& col_names = {}) {
  const double scale = max_abs(m);
  std::string s = "<table class=\"matrix\">";
  if (!col_names.empty()) {
    s += "<tr>";
    if (!row_names.empty()) s += "<th></th>";
    for (const auto& c : col_names) s += "<th>" + html_escape(c) + "</th>";
    s += "</tr>";
  }
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    s += "<tr>";
    if (!row_names.empty()) s += "<th>" + html_escape(std::size_t(r) < row_names.size() ? row_names[r] : "") + "</th>";
    for (Eigen::Index c = 0; c < m.cols(); ++c) s += "<td>" + fmt_chop(m(r, c), scale) + "</td>";
    s += "</tr>";
  }
  return s + "</table>";
}

// Any JSON value as compact HTML (depth-limited; long arrays summarised).
std::string value_html(const json& v, int depth = 0) {
  if (v.is_null()) return kDash;
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer()) return fmt_int(v.get<long long>());
  if (v.is_number()) return fmt(v.get<double>());
  if (v.is_string()) {
    const std::string text = v.get<std::string>();
    if (text.find('\n') != std::string::npos) return "<pre>" + html_escape(text) + "</pre>";
    return html_escape(text);
  }
  if (v.is_array()) {
    if (v.empty()) return "(none)";
    if (const auto m = mat(&v); m && m->rows() > 0 && m->cols() > 0) {
      if (m->rows() <= 6 && m->cols() <= 6) return matrix_html(*m);
      return fmt_int(m->rows()) + " &times; " + fmt_int(m->cols()) + " matrix";
    }
    if (const auto x = vec(&v)) {
      if (x->size() <= 8) return vec_text(*x);
      return "list of " + fmt_int(x->size()) + " numbers";
    }
    const auto names = strings(&v);
    if (names.size() == v.size()) {
      std::string s;
      for (std::size_t i = 0; i < names.size() && i < 40; ++i) s += (i ? ", " : "") + html_escape(names[i]);
      if (names.size() > 40) s += ", &hellip; (" + fmt_int(long(names.size())) + " in all)";
      return s;
    }
    if (depth >= 2 || v.size() > 12) return "list of " + fmt_int(long(v.size())) + " items";
    std::string s = "<ol class=\"generic\">";
    for (const json& e : v) s += "<li>" + value_html(e, depth + 1) + "</li>";
    return s + "</ol>";
  }
  if (v.is_object()) {
    if (v.empty()) return "(empty)";
    if (depth >= 3) return "object with " + fmt_int(long(v.size())) + " keys";
    std::string s = "<table class=\"kv\">";
    for (auto it = v.begin(); it != v.end(); ++it)
      s += "<tr><th>" + html_escape(it.key()) + "</th><td>" + value_html(it.value(), depth + 1) + "</td></tr>";
    return s + "</table>";
  }
  return kDash;
}

std::string not_computed(const std::string& what) {
  return "<p class=\"missing\">Not computed: " + what + "</p>\n";
}

// Key/value table rows: label (HTML), value (HTML), unit (text).
struct Row {
  std::string label, value, unit;
};
std::string kv_table(const std::vector<Row>& rows) {
  std::string s = "<table class=\"kv\">\n";
  for (const auto& r : rows)
    s += "<tr><th>" + r.label + "</th><td>" + r.value + "</td><td class=\"unit\">" + r.unit + "</td></tr>\n";
  return s + "</table>\n";
}
void add_row(std::vector<Row>& rows, const std::string& label, const json* v, const std::string& unit = "") {
  if (v == nullptr) return;
  rows.push_back({label, value_html(*v), unit});
}

// ---------------------------------------------------------------------------------------------
// Colours and small SVG helpers.

std::string hex_colour(double r, double g, double b) {
  char buffer[8];
  const auto c = [](double x) { return int(std::lround(std::clamp(x, 0.0, 1.0) * 255.0)); };
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", c(r), c(g), c(b));
  return buffer;
}

// Diverging blue-white-red map (ColorBrewer RdBu, reversed), t in [-1, 1].
std::string diverging(double t) {
  static const double stops[7][3] = {{0.129, 0.400, 0.675}, {0.404, 0.663, 0.812}, {0.820, 0.898, 0.941},
                                     {0.969, 0.969, 0.969}, {0.992, 0.859, 0.780}, {0.937, 0.541, 0.384},
                                     {0.698, 0.094, 0.169}};
  if (!std::isfinite(t)) t = 0.0;
  const double s = (std::clamp(t, -1.0, 1.0) + 1.0) * 3.0;  // 0..6
  const int i = std::min(5, int(std::floor(s)));
  const double f = s - i;
  return hex_colour(stops[i][0] + f * (stops[i + 1][0] - stops[i][0]), stops[i][1] + f * (stops[i + 1][1] - stops[i][1]),
                    stops[i][2] + f * (stops[i + 1][2] - stops[i][2]));
}

std::string svg_text(double x, double y, const std::string& text_html, const std::string& extra = "") {
  return "<text x=\"" + px(x) + "\" y=\"" + px(y) + "\"" + (extra.empty() ? "" : " " + extra) + ">" + text_html +
         "</text>";
}

// "Nice" tick values covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 6) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

// ---------------------------------------------------------------------------------------------
// Free-surface elevation plot.

std::string elevation_svg(const ReportGeometry& g, Eigen::Index mode, int id) {
  const Eigen::MatrixX2d& p = g.surface_points;
  const Eigen::VectorXd z = g.surface_elevation.col(mode);
  double zmax = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i)
    if (std::isfinite(z[i])) zmax = std::max(zmax, std::abs(z[i]));
  if (!(zmax > 0.0)) zmax = 1.0;
  const double umin = p.col(0).minCoeff(), umax = p.col(0).maxCoeff();
  const double vmin = p.col(1).minCoeff(), vmax = p.col(1).maxCoeff();
  const double size = 190.0, margin = 6.0;
  const double span = std::max({umax - umin, vmax - vmin, 1e-12});
  const double scale = (size - 2 * margin) / span;
  const double ox = margin + (size - 2 * margin - (umax - umin) * scale) / 2;
  const double oy = margin + (size - 2 * margin - (vmax - vmin) * scale) / 2;
  const auto X = [&](double u) { return ox + (u - umin) * scale; };
  const auto Y = [&](double v) { return size - (oy + (v - vmin) * scale); };
  const double legend_x = size + 10, bar_w = 12, bar_top = margin + 16, bar_h = size - 2 * margin - 24;
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"" + px(size + 66) + "\" height=\"" +
                  px(size) + "\" viewBox=\"0 0 " + px(size + 66) + " " + px(size) + "\" role=\"img\">\n";
  s += "<defs><linearGradient id=\"cmap" + std::to_string(id) + "\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
  for (int k = 0; k <= 6; ++k)
    s += "<stop offset=\"" + px(k / 6.0 * 100.0) + "%\" stop-color=\"" + diverging(k / 3.0 - 1.0) + "\"/>";
  s += "</linearGradient></defs>\n<g stroke-width=\"0.4\" stroke-linejoin=\"round\">\n";
  for (Eigen::Index t = 0; t < g.surface_triangles.rows(); ++t) {
    double mean = 0.0;
    bool ok = true;
    std::string points;
    for (int k = 0; k < 3; ++k) {
      const int i = g.surface_triangles(t, k);
      if (i < 0 || i >= p.rows()) {
        ok = false;
        break;
      }
      mean += z[i] / 3.0;
      points += (k ? " " : "") + px(X(p(i, 0))) + "," + px(Y(p(i, 1)));
    }
    if (!ok) continue;
    const std::string colour = diverging(mean / zmax);
    s.append("<polygon points=\"").append(points).append("\" fill=\"").append(colour);
    s.append("\" stroke=\"").append(colour).append("\"/>\n");
  }
  s += "</g>\n";
  // Legend: colour bar normalised by max |elevation|.
  s += "<rect x=\"" + px(legend_x) + "\" y=\"" + px(bar_top) + "\" width=\"" + px(bar_w) + "\" height=\"" + px(bar_h) +
       "\" fill=\"url(#cmap" + std::to_string(id) + ")\" stroke=\"#444\" stroke-width=\"0.6\"/>\n";
  for (const double t : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
    const double y = bar_top + (1.0 - (t + 1.0) / 2.0) * bar_h;
    s += "<line x1=\"" + px(legend_x + bar_w) + "\" y1=\"" + px(y) + "\" x2=\"" + px(legend_x + bar_w + 4) + "\" y2=\"" +
         px(y) + "\" stroke=\"#444\" stroke-width=\"0.6\"/>";
    s += svg_text(legend_x + bar_w + 6, y + 3.5, t > 0 ? "+" + fmt(t) : fmt(t), "class=\"tick\"") + "\n";
  }
  s += svg_text(legend_x - 4, bar_top - 9, "&#951;/max|&#951;|", "class=\"tick\"") + "\n";
  return s + "</svg>\n";
}

// ---------------------------------------------------------------------------------------------
// Equivalent-model sketch: tank section, liquid, fixed mass, slosh masses, hinges, to scale.

using Poly = std::vector<Eigen::Vector2d>;

Poly clip_below(const Poly& poly, double h) {  // Sutherland-Hodgman against v <= h
  Poly out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % n];
    const bool ain = a.y() <= h, bin = b.y() <= h;
    if (ain) out.push_back(a);
    if (ain != bin) {
      const double t = (h - a.y()) / (b.y() - a.y());
      out.push_back(a + t * (b - a));
    }
  }
  return out;
}

// u coordinates where the closed polyline crosses the horizontal line v = h.
std::vector<double> crossings(const Poly& poly, double h) {
  std::vector<double> u;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    if ((a.y() - h) * (b.y() - h) < 0.0 || (a.y() == h && b.y() != h))
      u.push_back(a.x() + (h - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
  }
  std::sort(u.begin(), u.end());
  return u;
}

struct SketchMass {
  Eigen::Vector2d mass;
  std::optional<Eigen::Vector2d> hinge;
  double value = 0.0, fraction = 0.0;
  std::string label;
};

std::string zigzag(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double amplitude) {
  const Eigen::Vector2d d = b - a;
  const double len = d.norm();
  if (len < 1e-9) return "";
  const Eigen::Vector2d t = d / len, n(-t.y(), t.x());
  const int coils = 8;
  std::string path = "M" + px(a.x()) + "," + px(a.y());
  const double lead = 0.15 * len;
  const Eigen::Vector2d s0 = a + lead * t;
  path += " L" + px(s0.x()) + "," + px(s0.y());
  for (int k = 0; k < coils; ++k) {
    const Eigen::Vector2d q = s0 + ((k + 0.5) / coils) * (len - 2 * lead) * t + ((k % 2) ? -1.0 : 1.0) * amplitude * n;
    path += " L" + px(q.x()) + "," + px(q.y());
  }
  const Eigen::Vector2d s1 = b - lead * t;
  path += " L" + px(s1.x()) + "," + px(s1.y()) + " L" + px(b.x()) + "," + px(b.y());
  return "<path d=\"" + path + "\" fill=\"none\" stroke=\"#7a4b00\" stroke-width=\"1\"/>";
}

// off_sketch receives a note per mass or hinge left out because it lies far outside the tank (a
// poorly determined position of a negligible oscillator would otherwise shrink the tank to a dot).
std::string sketch_svg(const json& model, const std::string& type, const ReportGeometry& g, const json& results,
                       std::vector<std::string>& off_sketch) {
  const Eigen::Vector3d lat = g.profile_lateral, up = g.profile_up;
  const auto project = [&](const Eigen::Vector3d& x) { return Eigen::Vector2d(lat.dot(x), up.dot(x)); };
  const json* reference = at(model, "reference");
  std::optional<Eigen::Vector3d> cg = vec3(at(reference, "liquid_cg"));
  if (!cg) cg = vec3(at_path(&results, {"liquid", "cg"}));
  const std::optional<Eigen::Vector3d> model_up = vec3(at(reference, "up"));
  const Eigen::Vector3d up3 = model_up ? Eigen::Vector3d(*model_up) : up;
  const auto from_height = [&](double height, double offset, const std::optional<Eigen::Vector3d>& axis)
      -> std::optional<Eigen::Vector2d> {
    if (!cg) return std::nullopt;
    Eigen::Vector3d x = *cg + height * up3;
    if (axis && std::isfinite(offset)) x += offset * up3.cross(*axis);
    return project(x);
  };
  const double liquid_mass = num(at(model, "liquid_mass")).value_or(num(at_path(&results, {"liquid", "mass"})).value_or(0.0));

  std::vector<SketchMass> masses;
  std::optional<SketchMass> fixed;
  if (const json* f = at(model, "fixed")) {
    SketchMass m;
    m.value = num(at(f, "mass")).value_or(0.0);
    m.fraction = liquid_mass > 0 ? m.value / liquid_mass : 0.0;
    if (const auto p = vec3(at(f, "position")); p && p->allFinite()) {
      m.mass = project(*p);
      fixed = m;
    } else if (const auto h = num(at(f, "height_above_cg"))) {
      if (const auto q = from_height(*h, 0.0, std::nullopt)) {
        m.mass = *q;
        fixed = m;
      }
    }
    if (fixed) fixed->label = "m0 = " + fmt(m.value, 4) + " kg";
  }
  if (const json* list = at(model, "oscillators"); list && list->is_array()) {
    int k = 0;
    for (const json& o : *list) {
      ++k;
      SketchMass m;
      m.value = num(at(&o, "mass")).value_or(0.0);
      m.fraction = liquid_mass > 0 ? m.value / liquid_mass : 0.0;
      const auto axis = vec3(at(&o, "axis"));
      const double offset = num(at(&o, "lateral_offset")).value_or(0.0);
      std::optional<Eigen::Vector2d> mp, hp;
      if (const auto p = vec3(at(&o, "mass_position")); p && p->allFinite()) mp = project(*p);
      else if (const auto h = num(at(&o, "mass_height_above_cg"))) mp = from_height(*h, offset, axis);
      if (const auto p = vec3(at(&o, "hinge_position")); p && p->allFinite()) hp = project(*p);
      else if (const auto h = num(at(&o, "hinge_height_above_cg"))) hp = from_height(*h, offset, axis);
      if (!mp) continue;
      m.mass = *mp;
      if (type == "pendulum") m.hinge = hp;
      const long index = at(&o, "index") && at(&o, "index")->is_number_integer() ? at(&o, "index")->get<long>() : k;
      m.label = "m" + fmt_int(index) + " = " + fmt(m.value, 4) + " kg";
      masses.push_back(m);
    }
  }

  Poly profile;
  for (Eigen::Index i = 0; i < g.tank_profile.rows(); ++i)
    if (g.tank_profile.row(i).allFinite()) profile.emplace_back(g.tank_profile(i, 0), g.tank_profile(i, 1));
  if (profile.size() < 3 && masses.empty() && !fixed) return "";

  // Drawing window: the tank section grown by its size on every side.
  if (profile.size() >= 3) {
    double a = 1e300, b = -1e300, c = 1e300, d = -1e300;
    for (const auto& q : profile) a = std::min(a, q.x()), b = std::max(b, q.x()), c = std::min(c, q.y()), d = std::max(d, q.y());
    const double size = std::max(b - a, d - c);
    const auto inside = [&](const Eigen::Vector2d& q) {
      return q.allFinite() && q.x() >= a - size && q.x() <= b + size && q.y() >= c - size && q.y() <= d + size;
    };
    const auto where = [&](const Eigen::Vector2d& q) { return " at (" + fmt(q.x(), 4) + ", " + fmt(q.y(), 4) + ") m"; };
    std::vector<SketchMass> kept;
    for (auto& m : masses) {
      if (!inside(m.mass)) {
        off_sketch.push_back(m.label + where(m.mass));
        continue;
      }
      if (m.hinge && !inside(*m.hinge)) {
        off_sketch.push_back("hinge of " + m.label.substr(0, m.label.find(' ')) + where(*m.hinge));
        m.hinge.reset();
      }
      kept.push_back(m);
    }
    masses = kept;
    if (fixed && !inside(fixed->mass)) {
      off_sketch.push_back(fixed->label + where(fixed->mass));
      fixed.reset();
    }
  }
  // World bounds.
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  const auto grow = [&](const Eigen::Vector2d& q) {
    umin = std::min(umin, q.x()), umax = std::max(umax, q.x());
    vmin = std::min(vmin, q.y()), vmax = std::max(vmax, q.y());
  };
  for (const auto& q : profile) grow(q);
  for (const auto& m : masses) {
    grow(m.mass);
    if (m.hinge) grow(*m.hinge);
  }
  if (fixed) grow(fixed->mass);
  if (cg) grow(project(*cg));
  double span = std::max(umax - umin, vmax - vmin);
  if (!(span > 0)) span = 1.0;
  umin -= 0.08 * span, umax += 0.08 * span, vmin -= 0.08 * span, vmax += 0.08 * span;
  // Width fixed; height follows the aspect ratio of the drawing within [240, 560] px.
  const double W = 460, margin = 20, bottom_band = 34;
  const double width_scale = (W - 2 * margin - 120) / (umax - umin);
  const double H = std::clamp((vmax - vmin) * width_scale + margin + bottom_band, 240.0, 560.0);
  const double scale = std::min(width_scale, (H - margin - bottom_band) / (vmax - vmin));
  const double ox = margin + (W - 2 * margin - 120 - (umax - umin) * scale) / 2;
  const double oy = (H - margin - bottom_band - (vmax - vmin) * scale) / 2;
  const auto X = [&](double u) { return ox + (u - umin) * scale; };
  const auto Y = [&](double v) { return H - bottom_band - oy - (v - vmin) * scale; };
  const auto P = [&](const Eigen::Vector2d& q) { return Eigen::Vector2d(X(q.x()), Y(q.y())); };

  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"sketch\" width=\"" + px(W) + "\" height=\"" + px(H) +
                  "\" viewBox=\"0 0 " + px(W) + " " + px(H) + "\" role=\"img\">\n";
  const auto polygon = [&](const Poly& poly) {
    std::string pts;
    for (std::size_t i = 0; i < poly.size(); ++i) pts += (i ? " " : "") + px(X(poly[i].x())) + "," + px(Y(poly[i].y()));
    return pts;
  };
  const double h = g.free_surface_height;
  if (profile.size() >= 3) {
    const Poly liquid = std::isfinite(h) ? clip_below(profile, h) : profile;
    if (liquid.size() >= 3) s += "<polygon points=\"" + polygon(liquid) + "\" fill=\"#d4e6f6\" stroke=\"none\"/>\n";
    s += "<polygon points=\"" + polygon(profile) + "\" fill=\"none\" stroke=\"#222\" stroke-width=\"2\"/>\n";
    if (std::isfinite(h)) {
      const auto u = crossings(profile, h);
      if (u.size() >= 2)
        s += "<line x1=\"" + px(X(u.front())) + "\" y1=\"" + px(Y(h)) + "\" x2=\"" + px(X(u.back())) + "\" y2=\"" + px(Y(h)) +
             "\" stroke=\"#1f5fa8\" stroke-width=\"1.5\" stroke-dasharray=\"6 3\"/>\n";
    }
  }
  if (cg) {
    const Eigen::Vector2d c = P(project(*cg));
    s += "<g stroke=\"#555\" stroke-width=\"1\"><line x1=\"" + px(c.x() - 6) + "\" y1=\"" + px(c.y()) + "\" x2=\"" +
         px(c.x() + 6) + "\" y2=\"" + px(c.y()) + "\"/><line x1=\"" + px(c.x()) + "\" y1=\"" + px(c.y() - 6) + "\" x2=\"" +
         px(c.x()) + "\" y2=\"" + px(c.y() + 6) + "\"/></g>";
    s += svg_text(c.x() - 8, c.y() + 14, "cg", "class=\"tick\" text-anchor=\"end\"") + "\n";
  }
  const double label_x = W - margin - 116;
  struct Label {
    double y;               // desired baseline - 4 (the anchor height)
    Eigen::Vector2d from;   // leader line start
    std::string text, colour;
  };
  std::vector<Label> labels;
  // Fixed mass: square of area proportional to its mass fraction.
  if (fixed) {
    const Eigen::Vector2d c = P(fixed->mass);
    const double half = std::max(4.0, 22.0 * std::sqrt(std::max(0.0, fixed->fraction)));
    s += "<rect x=\"" + px(c.x() - half) + "\" y=\"" + px(c.y() - half) + "\" width=\"" + px(2 * half) + "\" height=\"" +
         px(2 * half) + "\" fill=\"#444\" fill-opacity=\"0.75\" stroke=\"#000\"/>\n";
    labels.push_back({c.y(), Eigen::Vector2d(c.x() + half, c.y()), fixed->label, "#999"});
  }
  // Oscillators: pendulum rods and hinges, or springs to the wall, then the masses on top.
  for (const auto& m : masses) {
    const Eigen::Vector2d c = P(m.mass);
    const double r = std::max(3.0, 18.0 * std::sqrt(std::max(0.0, m.fraction)));
    if (m.hinge) {
      const Eigen::Vector2d hinge = P(*m.hinge);
      s += "<line x1=\"" + px(hinge.x()) + "\" y1=\"" + px(hinge.y()) + "\" x2=\"" + px(c.x()) + "\" y2=\"" + px(c.y()) +
           "\" stroke=\"#333\" stroke-width=\"1.2\"/>";
      s += "<path d=\"M" + px(hinge.x()) + "," + px(hinge.y()) + " l-6,-8 h12 z\" fill=\"#fff\" stroke=\"#333\"/>";
      s += "<circle cx=\"" + px(hinge.x()) + "\" cy=\"" + px(hinge.y()) + "\" r=\"2.5\" fill=\"#333\"/>\n";
    } else if (profile.size() >= 3) {
      const auto u = crossings(profile, m.mass.y());
      double left = -1e300, right = 1e300;
      for (const double x : u) {
        if (x < m.mass.x()) left = std::max(left, x);
        if (x > m.mass.x()) right = std::min(right, x);
      }
      const double amp = 3.5;
      if (left > -1e300) s += zigzag(P({left, m.mass.y()}), Eigen::Vector2d(c.x() - r, c.y()), amp);
      if (right < 1e300) s += zigzag(Eigen::Vector2d(c.x() + r, c.y()), P({right, m.mass.y()}), amp);
      s += "\n";
    }
    s += "<circle cx=\"" + px(c.x()) + "\" cy=\"" + px(c.y()) + "\" r=\"" + px(r) +
         "\" fill=\"#e8772e\" fill-opacity=\"0.85\" stroke=\"#7a3300\"/>\n";
    labels.push_back({c.y(), Eigen::Vector2d(c.x() + r, c.y()), m.label, "#d9a27a"});
  }
  // Labels in a column on the right, top to bottom, at least 13 px apart, leader lines to the shapes.
  std::sort(labels.begin(), labels.end(), [](const Label& a, const Label& b) { return a.y < b.y; });
  double last = -1e9;
  for (const auto& l : labels) {
    const double y = std::max(l.y, last + 13);
    last = y;
    s += "<line x1=\"" + px(l.from.x()) + "\" y1=\"" + px(l.from.y()) + "\" x2=\"" + px(label_x - 4) + "\" y2=\"" + px(y) +
         "\" stroke=\"" + l.colour + "\" stroke-width=\"0.6\" stroke-dasharray=\"2 2\"/>";
    s += svg_text(label_x, y + 4, html_escape(l.text), "class=\"label\"") + "\n";
  }
  // Scale bar.
  const double target = (umax - umin) / 4;
  const double mag = std::pow(10.0, std::floor(std::log10(target)));
  double bar = mag;
  for (const double f : {1.0, 2.0, 5.0})
    if (f * mag <= target) bar = f * mag;
  const double y0 = H - 12;
  s += "<line x1=\"" + px(margin) + "\" y1=\"" + px(y0) + "\" x2=\"" + px(margin + bar * scale) + "\" y2=\"" + px(y0) +
       "\" stroke=\"#000\" stroke-width=\"2\"/>";
  s += svg_text(margin + bar * scale + 6, y0 + 4, fmt(bar, 3) + " m", "class=\"tick\"");
  s += svg_text(W - margin, y0 + 4,
                "horizontal: body " + html_escape(vec_text(lat)) + ", vertical: up " + html_escape(vec_text(up)),
                "class=\"tick\" text-anchor=\"end\"") +
       "\n";
  return s + "</svg>\n";
}

// ---------------------------------------------------------------------------------------------
// Dynamic mass D(omega).

using Matrix6 = Eigen::Matrix<double, 6, 6>;

struct DynamicMassCurves {
  std::vector<double> f;                                            // Hz
  std::vector<std::pair<std::string, std::vector<double>>> series;  // name (HTML), value per f
  std::vector<std::string> units;                                   // per series
  std::vector<double> poles_hz;
  std::string source;  // HTML
};

int name_index(const std::vector<std::string>& names, std::initializer_list<const char*> candidates, int fallback) {
  for (const char* c : candidates)
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == c) return int(i);
  return fallback;
}

std::vector<double> sample_grid(double f_max, const std::vector<double>& poles, int n = 900) {
  std::vector<double> f;
  for (int i = 0; i <= n; ++i) {
    const double x = f_max * i / n;
    bool near = false;
    for (const double p : poles) near = near || std::abs(x - p) < 1e-7 * f_max;
    if (!near) f.push_back(x);
  }
  return f;
}

double plot_range(const std::vector<double>& poles) {
  if (poles.empty()) return 1.0;
  const std::size_t k = std::min<std::size_t>(6, poles.size());
  return 1.25 * poles[k - 1];
}

// From an evaluable model D(omega) (6 x 6), the lateral (xi_x, xi_x) and pitch (theta_y, theta_y) entries.
void sample_model(DynamicMassCurves& c, const std::function<std::optional<Matrix6>(double)>& D, int out_lat, int in_lat,
                  int out_pitch, int in_pitch, const std::string& lat_name, const std::string& pitch_name) {
  const auto grid = sample_grid(plot_range(c.poles_hz), c.poles_hz);
  std::vector<double> lateral, pitch;
  for (const double f : grid) {
    const auto m = D(kTwoPi * f);
    if (!m) continue;
    c.f.push_back(f);
    lateral.push_back((*m)(out_lat, in_lat));
    pitch.push_back((*m)(out_pitch, in_pitch));
  }
  c.series = {{lat_name, lateral}, {pitch_name, pitch}};
  c.units = {"kg", "kg m&sup2;"};
}

std::optional<DynamicMassCurves> dynamic_mass_curves(const json& results) {
  const json* dm = at(results, "dynamic_mass");
  const json* ss = at(results, "state_space");
  std::vector<double> mode_poles;
  if (const json* modes = at(results, "modes"); modes && modes->is_array())
    for (const json& m : *modes)
      if (const auto f = num(at(&m, "frequency_hz")); f && *f > 0) mode_poles.push_back(*f);
  std::sort(mode_poles.begin(), mode_poles.end());

  // 1. Pole-residue form of coupling/dynamic_mass.hpp.
  if (dm) {
    const auto Dinf = mat(at_any(dm, {"high_frequency_mass", "D_inf", "d_inf"}));
    const auto omega = vec(at_any(dm, {"pole_omega", "poles_omega", "omega_poles"}));
    const auto mu = vec(at(dm, "modal_mass"));
    auto W = mat(at(dm, "pole_vectors"));
    if (Dinf && Dinf->rows() == 6 && Dinf->cols() == 6 && omega && mu && W && mu->size() == omega->size()) {
      if (W->rows() != 6 && W->cols() == 6) W = Eigen::MatrixXd(W->transpose());
      if (W->rows() == 6 && W->cols() == omega->size()) {
        DynamicMassCurves c;
        for (Eigen::Index n = 0; n < omega->size(); ++n) c.poles_hz.push_back((*omega)[n] / kTwoPi);
        std::sort(c.poles_hz.begin(), c.poles_hz.end());
        const Matrix6 D0 = *Dinf;
        const Eigen::MatrixXd Wm = *W;
        const Eigen::VectorXd om = *omega, mm = *mu;
        c.source = "pole&ndash;residue form of <code>dynamic_mass</code>";
        sample_model(
            c,
            [&](double w) -> std::optional<Matrix6> {
              Matrix6 D = D0;
              for (Eigen::Index n = 0; n < om.size(); ++n) {
                const double d = om[n] * om[n] - w * w;
                if (std::abs(d) < 1e-12 * om[n] * om[n] || !(mm[n] > 0)) return std::nullopt;
                D += (Wm.col(n) * Wm.col(n).transpose()) / mm[n] * (om[n] * om[n] / d);
              }
              return D;
            },
            0, 0, 4, 4, "D(&xi;<sub>x</sub>, &xi;<sub>x</sub>)", "D(&theta;<sub>y</sub>, &theta;<sub>y</sub>)");
        if (!c.f.empty()) return c;
      }
    }
  }
  // 2. State space: C (i omega - A)^-1 B + D.
  if (ss) {
    const auto A = mat(at(ss, "A")), B = mat(at(ss, "B")), C = mat(at(ss, "C")), D = mat(at(ss, "D"));
    if (A && B && C && D && A->rows() == A->cols() && B->rows() == A->rows() && C->cols() == A->rows() &&
        D->rows() == C->rows() && D->cols() == B->cols() && D->rows() >= 5 && D->cols() >= 5) {
      DynamicMassCurves c;
      if (A->rows() > 0) {
        Eigen::EigenSolver<Eigen::MatrixXd> es(*A, false);
        for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i)
          if (es.eigenvalues()[i].imag() > 0) c.poles_hz.push_back(es.eigenvalues()[i].imag() / kTwoPi);
        std::sort(c.poles_hz.begin(), c.poles_hz.end());
      }
      const auto inputs = strings(at_any(ss, {"input_names", "inputs"}));
      const auto outputs = strings(at_any(ss, {"output_names", "outputs"}));
      const int in_lat = name_index(inputs, {"xi_x_ddot", "xi_x''", "xi_x"}, 0);
      const int in_pitch = name_index(inputs, {"theta_y_ddot", "theta_y''", "theta_y"}, 4);
      const int out_lat = name_index(outputs, {"F_x", "Fx"}, 0);
      const int out_pitch = name_index(outputs, {"M_y", "My"}, 4);
      const Eigen::MatrixXcd Ac = A->cast<std::complex<double>>(), Bc = B->cast<std::complex<double>>(),
                             Cc = C->cast<std::complex<double>>();
      const Eigen::MatrixXd Dd = *D;
      if (std::max({in_lat, in_pitch}) < Dd.cols() && std::max({out_lat, out_pitch}) < Dd.rows()) {
        c.source = "state-space realisation <code>state_space</code> (C (i&omega; &minus; A)<sup>&minus;1</sup> B + D)";
        sample_model(
            c,
            [&](double w) -> std::optional<Matrix6> {
              Eigen::MatrixXd H = Dd;
              if (Ac.rows() > 0) {
                Eigen::MatrixXcd shifted = -Ac;
                shifted.diagonal().array() += std::complex<double>(0.0, w);
                const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(shifted);
                if (!(std::abs(lu.determinant()) > 0)) return std::nullopt;
                H += (Cc * lu.solve(Bc)).real();
              }
              Matrix6 M = Matrix6::Zero();
              M.topLeftCorner(std::min<Eigen::Index>(6, H.rows()), std::min<Eigen::Index>(6, H.cols())) =
                  H.topLeftCorner(std::min<Eigen::Index>(6, H.rows()), std::min<Eigen::Index>(6, H.cols()));
              if (!M.allFinite()) return std::nullopt;
              return M;
            },
            out_lat, in_lat, out_pitch, in_pitch, "D(" + html_escape(out_lat < int(outputs.size()) ? outputs[out_lat] : "F_x") +
                " / " + html_escape(in_lat < int(inputs.size()) ? inputs[in_lat] : "xi_x''") + ")",
            "D(" + html_escape(out_pitch < int(outputs.size()) ? outputs[out_pitch] : "M_y") + " / " +
                html_escape(in_pitch < int(inputs.size()) ? inputs[in_pitch] : "theta_y''") + ")");
        if (!c.f.empty()) return c;
      }
    }
  }
  // 3. Tabulated values.
  if (dm) {
    std::optional<Eigen::VectorXd> f = vec(at_any(dm, {"frequencies_hz", "frequency_hz", "f_hz"}));
    if (!f)
      if (const auto w = vec(at_any(dm, {"omega", "omegas", "frequencies_rad_s"}))) f = Eigen::VectorXd(*w / kTwoPi);
    const json* entries = at_any(dm, {"entries", "D", "values"});
    if (f && entries) {
      DynamicMassCurves c;
      c.poles_hz = mode_poles;
      c.source = "tabulated values of <code>dynamic_mass</code>";
      c.f.assign(f->data(), f->data() + f->size());
      if (entries->is_array() && entries->size() == std::size_t(f->size())) {
        std::vector<double> lateral, pitch;
        for (const json& e : *entries) {
          auto m = mat(&e);
          if (!m) m = mat(at_any(&e, {"D", "matrix"}));
          if (!m || m->rows() < 5 || m->cols() < 5) return std::nullopt;
          lateral.push_back((*m)(0, 0));
          pitch.push_back((*m)(4, 4));
        }
        c.series = {{"D(&xi;<sub>x</sub>, &xi;<sub>x</sub>)", lateral}, {"D(&theta;<sub>y</sub>, &theta;<sub>y</sub>)", pitch}};
        c.units = {"kg", "kg m&sup2;"};
        return c;
      }
      if (entries->is_object()) {
        for (auto it = entries->begin(); it != entries->end() && c.series.size() < 4; ++it) {
          const auto v = vec(&it.value());
          if (!v || v->size() != f->size()) continue;
          c.series.push_back({html_escape(it.key()), std::vector<double>(v->data(), v->data() + v->size())});
          c.units.push_back("");
        }
        if (!c.series.empty()) return c;
      }
    }
  }
  return std::nullopt;
}

// One log-magnitude panel: |value| versus f, dashed lines at the poles, path broken at poles.
std::string log_plot_svg(const std::vector<double>& f, const std::vector<double>& y, const std::vector<double>& poles,
                         const std::string& title_html, const std::string& unit_html, int id) {
  const double W = 460, H = 300, left = 62, right = 14, top = 26, bottom = 40;
  std::vector<double> logs;
  for (const double v : y)
    if (std::isfinite(v) && v != 0.0) logs.push_back(std::log10(std::abs(v)));
  if (logs.empty() || f.empty()) return "<p class=\"missing\">No finite non-zero values of " + title_html + ".</p>";
  std::vector<double> sorted = logs;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  double lo = std::max(sorted.front(), median - 3.0), hi = std::min(sorted.back(), median + 3.0);
  lo = std::floor(lo), hi = std::ceil(hi);
  if (hi <= lo) hi = lo + 1;
  const double fmin = 0.0, fmax = *std::max_element(f.begin(), f.end());
  const double fspan = fmax > fmin ? fmax - fmin : 1.0;
  const auto X = [&](double x) { return left + (x - fmin) / fspan * (W - left - right); };
  const auto Y = [&](double l) { return top + (hi - l) / (hi - lo) * (H - top - bottom); };
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"" + px(W) + "\" height=\"" + px(H) +
                  "\" viewBox=\"0 0 " + px(W) + " " + px(H) + "\" role=\"img\">\n";
  const std::string clip = "dclip" + std::to_string(id);
  s += "<defs><clipPath id=\"" + clip + "\"><rect x=\"" + px(left) + "\" y=\"" + px(top) + "\" width=\"" +
       px(W - left - right) + "\" height=\"" + px(H - top - bottom) + "\"/></clipPath></defs>\n";
  s += "<rect x=\"" + px(left) + "\" y=\"" + px(top) + "\" width=\"" + px(W - left - right) + "\" height=\"" +
       px(H - top - bottom) + "\" fill=\"#fff\" stroke=\"#888\"/>\n";
  // Grid and ticks.
  const int decades = int(hi - lo);
  const int step = std::max(1, decades / 6);
  for (int d = int(lo); d <= int(hi); d += step) {
    const double yy = Y(d);
    s += "<line x1=\"" + px(left) + "\" y1=\"" + px(yy) + "\" x2=\"" + px(W - right) + "\" y2=\"" + px(yy) +
         "\" stroke=\"#e4e4e4\"/>";
    s += svg_text(left - 6, yy + 4, "10<tspan dy=\"-5\" font-size=\"8\">" + fmt_int(d) + "</tspan>",
                  "class=\"tick\" text-anchor=\"end\"") + "\n";
  }
  for (const double t : nice_ticks(fmin, fmax, 6)) {
    const double xx = X(t);
    s += "<line x1=\"" + px(xx) + "\" y1=\"" + px(top) + "\" x2=\"" + px(xx) + "\" y2=\"" + px(H - bottom) +
         "\" stroke=\"#f0f0f0\"/>";
    s += svg_text(xx, H - bottom + 14, fmt(t, 4), "class=\"tick\" text-anchor=\"middle\"") + "\n";
  }
  s += svg_text((left + W - right) / 2, H - 6, "frequency [Hz]", "class=\"axis\" text-anchor=\"middle\"");
  s += svg_text(left, top - 8, "|D|" + (unit_html.empty() ? std::string() : " [" + unit_html + "]") + ", log scale",
                "class=\"axis\"") +
       "\n";
  // Poles.
  for (const double p : poles) {
    if (!(p >= fmin && p <= fmax)) continue;
    s += "<line x1=\"" + px(X(p)) + "\" y1=\"" + px(top) + "\" x2=\"" + px(X(p)) + "\" y2=\"" + px(H - bottom) +
         "\" stroke=\"#c0392b\" stroke-width=\"0.8\" stroke-dasharray=\"4 3\"/>";
  }
  // Curve, broken where a pole lies between consecutive samples or a value is missing.
  std::vector<double> sorted_poles = poles;
  std::sort(sorted_poles.begin(), sorted_poles.end());
  std::string path;
  bool pen = false;
  double previous_f = -1e300;
  for (std::size_t i = 0; i < f.size() && i < y.size(); ++i) {
    if (!std::isfinite(y[i]) || y[i] == 0.0) {
      pen = false;
      continue;
    }
    bool across = false;
    for (const double p : sorted_poles) across = across || (p > previous_f && p < f[i]);
    const double l = std::clamp(std::log10(std::abs(y[i])), lo - 0.5, hi + 0.5);
    path += (pen && !across ? " L" : " M") + px(X(f[i])) + "," + px(Y(l));
    pen = true;
    previous_f = f[i];
  }
  s += "<path d=\"" + path + "\" fill=\"none\" stroke=\"#1f5fa8\" stroke-width=\"1.4\" clip-path=\"url(#" + clip +
       ")\"/>\n";
  return s + "</svg>\n";
}

// ---------------------------------------------------------------------------------------------
// Sections.

struct Section {
  std::string id, title;  // title: HTML (constant text)
};
const std::vector<Section>& sections() {
  static const std::vector<Section> list = {
      {"inputs", "Inputs"},
      {"liquid", "Liquid and free surface"},
      {"mesh", "Mesh summary and quality"},
      {"modes", "Sloshing modes"},
      {"elevation", "Free-surface elevation of the first modes"},
      {"inertia", "Liquid inertia: I<sub>l</sub> versus the frozen inertia (Lomen)"},
      {"reduced", "Reduced coupled model"},
      {"equivalent", "Equivalent mechanical models"},
      {"dynamic-mass", "Dynamic mass D(&omega;) and state space"},
      {"validation", "Validation"},
      {"timings", "Timings and software"},
  };
  return list;
}

std::string h2(const std::string& id) {
  for (const auto& s : sections())
    if (s.id == id) return "<section id=\"" + id + "\">\n<h2>" + s.title + "</h2>\n";
  return "<section>\n";
}

std::string flatten_label(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}
void flatten(const json& j, const std::string& prefix, std::vector<Row>& rows, int depth = 0) {
  if (j.is_object() && depth < 3) {
    for (auto it = j.begin(); it != j.end(); ++it) flatten(it.value(), flatten_label(prefix, it.key()), rows, depth + 1);
    return;
  }
  rows.push_back({html_escape(prefix), value_html(j, 2), ""});
}

std::string section_inputs(const json& r) {
  std::string s = h2("inputs");
  const json* input = at(r, "input");
  if (!input || !input->is_object()) return s + not_computed("the <code>input</code> block is missing") + "</section>\n";
  std::vector<Row> rows;
  const std::map<std::string, std::string> units = {{"density", "kg/m&sup3;"}, {"gravity", "m/s&sup2;"},
                                                    {"mesh.size", "m"},       {"fill.height", "m"},
                                                    {"mesh.surface_size", "m"},
                                                    {"origin", "m"},          {"radius", "m"},
                                                    {"length", "m"}};
  flatten(*input, "", rows);
  for (auto& row : rows) {
    const auto it = units.find(row.label);
    if (it != units.end()) row.unit = it->second;
  }
  s += "<p>The tank file as read, after the command-line overrides (body frame, SI units).</p>\n" + kv_table(rows);
  return s + "</section>\n";
}

std::string section_liquid(const json& r) {
  std::string s = h2("liquid");
  const json* liquid = at(r, "liquid");
  if (!liquid) s += not_computed("the <code>liquid</code> block is missing");
  else {
    std::vector<Row> rows;
    add_row(rows, "mass m<sub>L</sub>", at(liquid, "mass"), "kg");
    add_row(rows, "volume", at(liquid, "volume"), "m&sup3;");
    add_row(rows, "density", at(liquid, "density"), "kg/m&sup3;");
    add_row(rows, "centre of gravity x<sub>F</sub>", at(liquid, "cg"), "m");
    add_row(rows, "fill height", at(liquid, "fill_height"), "m");
    add_row(rows, "fill fraction", at(liquid, "fill_fraction"), "");
    add_row(rows, "volume relative error (mesh vs exact)", at(liquid, "volume_relative_error"), "");
    add_row(rows, "exact volume", at_path(liquid, {"exact", "volume"}), "m&sup3;");
    add_row(rows, "exact cg", at_path(liquid, {"exact", "cg"}), "m");
    s += kv_table(rows);
    if (const auto I = mat(at(liquid, "frozen_inertia")); I && I->rows() == 3 && I->cols() == 3)
      s += "<p>Frozen (rigid) inertia of the liquid about its cg [kg m&sup2;]:</p>" + matrix_html(*I, {"x", "y", "z"}, {"x", "y", "z"}) + "\n";
  }
  const json* fs = at(r, "free_surface");
  s += "<h3>Free surface &Gamma;<sub>0</sub></h3>\n";
  if (!fs) s += not_computed("the <code>free_surface</code> block is missing");
  else if (boolean(at(fs, "present")) == false) s += "<p>No free surface: the cavity is completely filled.</p>\n";
  else {
    std::vector<Row> rows;
    add_row(rows, "area", at(fs, "area"), "m&sup2;");
    add_row(rows, "centroid x<sub>0</sub>", at(fs, "centroid"), "m");
    add_row(rows, "normal (up)", at(fs, "normal"), "");
    add_row(rows, "plane offset (up &middot; x)", at(fs, "offset"), "m");
    add_row(rows, "area relative error (mesh vs exact)", at(fs, "area_relative_error"), "");
    s += kv_table(rows);
  }
  return s + "</section>\n";
}

std::string section_mesh(const json& r) {
  std::string s = h2("mesh");
  const json* mesh = at(r, "mesh");
  if (!mesh) return s + not_computed("the <code>mesh</code> block is missing") + "</section>\n";
  std::vector<Row> rows;
  add_row(rows, "tetrahedra", at(mesh, "tetrahedra"));
  add_row(rows, "vertices", at(mesh, "vertices"));
  add_row(rows, "boundary facets", at(mesh, "boundary_facets"));
  add_row(rows, "free-surface facets", at(mesh, "free_surface_facets"));
  add_row(rows, "target size h (bulk)", at(mesh, "size"), "m");
  add_row(rows, "size on the free surface", at(mesh, "surface_size"), "m");
  add_row(rows, "element order", at(mesh, "order"));
  add_row(rows, "curved (isoparametric P2)", at(mesh, "curved"));
  add_row(rows, "degrees of freedom", at(mesh, "dofs"));
  add_row(rows, "free-surface dofs", at(mesh, "free_surface_dofs"));
  add_row(rows, "min dihedral angle", at(mesh, "min_dihedral_deg"), "deg");
  add_row(rows, "max dihedral angle", at(mesh, "max_dihedral_deg"), "deg");
  add_row(rows, "volume relative error", at(mesh, "volume_relative_error"));
  add_row(rows, "free-surface max plane deviation", at(mesh, "free_surface_max_plane_deviation"), "m");
  add_row(rows, "connected components", at(mesh, "connected_components"));
  add_row(rows, "boundary components", at(mesh, "boundary_components"));
  add_row(rows, "first Betti number", at(mesh, "first_betti_number"));
  add_row(rows, "simply connected", at(mesh, "simply_connected"));
  s += kv_table(rows);
  if (const auto d = num(at(mesh, "min_dihedral_deg")); d && *d < 5.0)
    s += "<p class=\"warn\">The smallest dihedral angle is below 5&deg;: expect degraded accuracy.</p>\n";
  return s + "</section>\n";
}

std::string section_modes(const json& r) {
  std::string s = h2("modes");
  const json* modes = at(r, "modes");
  if (!modes || !modes->is_array() || modes->empty())
    return s + not_computed("sloshing modes (run <code>sloshfem modes</code> or <code>analyze</code>)") + "</section>\n";
  bool azimuthal = false;
  for (const json& m : *modes) azimuthal = azimuthal || at(&m, "azimuthal_m");
  s += "<table class=\"data\">\n<tr><th>#</th><th>f [Hz]</th><th>&omega; [rad/s]</th><th>&lambda; [1/m]</th>"
       "<th>modal mass &mu; [kg/m&sup2;]</th><th>slosh mass x [kg]</th><th>slosh mass y [kg]</th><th>slosh mass z [kg]</th>";
  if (azimuthal) s += "<th>azimuthal m</th><th>radial index</th><th>purity</th>";
  s += "<th>group</th></tr>\n";
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  const double liquid_mass = num(at_path(&r, {"liquid", "mass"})).value_or(0.0);
  for (const json& m : *modes) {
    s += "<tr><td>" + num_cell(at(&m, "index")) + "</td><td>" + num_cell(at(&m, "frequency_hz")) + "</td><td>" +
         num_cell(at(&m, "omega")) + "</td><td>" + num_cell(at(&m, "lambda")) + "</td><td>" +
         num_cell(at(&m, "modal_mass")) + "</td>";
    const auto sm = vec3(at(&m, "slosh_mass"));
    for (int j = 0; j < 3; ++j) {
      s += "<td>" + (sm ? fmt_chop((*sm)[j], liquid_mass) : std::string(kDash)) + "</td>";
      if (sm && std::isfinite((*sm)[j])) total[j] += (*sm)[j];
    }
    if (azimuthal)
      s += "<td>" + num_cell(at(&m, "azimuthal_m")) + "</td><td>" + num_cell(at(&m, "radial_index")) + "</td><td>" +
           num_cell(at(&m, "azimuthal_purity")) + "</td>";
    s += "<td>" + num_cell(at(&m, "group")) + "</td></tr>\n";
  }
  s += "</table>\n";
  if (const auto mL = num(at_path(&r, {"liquid", "mass"})); mL && *mL > 0)
    s += "<p>Sum of the slosh masses of the listed modes: x " + fmt(total[0] / *mL * 100.0, 4) + "&thinsp;%, y " +
         fmt(total[1] / *mL * 100.0, 4) + "&thinsp;%, z " + fmt(total[2] / *mL * 100.0, 4) +
         "&thinsp;% of the liquid mass (the rest moves with the tank).</p>\n";
  s += "<p>&lambda; = &omega;&sup2;/g; the slosh mass of mode n along axis j is |c<sub>&alpha;,n,j</sub>|&sup2;/&mu;<sub>n</sub>. "
       "Modes of one degenerate group share a frequency (pairs of a tank of revolution).</p>\n";
  if (const json* solver = at(r, "modal_solver")) {
    std::vector<Row> rows;
    add_row(rows, "method", at(solver, "method"));
    add_row(rows, "max relative residual", at(solver, "max_relative_residual"));
    add_row(rows, "max orthonormality error", at(solver, "max_orthonormality_error"));
    add_row(rows, "Lanczos restarts", at(solver, "lanczos_restarts"));
    add_row(rows, "operator applications", at(solver, "operator_applications"));
    add_row(rows, "factorisation", at(solver, "factor_seconds"), "s");
    add_row(rows, "eigen-solve", at(solver, "eigen_seconds"), "s");
    s += "<h3>Modal solver</h3>\n" + kv_table(rows);
  }
  return s + "</section>\n";
}

std::string section_elevation(const json& r, const ReportGeometry& g) {
  std::string s = h2("elevation");
  const json* modes = at(r, "modes");
  const bool have_geometry = g.surface_points.rows() >= 3 && g.surface_triangles.rows() > 0 &&
                             g.surface_elevation.rows() == g.surface_points.rows() && g.surface_elevation.cols() > 0 &&
                             g.surface_points.allFinite();
  if (!have_geometry) {
    if (!modes || !modes->is_array() || modes->empty()) return s + not_computed("sloshing modes") + "</section>\n";
    return s + "<p class=\"missing\">Not available: no free-surface geometry was passed to the report.</p>\n</section>\n";
  }
  const Eigen::Index count = std::min<Eigen::Index>(4, g.surface_elevation.cols());
  s += "<p>Elevation &eta; of the free surface (mode shapes, each scaled by its own maximum, arbitrary sign), "
       "seen from above; horizontal axis body " + html_escape(vec_text(g.surface_axes.col(0))) + ", vertical axis body " +
       html_escape(vec_text(g.surface_axes.col(1))) + ". Blue: trough, red: crest, white: nodal line.</p>\n"
       "<div class=\"figures\">\n";
  for (Eigen::Index k = 0; k < count; ++k) {
    std::string caption = "Mode " + fmt_int(k + 1);
    if (modes && modes->is_array() && std::size_t(k) < modes->size()) {
      const json& m = (*modes)[std::size_t(k)];
      if (const auto f = num(at(&m, "frequency_hz"))) caption += ": " + fmt(*f) + " Hz";
      if (at(&m, "azimuthal_m")) caption += ", m = " + num_cell(at(&m, "azimuthal_m"));
    }
    s += "<figure>" + elevation_svg(g, k, int(k)) + "<figcaption>" + caption + "</figcaption></figure>\n";
  }
  return s + "</div>\n</section>\n";
}

std::string section_inertia(const json& r) {
  std::string s = h2("inertia");
  s += "<p class=\"explain\">Lomen&rsquo;s hypothesis of a flow irrotational relative to the tank makes the liquid "
       "respond to a tank rotation like a frozen rigid body, with the frozen inertia. The liquid of the paper is "
       "irrotational in the Galilean frame and has the smaller inertia I<sub>l</sub> = &rho;<sub>L</sub> &int; "
       "&nabla;&beta;<sub>j</sub>&middot;&nabla;&beta;<sub>k</sub>; the difference matters for attitude control, "
       "since it is the rotational inertia the liquid adds to the vehicle.</p>\n";
  const json* li = at(r, "liquid_inertia");
  if (!li) return s + not_computed("the liquid inertia I<sub>l</sub> (run <code>sloshfem analyze</code>)") + "</section>\n";
  const auto Il = mat(at_any(li, {"I_l", "liquid_inertia", "inertia"}));
  const auto If = mat(at_any(li, {"frozen_inertia", "frozen"}));
  const bool il_ok = Il && Il->rows() == 3 && Il->cols() == 3, if_ok = If && If->rows() == 3 && If->cols() == 3;
  std::vector<Row> rows;
  add_row(rows, "reference point &xi; (moments about it)", at_any(li, {"reference_point", "xi"}), "m");
  if (const auto ref = str(at(li, "reference"))) rows.push_back({"reference", html_escape(*ref), ""});
  add_row(rows, "|I<sub>l</sub>|<sub>F</sub> / |frozen|<sub>F</sub>", at(li, "ratio"));
  s += kv_table(rows);
  s += "<div class=\"figures\">";
  const std::vector<std::string> axes = {"x", "y", "z"};
  s += "<figure><figcaption>I<sub>l</sub> [kg m&sup2;]</figcaption>" +
       (il_ok ? matrix_html(*Il, axes, axes) : std::string(not_computed("I_l"))) + "</figure>";
  s += "<figure><figcaption>frozen inertia about &xi; [kg m&sup2;]</figcaption>" +
       (if_ok ? matrix_html(*If, axes, axes) : std::string(not_computed("frozen inertia"))) + "</figure></div>\n";
  if (il_ok && if_ok) {
    s += "<table class=\"data\"><tr><th>axis</th><th>I<sub>l</sub> [kg m&sup2;]</th><th>frozen [kg m&sup2;]</th>"
         "<th>I<sub>l</sub> / frozen</th></tr>\n";
    for (int j = 0; j < 3; ++j) {
      const double a = (*Il)(j, j), b = (*If)(j, j);
      s += "<tr><td>" + axes[std::size_t(j)] + "</td><td>" + fmt(a) + "</td><td>" + fmt(b) + "</td><td>" +
           (std::abs(b) > 0 ? fmt(a / b, 4) : std::string(kDash)) + "</td></tr>\n";
    }
    s += "</table>\n";
  }
  if (const json* sz = at(r, "stokes_zhukovsky")) {
    std::vector<Row> zr;
    add_row(zr, "free-surface centroid x<sub>0</sub>", at(sz, "x0"), "m");
    add_row(zr, "frozen-liquid cg x<sub>F</sub>", at_any(sz, {"x_F", "frozen_cg"}), "m");
    add_row(zr, "&ell;<sub>0</sub> = x<sub>F</sub> &minus; &xi;", at(sz, "ell0"), "m");
    s += "<h3>Stokes&ndash;Zhukovsky quantities</h3>\n" + kv_table(zr);
    if (const json* res = at(sz, "residuals"); res && res->is_object()) {
      std::vector<Row> rr;
      for (auto it = res->begin(); it != res->end(); ++it) rr.push_back({html_escape(it.key()), value_html(it.value()), ""});
      s += "<p>Discrete identities of the paper (dimensionless residuals, rounding level expected):</p>\n" + kv_table(rr);
    }
  }
  return s + "</section>\n";
}

std::string section_reduced(const json& r) {
  std::string s = h2("reduced");
  const json* rm = at(r, "reduced_model");
  if (!rm) s += not_computed("the reduced coupled model (run <code>sloshfem analyze</code>)");
  else {
    const auto names = strings(at_any(rm, {"dof_names", "dofs"}));
    const auto M = mat(at(rm, "M")), K = mat(at(rm, "K"));
    const json* units_json = at_any(rm, {"dof_units", "units"});
    const auto units = strings(units_json);
    const long size = M ? long(M->rows()) : long(names.size());
    std::vector<Row> rows;
    rows.push_back({"size", size > 0 ? fmt_int(size) + (size >= 6 ? " (" + fmt_int(size - 6) + " sloshing modes + 6 rigid dofs)" : "")
                                     : std::string(kDash), ""});
    add_row(rows, "gravity stiffness K<sub>&theta;&theta;</sub>", at(rm, "gravity_stiffness"));
    add_row(rows, "sloshing modes retained N", at_any(rm, {"num_modes", "modes"}));
    add_row(rows, "sloshing modes available", at(rm, "available_modes"));
    add_row(rows, "choice of N", at(rm, "truncation"));
    if (units_json && units_json->is_object()) add_row(rows, "units", units_json);
    s += kv_table(rows);
    if (!names.empty()) {
      const bool diag = M && K && M->rows() == long(names.size()) && K->rows() == M->rows() && M->cols() == M->rows() &&
                        K->cols() == K->rows();
      s += "<table class=\"data\"><tr><th>dof</th>" + std::string(units.size() == names.size() ? "<th>unit</th>" : "") +
           (diag ? "<th>M<sub>ii</sub></th><th>K<sub>ii</sub></th>" : "") + "</tr>\n";
      for (std::size_t i = 0; i < names.size(); ++i) {
        s += "<tr><td class=\"t\">" + html_escape(names[i]) + "</td>";
        if (units.size() == names.size()) s += "<td class=\"t\">" + html_escape(units[i]) + "</td>";
        if (diag) s += "<td>" + fmt((*M)(long(i), long(i))) + "</td><td>" + fmt((*K)(long(i), long(i))) + "</td>";
        s += "</tr>\n";
      }
      s += "</table>\n";
    }
  }
  s += "<h3>Coupled modes (tank free, liquid and body together)</h3>\n";
  const json* cm = at(r, "coupled_modes");
  const json* list = cm && cm->is_object() ? at_any(cm, {"modes", "list"}) : cm;
  if (!list || !list->is_array() || list->empty()) {
    if (const auto note = str(at_any(cm, {"reason", "note"})))
      s += "<p class=\"missing\">Not computed: " + html_escape(*note) + "</p>\n";
    else s += not_computed("coupled modes (they need a <code>body</code> block and <code>analyze</code>)");
  } else {
    s += "<table class=\"data\"><tr><th>#</th><th>kind</th><th>label</th><th>&omega; [rad/s]</th><th>f [Hz]</th>"
         "<th>sloshing fraction</th></tr>\n";
    int k = 0;
    for (const json& m : *list)
      s += "<tr><td>" + fmt_int(++k) + "</td><td class=\"t\">" + num_cell(at(&m, "kind")) + "</td><td class=\"t\">" +
           num_cell(at(&m, "label")) +
           "</td><td>" + num_cell(at(&m, "omega")) + "</td><td>" + num_cell(at(&m, "frequency_hz")) + "</td><td>" +
           num_cell(at(&m, "sloshing_fraction")) + "</td></tr>\n";
    s += "</table>\n";
  }
  return s + "</section>\n";
}

std::string model_title(const std::string& type) {
  if (type == "spring_mass") return "Spring&ndash;mass model";
  if (type == "pendulum") return "Pendulum model";
  return html_escape(type);
}

std::string equivalent_tables(const json& m, const std::string& type) {
  std::string s;
  std::vector<Row> rows;
  add_row(rows, "liquid mass m<sub>L</sub>", at(&m, "liquid_mass"), "kg");
  add_row(rows, "total mass of the model", at(&m, "total_mass"), "kg");
  add_row(rows, "g", at(&m, "g"), "m/s&sup2;");
  add_row(rows, "gravity stiffness", at(&m, "gravity_stiffness"));
  add_row(rows, "liquid cg (heights measured from it)", at_path(&m, {"reference", "liquid_cg"}), "m");
  add_row(rows, "cg above bottom", at_path(&m, {"reference", "cg_above_bottom"}), "m");
  s += kv_table(rows);
  if (const json* f = at(&m, "fixed")) {
    std::vector<Row> fr;
    add_row(fr, "fixed mass m<sub>0</sub>", at(f, "mass"), "kg");
    add_row(fr, "m<sub>0</sub> / m<sub>L</sub>", at(f, "mass_fraction"));
    add_row(fr, "height above cg h<sub>0</sub>", at(f, "height_above_cg"), "m");
    add_row(fr, "height above bottom", at(f, "height_above_bottom"), "m");
    add_row(fr, "position x<sub>0</sub>", at(f, "position"), "m");
    add_row(fr, "inertia I<sub>0</sub> about x<sub>0</sub>", at(f, "inertia"), "kg m&sup2;");
    s += "<h4>Fixed part</h4>\n" + kv_table(fr);
  }
  const json* osc = at(&m, "oscillators");
  if (osc && osc->is_array() && !osc->empty()) {
    const bool pendulum = type == "pendulum";
    s += "<h4>Oscillators</h4>\n<table class=\"data\"><tr><th>#</th><th>direction</th><th>modes</th><th>mass [kg]</th>"
         "<th>m<sub>n</sub>/m<sub>L</sub></th><th>f [Hz]</th>" +
         std::string(pendulum ? "<th>length L [m]</th><th>hinge above cg [m]</th><th>mass above cg [m]</th>"
                              : "<th>stiffness k [N/m]</th><th>mass above cg [m]</th><th>(equiv. length [m])</th>") +
         "<th>above bottom [m]</th></tr>\n";
    for (const json& o : *osc) {
      s += "<tr><td>" + num_cell(at(&o, "index")) + "</td><td class=\"t\">" + num_cell(at(&o, "direction")) + "</td><td>" +
           value_html(at(&o, "modes") ? *at(&o, "modes") : json()) + "</td><td>" + num_cell(at(&o, "mass")) + "</td><td>" +
           num_cell(at(&o, "mass_fraction")) + "</td><td>" + num_cell(at(&o, "frequency_hz")) + "</td>";
      if (pendulum)
        s += "<td>" + num_cell(at(&o, "length")) + "</td><td>" + num_cell(at(&o, "hinge_height_above_cg")) + "</td><td>" +
             num_cell(at(&o, "mass_height_above_cg")) + "</td><td>" +
             num_cell(at(&o, "hinge_height_above_bottom")) + " (hinge)</td>";
      else
        s += "<td>" + num_cell(at(&o, "stiffness")) + "</td><td>" + num_cell(at(&o, "mass_height_above_cg")) + "</td><td>" +
             num_cell(at(&o, "length")) + "</td><td>" + num_cell(at(&o, "mass_height_above_bottom")) + "</td>";
      s += "</tr>\n";
    }
    s += "</table>\n";
  } else {
    s += "<p class=\"missing\">No oscillators.</p>\n";
  }
  if (const json* fit = at(&m, "fit")) {
    std::vector<Row> fr;
    add_row(fr, "fitted (Ceres)", at(fit, "fitted"));
    add_row(fr, "converged", at(fit, "converged"));
    add_row(fr, "iterations", at(fit, "iterations"));
    add_row(fr, "relative residual", at(fit, "relative_residual"));
    add_row(fr, "max error on the fit grid", at(fit, "max_grid_error"));
    add_row(fr, "max error at check frequencies (representable part of D)", at(fit, "max_check_error"));
    add_row(fr, "part of D not representable by point masses", at(fit, "unrepresentable_fraction"));
    add_row(fr, "max error against D, all entries", at(fit, "max_check_error_full"));
    add_row(fr, "max error against D, lateral and pitch entries", at(fit, "max_check_error_lateral_pitch"));
    add_row(fr, "high-frequency error", at(fit, "high_frequency_error"));
    add_row(fr, "static error", at(fit, "static_error"));
    add_row(fr, "termination", at(fit, "termination"));
    s += "<h4>Fit of D<sub>mech</sub>(&omega;) to D(&omega;)</h4>\n" + kv_table(fr);
    for (const char* key : {"warnings", "notes"}) {
      const auto list = strings(at(fit, key));
      if (list.empty()) continue;
      s += std::string("<ul class=\"") + (std::string(key) == "warnings" ? "warn" : "notes") + "\">";
      for (const auto& w : list) s += "<li>" + html_escape(w) + "</li>";
      s += "</ul>\n";
    }
  }
  return s;
}

std::string section_equivalent(const json& r, const ReportGeometry& g) {
  std::string s = h2("equivalent");
  const json* em = at(r, "equivalent_model");
  if (!em || !em->is_object())
    return s + not_computed("equivalent mechanical models (run <code>sloshfem analyze</code>)") + "</section>\n";
  std::vector<std::string> types;
  for (const char* t : {"spring_mass", "pendulum"})
    if (at(em, t) && at(em, t)->is_object()) types.push_back(t);
  if (types.empty() && at(em, "oscillators")) types.push_back("");  // a single model at the top level
  s += "<p>Fixed mass m<sub>0</sub> plus one oscillator per lateral mode or degenerate pair (NASA SP-106 / Dodge form); "
       "its dynamic mass D<sub>mech</sub>(&omega;) reproduces D(&omega;) of the reduced model. Heights are measured "
       "along up from the liquid cg.</p>\n";
  for (const char* key : {"warnings", "notes"}) {
    const auto list = strings(at(em, key));
    if (list.empty()) continue;
    s += "<ul class=\"warn\">";
    for (const auto& w : list) s += "<li>" + html_escape(w) + "</li>";
    s += "</ul>\n";
  }
  if (types.empty()) return s + not_computed("neither a spring&ndash;mass nor a pendulum model is present") + "</section>\n";
  for (const auto& type : types) {
    const json& m = type.empty() ? *em : *at(em, type);
    const std::string t = type.empty() ? str(at(&m, "type")).value_or("model") : type;
    s += "<h3>" + model_title(t) + "</h3>\n" + equivalent_tables(m, t);
  }
  s += "<h3>Sketch (to scale)</h3>\n<div class=\"figures\">\n";
  const bool profile = g.tank_profile.rows() >= 3;
  for (const auto& type : types) {
    const json& m = type.empty() ? *em : *at(em, type);
    const std::string t = type.empty() ? str(at(&m, "type")).value_or("model") : type;
    std::vector<std::string> off;
    const std::string svg = sketch_svg(m, t, g, r, off);
    if (svg.empty()) continue;
    std::string note;
    for (std::size_t i = 0; i < off.size(); ++i) note += (i ? "; " : "") + html_escape(off[i]);
    s += "<figure>" + svg + "<figcaption>" + model_title(t) +
         ": tank section, liquid (blue), fixed mass (square), slosh masses (discs, area &prop; mass)" +
         (t == "pendulum" ? ", hinges (triangles)" : ", springs to the wall") +
         (note.empty() ? std::string() : ". Outside the sketch (lateral, up): " + note) + ".</figcaption></figure>\n";
  }
  s += "</div>\n";
  if (!profile) s += "<p class=\"missing\">Tank outline not available: masses drawn without the tank.</p>\n";
  return s + "</section>\n";
}

std::string section_dynamic_mass(const json& r) {
  std::string s = h2("dynamic-mass");
  const auto curves = dynamic_mass_curves(r);
  if (!curves) s += not_computed("the dynamic mass D(&omega;) (run <code>sloshfem analyze</code>)");
  else {
    s += "<p>Load the tank applies to the liquid per unit prescribed acceleration, L = D(&omega;) u&Prime; + K<sub>s</sub> u "
         "(force at &xi;, moment about &xi;, body axes); log magnitude versus frequency, from the " + curves->source +
         ". Dashed red lines: sloshing poles &omega;<sub>n</sub>/2&pi;.</p>\n<div class=\"figures\">\n";
    for (std::size_t k = 0; k < curves->series.size(); ++k)
      s += "<figure>" +
           log_plot_svg(curves->f, curves->series[k].second, curves->poles_hz, curves->series[k].first,
                        k < curves->units.size() ? curves->units[k] : "", int(k)) +
           "<figcaption>" + curves->series[k].first + (k == 0 && curves->series.size() == 2 ? " (lateral)" : "") +
           (k == 1 && curves->series.size() == 2 ? " (pitch)" : "") + "</figcaption></figure>\n";
    s += "</div>\n";
    if (const json* dm = at(r, "dynamic_mass")) {
      std::vector<Row> rows;
      add_row(rows, "reference point &xi;", at(dm, "reference_point"), "m");
      add_row(rows, "convention", at(dm, "convention"));
      const std::vector<std::string> dofs = strings(at(dm, "dof_names"));
      const std::vector<std::string>& names = dofs.size() == 6 ? dofs : std::vector<std::string>{};
      if (const auto pw = vec(at(dm, "pole_omega")); pw && pw->size() > 0) {
        std::string poles;
        for (Eigen::Index n = 0; n < pw->size(); ++n) poles += (n ? ", " : "") + fmt((*pw)[n] / kTwoPi);
        rows.push_back({"poles &omega;<sub>n</sub>/2&pi;", poles, "Hz"});
      }
      for (const auto& [key, label] : std::vector<std::pair<const char*, const char*>>{
               {"high_frequency_mass", "D(&infin;), the rigid (impulsive) part"},
               {"low_frequency_mass", "D(0)"},
               {"static_stiffness", "K<sub>s</sub> (hydrostatic stiffness)"}})
        if (const auto D = mat(at(dm, key)); D && D->rows() == 6 && D->cols() == 6)
          rows.push_back({label, matrix_html(*D, names, names), ""});
      add_row(rows, "table", at(dm, "csv"));
      if (!rows.empty()) s += kv_table(rows);
    }
  }
  s += "<h3>State-space model</h3>\n";
  const json* ss = at(r, "state_space");
  if (!ss) s += not_computed("the state-space model (run <code>sloshfem analyze</code>)");
  else {
    std::vector<Row> rows;
    for (const char* k : {"A", "B", "C", "D"})
      if (const auto m = mat(at(ss, k)))
        rows.push_back({k, fmt_int(m->rows()) + " &times; " + fmt_int(m->cols()), ""});
    for (const auto& [label, keys] : std::vector<std::pair<std::string, std::pair<const char*, const char*>>>{
             {"states", {"state_names", "states"}}, {"inputs", {"input_names", "inputs"}}, {"outputs", {"output_names", "outputs"}}}) {
      const json* v = at_any(ss, {keys.first, keys.second});
      if (v) rows.push_back({label, value_html(*v), ""});
    }
    add_row(rows, "reference point", at(ss, "reference_point"), "m");
    s += "<p>x&prime; = A x + B u, y = C x + D u with u the tank accelerations and y the load (force at &xi;, moment "
         "about &xi;); add K<sub>s</sub> (&xi;, &theta;) for the hydrostatic part.</p>\n" + kv_table(rows);
  }
  return s + "</section>\n";
}

std::string section_validation(const json& r) {
  std::string s = h2("validation");
  const json* v = at(r, "validation");
  const json* list = v && v->is_object() ? at_any(v, {"rows", "cases", "checks"}) : v;
  if (!list || !list->is_array() || list->empty())
    return s + not_computed("no <code>validation</code> block (analyze adds one when the tank is an analytic case: upright cylinder, rectangular box)") +
           "</section>\n";
  int passed = 0, total = 0;
  std::string rows;
  for (const json& row : *list) {
    std::optional<bool> ok = boolean(at(&row, "passed"));
    const auto err = num(at(&row, "relative_error")), tol = num(at(&row, "tolerance"));
    if (!ok && err && tol) ok = *err <= *tol;
    ++total;
    if (ok.value_or(false)) ++passed;
    rows += "<tr><td class=\"t\">" + num_cell(at_any(&row, {"case", "case_name"})) + "</td><td class=\"t\">" +
            num_cell(at(&row, "quantity")) +
            "</td><td>" + num_cell(at(&row, "exact")) + "</td><td>" + num_cell(at(&row, "computed")) + "</td><td>" +
            num_cell(at(&row, "relative_error")) + "</td><td>" + num_cell(at(&row, "tolerance")) + "</td><td class=\"" +
            (ok ? (*ok ? "pass\">PASS" : "fail\">FAIL") : "\">&mdash;") + "</td></tr>\n";
  }
  s += "<p class=\"" + std::string(passed == total ? "pass" : "fail") + "\">" + fmt_int(passed) + " of " + fmt_int(total) +
       " checks passed.</p>\n<table class=\"data\"><tr><th>case</th><th>quantity</th><th>exact</th><th>computed</th>"
       "<th>relative error</th><th>tolerance</th><th>status</th></tr>\n" + rows + "</table>\n";
  return s + "</section>\n";
}

std::string section_timings(const json& r) {
  std::string s = h2("timings");
  const json* t = at(r, "timings");
  if (!t || !t->is_object() || t->empty()) s += not_computed("timings");
  else {
    std::vector<Row> rows;
    double total = 0.0;
    for (auto it = t->begin(); it != t->end(); ++it) {
      if (it.value().is_number()) total += it.value().get<double>();
      rows.push_back({html_escape(it.key()), value_html(it.value()), it.value().is_number() ? "s" : ""});
    }
    if (!t->contains("total")) rows.push_back({"<em>sum of the stages</em>", fmt(total), "s"});
    s += kv_table(rows);
  }
  s += "<h3>Software</h3>\n";
  std::vector<Row> rows;
  if (const json* sw = at(r, "software"); sw && sw->is_object()) flatten(*sw, "", rows);
  add_row(rows, "results schema", at(r, "schema"));
  s += rows.empty() ? not_computed("software versions") : kv_table(rows);
  return s + "</section>\n";
}

std::string section_other(const json& r) {
  static const std::set<std::string> known = {
      "schema",      "software",        "input",         "liquid",         "free_surface",     "mesh",
      "modes",       "modal_solver",    "timings",       "liquid_inertia", "stokes_zhukovsky", "reduced_model",
      "coupled_modes", "dynamic_mass",  "state_space",   "equivalent_model", "validation"};
  std::vector<Row> rows;
  if (r.is_object())
    for (auto it = r.begin(); it != r.end(); ++it)
      if (!known.count(it.key())) rows.push_back({html_escape(it.key()), value_html(it.value(), 1), ""});
  if (rows.empty()) return "";
  return "<section id=\"other\">\n<h2>Other results</h2>\n" + kv_table(rows) + "</section>\n";
}

const char* kStyle = R"CSS(
body { font-family: "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; font-size: 14px; color: #1d1d1d;
       max-width: 1180px; margin: 0 auto; padding: 16px 24px 48px; background: #fcfcfc; }
h1 { font-size: 24px; margin: 8px 0 4px; }
h2 { font-size: 19px; border-bottom: 2px solid #1f5fa8; padding-bottom: 3px; margin-top: 30px; }
h3 { font-size: 16px; margin: 18px 0 6px; }
h4 { font-size: 14px; margin: 12px 0 4px; }
p.summary { color: #333; margin: 0 0 8px; }
nav ol { columns: 2; font-size: 13px; }
table { border-collapse: collapse; margin: 6px 0 10px; }
th, td { padding: 3px 8px; text-align: left; vertical-align: top; }
table.kv th { font-weight: normal; color: #444; background: #f0f3f7; }
table.kv td.unit { color: #666; font-size: 12px; }
table.kv, table.data { border: 1px solid #c9d2dc; }
table.kv tr, table.data tr { border-bottom: 1px solid #e1e6ec; }
table.data th { background: #1f5fa8; color: #fff; font-weight: 600; font-size: 13px; }
table.data td { text-align: right; font-variant-numeric: tabular-nums; }
table.data td.t { text-align: left; }
table.data tr:nth-child(even) td { background: #f4f7fa; }
table.matrix { border-left: 2px solid #555; border-right: 2px solid #555; margin: 2px 0; }
table.matrix td { text-align: right; font-variant-numeric: tabular-nums; padding: 1px 6px; }
table.matrix th { color: #666; font-weight: normal; font-size: 12px; }
.missing { color: #8a6d00; background: #fff8dc; border-left: 4px solid #e0b400; padding: 4px 8px; }
.warn { color: #8a2f00; }
ul.warn li, ul.notes li { margin: 2px 0; }
td.pass, p.pass { color: #17692f; font-weight: 600; }
td.fail, p.fail { color: #b0171f; font-weight: 600; }
.explain { background: #eef4fb; border-left: 4px solid #1f5fa8; padding: 6px 10px; }
.figures { display: flex; flex-wrap: wrap; gap: 12px; }
figure { margin: 4px; }
figcaption { font-size: 12px; color: #333; text-align: center; max-width: 460px; }
svg text { font-family: "DejaVu Sans", Arial, sans-serif; }
svg .tick { font-size: 10px; fill: #333; }
svg .axis { font-size: 12px; fill: #111; }
svg .label { font-size: 11px; fill: #111; }
code { background: #eef0f2; padding: 0 3px; }
footer { margin-top: 36px; color: #666; font-size: 12px; }
@media print { body { background: #fff; } section { break-inside: avoid-page; } }
)CSS";

std::string summary_line(const json& r) {
  std::vector<std::string> parts;
  if (const auto shape = str(at_path(&r, {"input", "shape"}))) parts.push_back(html_escape(*shape) + " tank");
  if (const json* fill = at_path(&r, {"input", "fill"}); fill && fill->is_object())
    for (auto it = fill->begin(); it != fill->end(); ++it)
      if (it.value().is_number()) parts.push_back("fill " + html_escape(it.key()) + " " + fmt(it.value().get<double>()));
  if (const auto m = num(at_path(&r, {"liquid", "mass"}))) parts.push_back("liquid mass " + fmt(*m) + " kg");
  if (const json* modes = at(r, "modes"); modes && modes->is_array() && !modes->empty())
    if (const auto f = num(at(&(*modes)[0], "frequency_hz")))
      parts.push_back("first sloshing frequency " + fmt(*f) + " Hz (" + fmt_int(long(modes->size())) + " modes)");
  if (const auto t = num(at_path(&r, {"mesh", "tetrahedra"}))) parts.push_back(fmt(*t, 8) + " tetrahedra");
  std::string s;
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i ? " &middot; " : "") + parts[i];
  return s;
}

template <class F>
std::string guarded(const std::string& id, F&& render) {
  try {
    return render();
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    return h2(id) + "<p class=\"missing\">This section could not be rendered: " + html_escape(e.what()) +
           "</p>\n</section>\n";
  } catch (...) {
    return h2(id) + "<p class=\"missing\">This section could not be rendered.</p>\n</section>\n";
  }
}

}  // namespace

std::string render_report_html(const json& results, const ReportGeometry& geometry) {
  const json empty = json::object();
  const json& r = results.is_object() ? results : empty;
  std::string title = "sloshfem report";
  if (const auto file = str(at_path(&r, {"input", "file"}))) title += " \xe2\x80\x94 " + *file;
  std::string out;
  out.reserve(1 << 20);
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
         html_escape(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  std::string summary;
  try {
    summary = summary_line(r);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (...) {
  }
  out += "<header>\n<h1>" + html_escape(title) + "</h1>\n<p class=\"summary\">" + summary + "</p>\n";
  out += "<nav><ol>";
  for (const auto& s : sections()) out += "<li><a href=\"#" + s.id + "\">" + s.title + "</a></li>";
  out += "</ol></nav>\n</header>\n<main>\n";
  out += guarded("inputs", [&] { return section_inputs(r); });
  out += guarded("liquid", [&] { return section_liquid(r); });
  out += guarded("mesh", [&] { return section_mesh(r); });
  out += guarded("modes", [&] { return section_modes(r); });
  out += guarded("elevation", [&] { return section_elevation(r, geometry); });
  out += guarded("inertia", [&] { return section_inertia(r); });
  out += guarded("reduced", [&] { return section_reduced(r); });
  out += guarded("equivalent", [&] { return section_equivalent(r, geometry); });
  out += guarded("dynamic-mass", [&] { return section_dynamic_mass(r); });
  out += guarded("validation", [&] { return section_validation(r); });
  out += guarded("timings", [&] { return section_timings(r); });
  out += guarded("other", [&] { return section_other(r); });
  std::string schema = "unknown schema";
  if (const auto sc = str(at(r, "schema"))) schema = *sc;
  out += "</main>\n<footer>Generated by sloshfem from results.json (" + html_escape(schema) +
         "). Self-contained: inline CSS and SVG, no scripts, no external resources. SI units; angles in degrees.</footer>\n"
         "</body>\n</html>\n";
  return out;
}

// ---------------------------------------------------------------------------------------------
// Geometry for the plots.

ReportGeometry make_report_geometry(const TankGeometry& geometry, const LiquidMesh& mesh,
                                    const Eigen::VectorXi& surface_nodes, const Eigen::MatrixXd& zeta, int max_modes) {
  ReportGeometry g;
  const Eigen::Vector3d up = mesh.plane.up.normalized();
  Eigen::Vector3d lateral_x = Eigen::Vector3d::UnitX() - up.x() * up;
  if (lateral_x.norm() < 1e-6) lateral_x = Eigen::Vector3d::UnitY() - up.y() * up;
  lateral_x.normalize();
  const Eigen::Vector3d lateral_y = up.cross(lateral_x);
  g.surface_axes.col(0) = lateral_x;
  g.surface_axes.col(1) = lateral_y;

  // Free surface: P1 vertices of the tagged facets.
  const Eigen::Index nv = mesh.vertices.rows();
  if (mesh.has_free_surface) {
    std::vector<int> compact(std::size_t(nv), -1);
    std::vector<int> order;
    std::vector<Eigen::Vector3i> triangles;
    for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f) {
      if (f >= mesh.facet_tags.size() || mesh.facet_tags[f] != int(BoundaryTag::free_surface)) continue;
      Eigen::Vector3i t;
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.facets(f, k);
        if (compact[std::size_t(v)] < 0) {
          compact[std::size_t(v)] = int(order.size());
          order.push_back(v);
        }
        t[k] = compact[std::size_t(v)];
      }
      triangles.push_back(t);
    }
    g.surface_points.resize(Eigen::Index(order.size()), 2);
    for (std::size_t i = 0; i < order.size(); ++i) {
      const Eigen::Vector3d x = mesh.vertices.row(order[i]).transpose();
      g.surface_points(Eigen::Index(i), 0) = lateral_x.dot(x);
      g.surface_points(Eigen::Index(i), 1) = lateral_y.dot(x);
    }
    g.surface_triangles.resize(Eigen::Index(triangles.size()), 3);
    for (std::size_t t = 0; t < triangles.size(); ++t) g.surface_triangles.row(Eigen::Index(t)) = triangles[t].transpose();
    const Eigen::Index modes = std::min<Eigen::Index>(std::max(0, max_modes), zeta.cols());
    if (modes > 0 && zeta.rows() == surface_nodes.size()) {
      g.surface_elevation = Eigen::MatrixXd::Zero(Eigen::Index(order.size()), modes);
      for (Eigen::Index k = 0; k < surface_nodes.size(); ++k) {
        const int node = surface_nodes[k];
        if (node < 0 || node >= nv || compact[std::size_t(node)] < 0) continue;
        g.surface_elevation.row(compact[std::size_t(node)]) = zeta.row(k).head(modes);
      }
    }
    g.free_surface_height = mesh.plane.offset;
  }

  // Tank section in the plane through the liquid cg containing the axis and up.
  Eigen::Vector3d axis = geometry.axis_direction();
  Eigen::Vector3d lateral = axis - axis.dot(up) * up;
  lateral = lateral.norm() > 1e-6 ? Eigen::Vector3d(lateral.normalized()) : lateral_x;
  g.profile_lateral = lateral;
  g.profile_up = up;
  const Moments moments = mesh_moments(mesh);
  Eigen::Vector3d centre = moments.volume > 0 ? moments.centroid() : Eigen::Vector3d(mesh.vertices.colwise().mean().transpose());
  if (!(geometry.implicit(centre) < 0)) centre = mesh.vertices.colwise().mean().transpose();
  const double reach = 2.0 * geometry.size_scale();
  const int rays = 720, steps = 400;
  std::vector<Eigen::Vector2d> profile;
  for (int k = 0; k < rays; ++k) {
    const double angle = kTwoPi * k / rays;
    const Eigen::Vector3d d = std::cos(angle) * lateral + std::sin(angle) * up;
    double inside = 0.0, outside = -1.0;
    for (int i = 1; i <= steps; ++i) {
      const double t = reach * i / steps;
      if (geometry.implicit(centre + t * d) > 0) {
        outside = t;
        break;
      }
      inside = t;
    }
    if (outside < 0) continue;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (inside + outside);
      (geometry.implicit(centre + mid * d) > 0 ? outside : inside) = mid;
    }
    const Eigen::Vector3d x = centre + 0.5 * (inside + outside) * d;
    profile.emplace_back(lateral.dot(x), up.dot(x));
  }
  g.tank_profile.resize(Eigen::Index(profile.size()), 2);
  for (std::size_t i = 0; i < profile.size(); ++i) g.tank_profile.row(Eigen::Index(i)) = profile[i].transpose();
  return g;
}

}  // namespace sloshfem
