// The sections of report.html, one function each; every one renders from the blocks present in
// results.json and says "Not computed" for a missing one.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/report/html.hpp"
#include "io/report/report_html.hpp"

namespace sloshfem::report {

using json = nlohmann::json;

struct Section {
  std::string id, title;  // title: HTML (constant text)
};
// The sections in document order (the table of contents).
const std::vector<Section>& sections();
// Opening <section> and <h2> of section `id`.
std::string h2(const std::string& id);
// The liquid mass m_L of the models (stokes_zhukovsky.liquid_mass, from the curved geometry), or
// the mesh's liquid.mass when the coupling stage did not run.
std::optional<double> liquid_mass_of(const json& r);
// Rows "a.b.c" for the leaves of a nested object (3 levels).
void flatten(const json& j, const std::string& prefix, std::vector<Row>& rows, int depth = 0);

std::string section_gnc(const json& r);
std::string section_damping(const json& r);
std::string section_inputs(const json& r);
std::string section_liquid(const json& r);
std::string section_mesh(const json& r);
std::string section_modes(const json& r);
std::string section_elevation(const json& r, const ReportGeometry& g);
std::string section_inertia(const json& r);
std::string section_reduced(const json& r);
std::string section_equivalent(const json& r, const ReportGeometry& g);
std::string section_dynamic_mass(const json& r);
std::string section_validation(const json& r);
std::string section_timings(const json& r);
// Any top-level block the other sections do not show, listed generically ("" when none).
std::string section_other(const json& r);

}  // namespace sloshfem::report
