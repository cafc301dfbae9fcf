// The HTML pages besides report.html (io/report/report_html.hpp): sweep_report.html,
// schedule_report.html and vehicle_report.html. Self-contained (inline CSS and SVG).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fem/tank.hpp"
#include "io/results/sweep_tables.hpp"

namespace sloshfem {

// Self-contained HTML (inline SVG) with one plot per quantity versus fill level.
std::string sweep_report_html(const SweepTable& table, const TankProblem& base, const SweepOptions& options);

// Plots of every column versus the first one, and the table, as self-contained HTML.
std::string schedule_report_html(const std::string& title, const std::vector<std::string>& columns,
                                 const std::vector<std::string>& units, const std::vector<std::vector<double>>& rows);

// Self-contained HTML: one section per tank and the vehicle level (io/report/vehicle_report.cpp).
std::string vehicle_report_html(const nlohmann::json& results);

}  // namespace sloshfem
