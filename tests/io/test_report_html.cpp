// report.html rendering (issue 7, deliverable 2): render_report_html on a hand-built document
// with every section and on a mesh-only one: balanced tags (a small nesting checker), every section
// title, no "nan"/"inf" text, valid entities, hostile strings escaped, no script or external
// resource; robust to missing keys, wrong types and non-finite numbers; make_report_geometry on a
// meshed cylinder; the reports of real `modes` and `analyze` runs.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "fem/fe_space.hpp"
#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"
#include "io/report/report_html.hpp"
#include "io/results/gnc_summary.hpp"
#include "io/app/sweep.hpp"
#include "tests/report_test_support.hpp"
#include "tests/cli_harness.hpp"
#include "io/report/pages.hpp"

namespace {

using namespace sloshfem::report_test;
using nlohmann::json;
using sloshfem::ReportGeometry;
using sloshfem::render_report_html;

// ---------------------------------------------------------------------------------------------
// Test documents.

json vec3(double x, double y, double z) { return json::array({x, y, z}); }
json matrix(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

// Mesh-only document, the shape of `sloshfem mesh` output (upright cylinder R = 1, h = 1).
json minimal_document() {
  json r;
  r["schema"] = "sloshfem.results/1";
  r["software"] = {{"name", "sloshfem"}, {"version", "0.1.0"}};
  r["input"] = {{"file", "tank & <co>.yaml"},
                {"shape", "cylinder"},
                {"origin", vec3(0, 0, 0)},
                {"axis", vec3(0, 0, 1)},
                {"fill", {{"height", 1.0}}},
                {"density", 1000.0},
                {"gravity", vec3(0, 0, -9.81)},
                {"mesh", {{"size", 0.1}, {"order", 2}, {"curved", true}}},
                {"modes", 10}};
  r["liquid"] = {{"density", 1000.0},
                 {"volume", 3.1364},
                 {"mass", 3136.4},
                 {"cg", vec3(0, 0, 0.5)},
                 {"frozen_inertia", matrix(Eigen::Vector3d(1044.2, 1044.2, 1565.6).asDiagonal().toDenseMatrix())},
                 {"fill_height", 1.0},
                 {"fill_fraction", 0.5},
                 {"volume_relative_error", 1.6e-3}};
  r["free_surface"] = {{"present", true}, {"area", 3.1355}, {"centroid", vec3(0, 0, 1)}, {"normal", vec3(0, 0, 1)}, {"offset", 1.0}};
  r["mesh"] = {{"size", 0.1},      {"tetrahedra", 8668}, {"vertices", 1844},       {"boundary_facets", 1726},
               {"order", 2},       {"curved", true},     {"dofs", 13218},          {"free_surface_dofs", 783},
               {"min_dihedral_deg", 12.03}, {"max_dihedral_deg", 162.4}, {"volume_relative_error", 1.6e-3}};
  r["timings"] = {{"mesh", 0.43}};
  return r;
}

// Every section, with hostile strings in the places a string is printed.
json full_document() {
  json r = minimal_document();
  r["input"]["file"] = "tanks/" + kHostile + ".yaml";
  const double g = 9.81, R = 1.0, h = 1.0;
  const double k[] = {1.841184, 1.841184, 3.054237, 3.054237, 3.831706, 5.331443};
  const int m_az[] = {1, 1, 2, 2, 0, 1};
  json modes = json::array();
  std::vector<double> omega;
  for (int n = 0; n < 6; ++n) {
    const double lambda = k[n] / R * std::tanh(k[n] * h / R);
    const double w = std::sqrt(g * lambda);
    omega.push_back(w);
    const double slosh = m_az[n] == 1 ? 3136.4 * 2 * R * std::tanh(k[n] * h / R) / (k[n] * (k[n] * k[n] - 1) * h) : 0.0;
    modes.push_back({{"index", n + 1},
                     {"lambda", lambda},
                     {"omega", w},
                     {"frequency_hz", w / (2 * std::numbers::pi)},
                     {"modal_mass", 1000.0 / lambda},
                     {"slosh_mass", n % 2 == 0 ? vec3(slosh, 0, 0) : vec3(0, slosh, 0)},
                     {"coupling", vec3(0, 0, 0)},
                     {"group", n / 2},
                     {"azimuthal_m", m_az[n]},
                     {"azimuthal_purity", 0.99999},
                     {"radial_index", 0}});
  }
  r["modes"] = modes;
  r["modal_solver"] = {{"method", "shift_invert"}, {"max_relative_residual", 1e-12}, {"max_orthonormality_error", 3e-15}};
  r["liquid_inertia"] = {{"reference_point", vec3(0, 0, 0.5)},
                         {"reference", "frozen liquid cg (no body block)"},
                         {"I_l", matrix(Eigen::Vector3d(390.0, 390.0, 0.0).asDiagonal().toDenseMatrix())},
                         {"frozen_inertia", matrix(Eigen::Vector3d(1047.2, 1047.2, 1570.8).asDiagonal().toDenseMatrix())},
                         {"ratio", 0.33}};
  r["stokes_zhukovsky"] = {{"x0", vec3(0, 0, 1)},
                           {"x_F", vec3(0, 0, 0.5)},
                           {"ell0", vec3(0, 0, 0)},
                           {"residuals", {{"alpha_minus_X", 1e-14}, {"tech_prop_i_rotation", 2e-15}}}};
  // Reduced model N = 2 with a body: dof names and M, K.
  const int N = 2, size = N + 6;
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(size, size) * 1000.0, K = Eigen::MatrixXd::Zero(size, size);
  K(0, 0) = K(1, 1) = 1000.0 * g;
  json names = json::array({"a1", "a2", "xi_x", "xi_y", "xi_z", "theta_x", "theta_y", kHostile});
  r["reduced_model"] = {{"num_modes", N},        {"available_modes", 6}, {"truncation", "N chosen by the truncation study"},
                        {"gravity_stiffness", true}, {"dof_names", names},
                        {"dof_units", json::array({"m^2", "m^2", "m", "m", "m", "rad", "rad", "rad"})},
                        {"M", matrix(M)},          {"K", matrix(K)}};
  r["coupled_modes"] = json::array({{{"label", "translation x"}, {"kind", "rigid_translation"}, {"omega", 0.0}, {"frequency_hz", 0.0}},
                                    {{"label", kHostile}, {"kind", "oscillation"}, {"omega", 4.3}, {"frequency_hz", 4.3 / (2 * std::numbers::pi)},
                                     {"sloshing_fraction", 0.7}}});
  // Dynamic mass and state space of two lateral pairs (coupling/dynamic_mass.hpp, state_space.hpp).
  Eigen::MatrixXd Dinf = Eigen::MatrixXd::Zero(6, 6);
  Dinf.diagonal() << 1500, 1500, 3136.4, 500, 500, 10;
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(6, 4);
  const double mu[] = {571.2, 571.2, 330.0, 330.0};
  const double slosh[] = {1357.8, 1357.8, 61.0, 61.0};
  for (int n = 0; n < 4; ++n) {
    const double c = std::sqrt(slosh[n] * mu[n]);
    const int axis = n % 2;  // x, y
    W(axis, n) = c;
    W(axis == 0 ? 4 : 3, n) = (axis == 0 ? 1.0 : -1.0) * c * 0.3;
  }
  json pole_omega = json::array({omega[0], omega[1], omega[2], omega[3]});
  r["dynamic_mass"] = {{"reference_point", vec3(0, 0, 0.5)},
                       {"dof_names", json::array({"xi_x", "xi_y", "xi_z", "theta_x", "theta_y", "theta_z"})},
                       {"convention", "load the tank applies to the liquid"},
                       {"high_frequency_mass", matrix(Dinf)},
                       {"pole_omega", pole_omega}};
  // State space of the same model (A, B, C, D of coupling/state_space.hpp).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(8, 8), B = Eigen::MatrixXd::Zero(8, 6), C = Eigen::MatrixXd::Zero(6, 8);
  for (int n = 0; n < 4; ++n) {
    A(n, 4 + n) = 1.0;
    A(4 + n, n) = -omega[n] * omega[n];
    B.row(4 + n) = -W.col(n).transpose() / mu[n];
    C.col(n) = -W.col(n) * omega[n] * omega[n];
  }
  r["state_space"] = {{"schema", "sloshfem.state_space/1"}, {"A", matrix(A)}, {"B", matrix(B)}, {"C", matrix(C)},
                      {"D", matrix(Dinf)},
                      {"input_names", json::array({"xi_x_ddot", "xi_y_ddot", "xi_z_ddot", "theta_x_ddot", "theta_y_ddot", "theta_z_ddot"})},
                      {"output_names", json::array({"F_x", "F_y", "F_z", "M_x", "M_y", "M_z"})},
                      {"state_names", json::array({"a1_rel", "a2_rel", "a3_rel", "a4_rel", "a1_rel_dot", "a2_rel_dot", "a3_rel_dot", "a4_rel_dot"})}};
  // Equivalent models in the form of io/results/equivalent_export.hpp.
  const auto model = [&](const std::string& type) {
    json osc = json::array();
    const double L1 = g / (omega[0] * omega[0]), L2 = g / (omega[2] * omega[2]);
    osc.push_back({{"index", 1}, {"direction", "xy"}, {"modes", json::array({1, 2})}, {"axis", vec3(1, 0, 0)},
                   {"mass", 1357.8}, {"mass_fraction", 1357.8 / 3136.4}, {"omega", omega[0]},
                   {"frequency_hz", omega[0] / (2 * std::numbers::pi)}, {"stiffness", 1357.8 * omega[0] * omega[0]},
                   {"length", L1}, {"mass_height_above_cg", 0.35}, {"hinge_height_above_cg", 0.35 + L1},
                   {"mass_height_above_bottom", 0.85}, {"hinge_height_above_bottom", 0.85 + L1}, {"lateral_offset", 0.0},
                   {"mass_position", vec3(0, 0, 0.85)}, {"hinge_position", vec3(0, 0, 0.85 + L1)}});
    osc.push_back({{"index", 2}, {"direction", "xy"}, {"modes", json::array({3, 4})}, {"axis", vec3(1, 0, 0)},
                   {"mass", 61.0}, {"mass_fraction", 61.0 / 3136.4}, {"omega", omega[2]},
                   {"frequency_hz", omega[2] / (2 * std::numbers::pi)}, {"stiffness", 61.0 * omega[2] * omega[2]},
                   {"length", L2}, {"mass_height_above_cg", 0.48}, {"hinge_height_above_cg", 0.48 + L2},
                   {"mass_height_above_bottom", nullptr}, {"hinge_height_above_bottom", nullptr}, {"lateral_offset", 0.0}});
    return json{{"schema", "sloshfem.equivalent_model/1"},
                {"type", type},
                {"reference", {{"liquid_cg", vec3(0, 0, 0.5)}, {"up", vec3(0, 0, 1)}, {"cg_above_bottom", 0.5}}},
                {"liquid_mass", 3136.4},
                {"g", g},
                {"gravity_stiffness", true},
                {"total_mass", 3136.4},
                {"fixed", {{"mass", 3136.4 - 1357.8 - 61.0}, {"mass_fraction", 0.548}, {"position", vec3(0, 0, 0.1)},
                           {"height_above_cg", -0.4}, {"height_above_bottom", 0.1},
                           {"inertia", matrix(Eigen::Vector3d(200, 200, 0).asDiagonal().toDenseMatrix())}}},
                {"oscillators", osc},
                {"fit", {{"fitted", true}, {"converged", true}, {"iterations", 7}, {"relative_residual", 3e-9},
                         {"warnings", json::array({kHostile})}, {"notes", json::array({"I_0 is indefinite"})}}}};
  };
  r["equivalent_model"] = {{"spring_mass", model("spring_mass")}, {"pendulum", model("pendulum")}};
  r["validation"] = json::array(
      {{{"case", "cylinder h/R=1"}, {"quantity", "f1"}, {"exact", 0.6604}, {"computed", 0.6596}, {"relative_error", 1.2e-3},
        {"tolerance", 5e-3}, {"passed", true}},
       {{"case", kHostile}, {"quantity", "slosh mass 1"}, {"exact", 1.0}, {"computed", 1.5}, {"relative_error", 0.5},
        {"tolerance", 1e-2}, {"passed", false}}});
  r["timings"] = {{"mesh", 0.43}, {"assembly", 0.21}, {"modes", 1.7}, {"stokes_zhukovsky", 0.5}};
  r["simulation"] = {{"steps", 100}, {"report", "line 1\nline <2>"}};
  // The damping estimates and the GNC summary the report leads with (issue 28).
  r["damping"] = {{"note", "ESTIMATE"}, {"liquid_name", "water"}, {"kinematic_viscosity", 1e-6},
                  {"validity", "laminar Stokes layers"}, {"modes", json::array({{{"index", 1}, {"zeta", 0.001},
                  {"method", "boundary_layer"}, {"zeta_wall", 0.0009}, {"zeta_interior", 0.0001}}})}};
  r["gnc_summary"] = sloshfem::gnc_summary_json(r);
  return r;
}

// A unit disc (polar grid) with the shapes of the first four cylinder modes, and the section of
// the upright cylinder R = 1, length 2, filled to h = 1.
ReportGeometry disc_geometry() {
  ReportGeometry g;
  const int rings = 12, sectors = 48;
  std::vector<Eigen::Vector2d> points = {Eigen::Vector2d::Zero()};
  for (int i = 1; i <= rings; ++i)
    for (int j = 0; j < sectors; ++j) {
      const double r = double(i) / rings, t = 2 * std::numbers::pi * j / sectors;
      points.emplace_back(r * std::cos(t), r * std::sin(t));
    }
  const auto id = [&](int ring, int sector) { return ring == 0 ? 0 : 1 + (ring - 1) * sectors + (sector % sectors); };
  std::vector<Eigen::Vector3i> triangles;
  for (int j = 0; j < sectors; ++j) triangles.emplace_back(0, id(1, j), id(1, j + 1));
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < sectors; ++j) {
      triangles.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      triangles.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  g.surface_points.resize(Eigen::Index(points.size()), 2);
  g.surface_elevation.resize(Eigen::Index(points.size()), 4);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double x = points[i].x(), y = points[i].y();
    g.surface_points.row(Eigen::Index(i)) = points[i].transpose();
    g.surface_elevation.row(Eigen::Index(i)) << x, y, x * x - y * y, 2 * x * y;
  }
  g.surface_triangles.resize(Eigen::Index(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t) g.surface_triangles.row(Eigen::Index(t)) = triangles[t].transpose();
  g.tank_profile.resize(4, 2);
  g.tank_profile << -1, 0, 1, 0, 1, 2, -1, 2;
  g.free_surface_height = 1.0;
  return g;
}

// ---------------------------------------------------------------------------------------------
// (a) Rendering.

TEST(ReportHtml, EscapesHtml) {
  EXPECT_EQ(sloshfem::html_escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
}

TEST(ReportHtml, FullDocumentHasEverySection) {
  const std::string html = render_report_html(full_document(), disc_geometry());
  EXPECT_TRUE(well_formed(html));
  for (const auto& title : kSectionTitles) EXPECT_NE(html.find(title), std::string::npos) << title;
  EXPECT_EQ(html.find("Not computed"), std::string::npos) << "every block is present";
  EXPECT_EQ(html.find("could not be rendered"), std::string::npos);
  // Hostile strings only ever appear escaped.
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<b onclick"), std::string::npos);
  EXPECT_NE(html.find(sloshfem::html_escape(kHostile)), std::string::npos);
  EXPECT_GE(count(html, sloshfem::html_escape(kHostile)), 5u);
  // 4 elevation plots (one gradient legend each), 2 sketches, 2 D(omega) panels.
  EXPECT_EQ(count(html, "<linearGradient"), 4u);
  EXPECT_EQ(count(html, "class=\"sketch\""), 2u);
  EXPECT_EQ(count(html, "clipPath id=\"dclip"), 2u);
  EXPECT_EQ(count(html, "<svg"), 8u);
  // Tables: modes with frequency and azimuthal number, validation status, Lomen text.
  EXPECT_NE(html.find("azimuthal m"), std::string::npos);
  EXPECT_NE(html.find("0.66"), std::string::npos);  // first frequency, 5 significant digits
  EXPECT_NE(html.find(">PASS<"), std::string::npos);
  EXPECT_NE(html.find(">FAIL<"), std::string::npos);
  EXPECT_NE(html.find("1 of 2 checks passed"), std::string::npos);
  EXPECT_NE(html.find("Lomen"), std::string::npos);
  EXPECT_NE(html.find("Galilean"), std::string::npos);
  EXPECT_NE(html.find("attitude control"), std::string::npos);
  EXPECT_NE(html.find("Spring&ndash;mass model"), std::string::npos);
  EXPECT_NE(html.find("Pendulum model"), std::string::npos);
  EXPECT_NE(html.find("Other results"), std::string::npos);  // the `simulation` block
}

// Issue 28: the summary line names the mesh that was solved; a meridian run's is its section, not
// the revolved picture mesh whose tetrahedra mesh.tetrahedra counts.
TEST(ReportHtml, SummaryLineStatesTheSolvedMesh) {
  json d = full_document();
  const std::string three_d = render_report_html(d, disc_geometry());
  EXPECT_NE(three_d.find("solved on the 3-D mesh (8668 tetrahedra)"), std::string::npos);
  d["meridian"] = {{"triangles", 1234}, {"order", 3}};
  const std::string meridian = render_report_html(d, disc_geometry());
  EXPECT_NE(meridian.find("solved on the meridian section (1234 triangles, P3)"), std::string::npos);
  EXPECT_EQ(meridian.find("8668 tetrahedra"), meridian.find("8668 tetrahedra", meridian.find("id=\"mesh\"")));
}

// A thin dihedral angle warns on an isotropic mesh, not on the revolved section's anisotropic elements,
// where it is by design (the warning was printed on every revolved baffled tank).
TEST(ReportHtml, SmallDihedralAnglesWarnOnlyOnIsotropicMeshes) {
  const std::string warning = "expect degraded accuracy";
  json d = minimal_document();
  d["mesh"]["min_dihedral_deg"] = 0.02;
  EXPECT_NE(render_report_html(d, ReportGeometry()).find(warning), std::string::npos);
  d["mesh"]["strategy"] = "revolved meridian";
  const std::string revolved = render_report_html(d, ReportGeometry());
  EXPECT_EQ(revolved.find(warning), std::string::npos);
  EXPECT_NE(revolved.find("anisotropic elements"), std::string::npos);
}

TEST(ReportHtml, MinimalDocumentSaysNotComputed) {
  const std::string html = render_report_html(minimal_document(), ReportGeometry());
  EXPECT_TRUE(well_formed(html));
  for (const auto& title : kSectionTitles) EXPECT_NE(html.find(title), std::string::npos) << title;
  EXPECT_EQ(count(html, "<svg"), 0u);
  EXPECT_GE(count(html, "Not computed"), 7u);  // modes, elevation, inertia, reduced, coupled, equivalent, D, state space, validation
  EXPECT_NE(html.find("8668"), std::string::npos);   // tetrahedra
  EXPECT_NE(html.find("12.03"), std::string::npos);  // min dihedral
  EXPECT_NE(html.find("13218"), std::string::npos);  // dofs
  EXPECT_NE(html.find("tank &amp; &lt;co&gt;.yaml"), std::string::npos);
}

TEST(ReportHtml, NeverThrowsOnBrokenDocuments) {
  std::vector<json> documents;
  documents.push_back(json());
  documents.push_back(json::array({1, 2, 3}));
  documents.push_back(json::object());
  json wrong_types = full_document();
  wrong_types["modes"] = "oops";
  wrong_types["liquid_inertia"] = 5;
  wrong_types["equivalent_model"] = {{"spring_mass", json::array()}, {"pendulum", {{"oscillators", "x"}, {"fixed", 3}}}};
  wrong_types["dynamic_mass"] = {{"pole_omega", "x"}, {"high_frequency_mass", json::array({1, 2})}};
  wrong_types["state_space"] = {{"A", json::array({json::array({1, 2})})}, {"B", 3}};
  wrong_types["validation"] = json::array({7, json::object(), {{"passed", "yes"}}});
  wrong_types["timings"] = json::array();
  wrong_types["mesh"] = nullptr;
  documents.push_back(wrong_types);
  json nonfinite = full_document();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  nonfinite["liquid"]["mass"] = nan;
  nonfinite["modes"][0]["frequency_hz"] = inf;
  nonfinite["modes"][1]["slosh_mass"] = json::array({nan, -inf, nullptr});
  nonfinite["liquid_inertia"]["I_l"][0][0] = nan;
  nonfinite["dynamic_mass"]["high_frequency_mass"][0][0] = nan;
  nonfinite["equivalent_model"]["pendulum"]["oscillators"][0]["mass_position"] = json::array({nan, 0, 0});
  documents.push_back(nonfinite);
  json partial = minimal_document();
  partial["equivalent_model"] = {{"pendulum", {{"oscillators", json::array({{{"mass", 10.0}}})}, {"fixed", json::object()}}}};
  partial["state_space"] = {{"A", json::array()}, {"B", json::array()}, {"C", json::array()},
                            {"D", matrix(Eigen::MatrixXd::Identity(6, 6))}};
  partial["coupled_modes"] = {{"computed", false}, {"reason", "no body <block>"}};
  documents.push_back(partial);

  ReportGeometry broken = disc_geometry();
  broken.surface_triangles(0, 0) = 100000;  // out of range
  broken.surface_elevation(3, 0) = nan;
  ReportGeometry mismatched = disc_geometry();
  mismatched.surface_elevation.resize(5, 2);
  for (const ReportGeometry& g : {ReportGeometry(), disc_geometry(), broken, mismatched})
    for (const json& d : documents) {
      std::string html;
      ASSERT_NO_THROW(html = render_report_html(d, g));
      EXPECT_TRUE(well_formed(html)) << d.dump().substr(0, 200);
      for (const auto& title : kSectionTitles) EXPECT_NE(html.find(title), std::string::npos) << title;
    }
  const std::string html = render_report_html(partial, ReportGeometry());
  EXPECT_NE(html.find("no body &lt;block&gt;"), std::string::npos);
  EXPECT_NE(html.find("Not computed: the dynamic mass"), std::string::npos) << "a state space without names";
}

// make_report_geometry on a real liquid mesh: upright cylinder R = 1, length 2, depth 1.
TEST(ReportHtml, GeometryOfAMeshedCylinder) {
  sloshfem::TankShape shape;
  shape.kind = sloshfem::ShapeKind::cylinder;
  shape.radius = 1.0;
  shape.length = 2.0;
  const auto geometry = sloshfem::TankGeometry::create(shape);
  sloshfem::FillSpec fill;
  fill.value = 1.0;
  const sloshfem::SurfacePlane plane =
      sloshfem::free_surface_plane(*geometry, Eigen::Vector3d(0, 0, -9.81), fill);
  sloshfem::MeshingOptions options;
  options.size = 0.25;
  sloshfem::MeshingSummary summary;
  const sloshfem::LiquidMesh mesh = sloshfem::mesh_liquid(*geometry, plane, true, options, summary);
  const sloshfem::FeSpace space = sloshfem::build_fe_space(mesh, 2, nullptr);
  Eigen::MatrixXd zeta(space.surface_nodes.size(), 5);
  for (Eigen::Index k = 0; k < space.surface_nodes.size(); ++k) {
    const Eigen::Vector3d x = space.nodes.row(space.surface_nodes[k]).transpose();
    zeta.row(k) << x.x(), x.y(), x.x() * x.y(), 1.0, 2.0;
  }
  const ReportGeometry g = sloshfem::make_report_geometry(*geometry, mesh, space.surface_nodes, zeta);
  ASSERT_EQ(g.surface_triangles.rows(), summary.free_surface_facets);
  ASSERT_EQ(g.surface_elevation.cols(), 4);  // max_modes
  ASSERT_EQ(g.surface_elevation.rows(), g.surface_points.rows());
  EXPECT_GE(g.surface_triangles.minCoeff(), 0);
  EXPECT_LT(g.surface_triangles.maxCoeff(), g.surface_points.rows());
  for (Eigen::Index i = 0; i < g.surface_points.rows(); ++i) {
    EXPECT_LE(g.surface_points.row(i).norm(), 1.0 + 1e-9);
    EXPECT_NEAR(g.surface_elevation(i, 0), g.surface_points(i, 0), 1e-12);  // u = body x
    EXPECT_NEAR(g.surface_elevation(i, 1), g.surface_points(i, 1), 1e-12);  // v = body y
  }
  EXPECT_DOUBLE_EQ(g.free_surface_height, 1.0);
  ASSERT_GT(g.tank_profile.rows(), 100);
  EXPECT_NEAR(g.tank_profile.col(0).minCoeff(), -1.0, 1e-6);
  EXPECT_NEAR(g.tank_profile.col(0).maxCoeff(), 1.0, 1e-6);
  EXPECT_NEAR(g.tank_profile.col(1).minCoeff(), 0.0, 1e-6);
  EXPECT_NEAR(g.tank_profile.col(1).maxCoeff(), 2.0, 1e-6);
  EXPECT_TRUE(well_formed(render_report_html(full_document(), g)));
}


// The report of a real `modes` run (no plot geometry) is well formed.
TEST(ReportHtml, ReportOfAModesRun) {
  ASSERT_FALSE(binary().empty()) << "SLOSHFEM_BIN is not set (ctest sets it)";
  TempDir tmp;
  const std::string out = tmp.file("modes");
  const int status = run(quote(binary()) + " modes " + quote(kSourceDir + "/data/tanks/cylinder.yaml") +
                             " --size 0.2 --quiet --out " + quote(out),
                         tmp.file("modes.log"));
  ASSERT_EQ(status, 0) << read_file(tmp.file("modes.log"));
  const json results = json::parse(read_file(out + "/results.json"));
  const std::string html = render_report_html(results, ReportGeometry());
  EXPECT_TRUE(well_formed(html));
  EXPECT_NE(html.find("azimuthal m"), std::string::npos);
}


// The sweep report escapes every string it prints (the tank file name, column names and units)
// and prints numbers with the report's formatter.
TEST(SweepReportHtml, EscapesEverything) {
  sloshfem::TankProblem base;
  base.source_file = "tanks/" + kHostile + ".yaml";
  base.gravity = Eigen::Vector3d(0, 0, -9.81);
  sloshfem::SweepTable table;
  table.columns = {"fill_fraction", kHostile};
  table.units = {"-", "<kg>"};
  table.rows = {{0.2, 1.0}, {0.5, std::numeric_limits<double>::quiet_NaN()}, {0.8, 3.0}};
  sloshfem::SweepOptions options;
  options.fills = {0.2, 0.5, 0.8};
  const std::string html = sloshfem::sweep_report_html(table, base, options);
  EXPECT_TRUE(well_formed(html));
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_GE(count(html, sloshfem::html_escape(kHostile)), 3u) << "file name, plot title, table header";
  EXPECT_NE(html.find("[&lt;kg&gt;]"), std::string::npos);
  EXPECT_NE(html.find("9.81 m/s"), std::string::npos);
}

// The report.html of a real `analyze` run: the timings section is filled in, and the Liquid table
// shows the liquid mass the equivalent models use.
TEST(ReportHtml, AnalyzeReportHasTimingsAndOneLiquidMass) {
  ASSERT_FALSE(binary().empty()) << "SLOSHFEM_BIN is not set (ctest sets it)";
  TempDir tmp;
  const std::string out = tmp.file("analyze");
  ASSERT_EQ(run(quote(binary()) + " analyze " + quote(kSourceDir + "/data/tanks/cylinder.yaml") +
                    " --size 0.25 --modes 4 --quiet --out " + quote(out),
                tmp.file("analyze.log")),
            0)
      << read_file(tmp.file("analyze.log"));
  const std::string html = read_file(out + "/report.html");
  const json results = json::parse(read_file(out + "/results.json"));
  EXPECT_TRUE(well_formed(html));
  const std::size_t timings = html.find("<section id=\"timings\">");
  ASSERT_NE(timings, std::string::npos);
  const std::string section = html.substr(timings, html.find("</section>", timings) - timings);
  EXPECT_EQ(section.find("Not computed: timings"), std::string::npos) << section;
  for (const char* stage : {"mesh", "assembly", "modes", "reduced_model"})
    EXPECT_NE(section.find(std::string("<th>") + stage + "</th>"), std::string::npos) << stage;
  // m_L of the Liquid table, of the equivalent model's table, and of the summary: one number.
  const std::string mass = "mass m<sub>L</sub></th><td>";
  const std::size_t at_liquid = html.find(mass, html.find("<section id=\"liquid\">"));
  const std::size_t at_model = html.find("liquid mass m<sub>L</sub></th><td>", html.find("<section id=\"equivalent\">"));
  ASSERT_NE(at_liquid, std::string::npos);
  ASSERT_NE(at_model, std::string::npos);
  const auto cell = [&](std::size_t at, std::size_t skip) {
    const std::size_t begin = at + skip;
    return html.substr(begin, html.find("</td>", begin) - begin);
  };
  const std::string liquid_cell = cell(at_liquid, mass.size());
  EXPECT_EQ(liquid_cell, cell(at_model, std::string("liquid mass m<sub>L</sub></th><td>").size()));
  EXPECT_NE(html.find("liquid mass " + liquid_cell + " kg"), std::string::npos) << "summary line";
  const double model_mass = results["equivalent_model"]["spring_mass"]["liquid_mass"].get<double>();
  EXPECT_EQ(liquid_cell, sloshfem::report::fmt(model_mass));
  // results.json's liquid mass is the curved geometry's too; the straight-sided mesh's differs at
  // this size, so the checks above can tell the two apart.
  EXPECT_EQ(sloshfem::report::fmt(results["liquid"]["mass"].get<double>()), liquid_cell);
  EXPECT_NE(sloshfem::report::fmt(results["liquid"]["mesh"]["mass"].get<double>()), liquid_cell);
}

}  // namespace
