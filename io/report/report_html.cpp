#include "io/report/report_html.hpp"

#include "io/report/format.hpp"
#include "io/report/json_view.hpp"
#include "io/report/sections.hpp"

namespace sloshfem {
namespace {

using namespace report;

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
  if (const auto m = liquid_mass_of(r)) parts.push_back("liquid mass " + fmt(*m) + " kg");
  if (const json* modes = at(r, "modes"); modes && modes->is_array() && !modes->empty())
    if (const auto f = num(at(&(*modes)[0], "frequency_hz")))
      parts.push_back("first sloshing frequency " + fmt(*f) + " Hz (" + fmt_int(long(modes->size())) + " modes)");
  // The mesh that was solved: a meridian run's section, never its revolved picture mesh.
  if (const json* m = at(r, "meridian"); m && m->is_object()) {
    std::string mesh = "solved on the meridian section";
    if (const auto t = num(at(m, "triangles"))) mesh += " (" + fmt(*t, 8) + " triangles";
    if (const auto p = num(at(m, "order"))) mesh += ", P" + fmt_int(long(*p));
    if (num(at(m, "triangles"))) mesh += ")";
    parts.push_back(mesh);
  } else if (const auto t = num(at_path(&r, {"mesh", "tetrahedra"}))) {
    parts.push_back("solved on the 3-D mesh (" + fmt(*t, 8) + " tetrahedra)");
  }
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
  out += guarded("gnc", [&] { return section_gnc(r); });
  out += guarded("inputs", [&] { return section_inputs(r); });
  out += guarded("liquid", [&] { return section_liquid(r); });
  out += guarded("mesh", [&] { return section_mesh(r); });
  out += guarded("modes", [&] { return section_modes(r); });
  out += guarded("elevation", [&] { return section_elevation(r, geometry); });
  out += guarded("inertia", [&] { return section_inertia(r); });
  out += guarded("reduced", [&] { return section_reduced(r); });
  out += guarded("equivalent", [&] { return section_equivalent(r, geometry); });
  out += guarded("damping", [&] { return section_damping(r); });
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

}  // namespace sloshfem
