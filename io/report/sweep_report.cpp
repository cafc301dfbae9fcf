// sweep_report.html and schedule_report.html: one plot per column versus the first, and the table.
#include <sstream>

#include "io/report/format.hpp"
#include "io/report/pages.hpp"
#include "io/report/series.hpp"

namespace sloshfem {

std::string sweep_report_html(const SweepTable& table, const TankProblem& base, const SweepOptions& options) {
  using report::fmt;
  std::ostringstream html;
  html << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>sloshfem sweep</title><style>"
          "body{font-family:sans-serif;margin:2em;color:#222}.plot{display:inline-block;margin:0.5em}"
          "text{font-size:11px}</style></head><body><h1>Fill-level sweep</h1>";
  html << "<p>Tank file: " << html_escape(base.source_file) << ". Apparent acceleration " << fmt(base.gravity.norm())
       << " m/s<sup>2</sup>. Frequencies scale as &radic;g; masses, heights and pendulum lengths do not depend on g."
       << " Modes are matched by shape across fill levels (azimuthal number and nodal circles in a tank of"
          " revolution, direction of motion otherwise), not by their rank in frequency.</p>";
  html << report::series_plots_and_table(table.columns, table.units, table.rows, 5);
  html << "<p>" << options.fills.size() << " fill levels.";
  for (const auto& [fill, why] : table.skipped)
    html << " Level " << fmt(fill) << " was skipped: " << html_escape(why) << ".";
  html << "</p></body></html>\n";
  return html.str();
}

std::string schedule_report_html(const std::string& title, const std::vector<std::string>& columns,
                                 const std::vector<std::string>& units, const std::vector<std::vector<double>>& rows) {
  std::ostringstream html;
  html << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>" << html_escape(title)
       << "</title><style>body{font-family:sans-serif;margin:2em;color:#222}.plot{display:inline-block;margin:0.5em}"
          "text{font-size:11px}td,th{padding:2px 5px}</style></head><body><h1>"
       << html_escape(title) << "</h1><p>Every quantity versus " << html_escape(columns[0])
       << ". Per tank, the modes are matched by shape along the schedule (not by rank in frequency).</p>";
  html << report::series_plots_and_table(columns, units, rows, 10);
  html << "</body></html>\n";
  return html.str();
}

}  // namespace sloshfem
