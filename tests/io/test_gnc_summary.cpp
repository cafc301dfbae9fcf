// The GNC summary (io/results/gnc_summary.hpp, issue 28 deliver 4 and 5) from a hand-made
// results.json: error bars from the eigenvalue estimates where they are first-order exact, null
// (never zero) where the mode shapes' error is not estimated, the path, and gnc_summary.csv; the
// report leads with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "io/report/report_html.hpp"
#include "io/results/gnc_summary.hpp"

namespace sloshfem {
namespace {

using json = nlohmann::json;

json results() {
  json r;
  r["method"] = "axisymmetric";
  r["modes"] = json::array({{{"relative_error_estimate", 1e-6}}, {{"relative_error_estimate", 3e-6}}});
  r["damping"]["modes"] = json::array({{{"zeta", 0.002}, {"stephens", 0.0021}, {"mikishev", nullptr}},
                                       {{"zeta", 0.002}, {"stephens", 0.0021}, {"mikishev", nullptr}}});
  r["equivalent_model"]["spring_mass"]["oscillators"] = json::array(
      {{{"modes", {1, 2}}, {"direction", "xy"}, {"frequency_hz", 0.5}, {"mass", 100.0}, {"mass_height_above_bottom", 0.3}}});
  r["equivalent_model"]["pendulum"]["oscillators"] =
      json::array({{{"length", 0.99}, {"hinge_height_above_bottom", 1.2}}});
  r["equivalent_model"]["spring_mass"]["fixed"]["planar"] = json::array(
      {{{"plane", "x"}, {"axis", {1, 0, 0}}, {"mass", 50.0}, {"height_above_bottom", 0.4}, {"pitch_inertia", 7.0}},
       {{"plane", "y"}, {"axis", {0, 1, 0}}, {"mass", 50.0}, {"height_above_bottom", 0.4}, {"pitch_inertia", 7.0}}});
  r["flow_regime"]["bond_number"] = 1e5;
  r["flow_regime"]["warnings"] = json::array();
  return r;
}

TEST(GncSummary, BarsFromTheEigenvalueEstimateAndNullWhereNotEstimated) {
  const json s = gnc_summary_json(results());
  EXPECT_EQ(s["path"], "meridian");
  ASSERT_EQ(s["oscillators"].size(), 1u);
  const json& o = s["oscillators"][0];
  EXPECT_DOUBLE_EQ(o["relative_eigenvalue_error"].get<double>(), 3e-6);  // the worse of the pair
  EXPECT_DOUBLE_EQ(o["frequency_error"].get<double>(), 0.5 * 0.5 * 3e-6);
  EXPECT_DOUBLE_EQ(o["pendulum_length_error"].get<double>(), 0.99 * 3e-6);
  EXPECT_TRUE(o["mass_error"].is_null());
  EXPECT_TRUE(o["hinge_height_error"].is_null());
  EXPECT_DOUBLE_EQ(o["zeta_stephens"].get<double>(), 0.0021);
  EXPECT_TRUE(o["zeta_mikishev"].is_null());
  ASSERT_EQ(s["planes"].size(), 2u);
  EXPECT_DOUBLE_EQ(s["planes"][1]["I_0"].get<double>(), 7.0);
  EXPECT_TRUE(s["planes"][1]["m_0_error"].is_null());  // no shape_error_bars block: null, with the reason
  EXPECT_TRUE(s["planes"][1]["shape_error_reason"].is_string());

  json no_estimate = results();
  no_estimate["modes"][1].erase("relative_error_estimate");
  EXPECT_TRUE(gnc_summary_json(no_estimate)["oscillators"][0]["frequency_error"].is_null());

  const std::string csv = gnc_summary_csv(s);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_EQ(csv.rfind("kind [-],name [-],frequency [Hz]", 0), 0u);
  EXPECT_NE(csv.find("\nfixed,plane_y,"), std::string::npos);
}

TEST(GncSummary, ShapeBarsComeFromTheEquivalentModelsBlockAndNullOnesKeepTheirReason) {
  json r = results();
  r["equivalent_model"]["shape_error_bars"] = {
      {"method", "difference to the order-raised solve"},
      {"oscillators", json::array({{{"mass_error", 0.01}, {"mass_height_error", 2e-6}, {"hinge_height_error", 1e-6},
                                    {"reason", nullptr}}})},
      {"planes", json::array({{{"plane", "x"}, {"m_0_error", 0.02}, {"z_0_error", 3e-6}, {"I_0_error", 0.5}, {"reason", nullptr}},
                              {{"plane", "y"}, {"m_0_error", nullptr}, {"z_0_error", nullptr}, {"I_0_error", nullptr},
                               {"reason", "mode matching ambiguous"}}})}};
  const json s = gnc_summary_json(r);
  const json& o = s["oscillators"][0];
  EXPECT_DOUBLE_EQ(o["mass_error"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(o["mass_height_error"].get<double>(), 2e-6);
  EXPECT_DOUBLE_EQ(o["hinge_height_error"].get<double>(), 1e-6);
  EXPECT_TRUE(o["shape_error_reason"].is_null());
  EXPECT_DOUBLE_EQ(s["planes"][0]["I_0_error"].get<double>(), 0.5);
  EXPECT_TRUE(s["planes"][1]["m_0_error"].is_null());
  EXPECT_EQ(s["planes"][1]["shape_error_reason"], "mode matching ambiguous");
  EXPECT_EQ(s["error_bars"]["shape_method"], "difference to the order-raised solve");
  const std::string csv = gnc_summary_csv(s);
  EXPECT_NE(csv.find(",I_0 [kg m^2],mass_error [kg],mass_height_error [m],hinge_height_error [m],I_0_error [kg m^2]\n"),
            std::string::npos);
  EXPECT_NE(csv.find(",0.01,2e-06,1e-06,\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",7,0.02,3e-06,,0.5\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("fixed,plane_y,,,,,,50,0.4,,,,7,,,,\n"), std::string::npos) << csv;
  r["gnc_summary"] = s;
  const std::string html = render_report_html(r, ReportGeometry{});
  EXPECT_NE(html.find("100 &plusmn; 0.01"), std::string::npos);
  EXPECT_NE(html.find("<td>1 (modes 1, 2)</td>"), std::string::npos);  // the modes, not only the row number
  EXPECT_NE(html.find("50<sup>&dagger;</sup>"), std::string::npos);  // plane y: no bar, marked
}

TEST(GncSummary, TheReportLeadsWithIt) {
  json r = results();
  r["gnc_summary"] = gnc_summary_json(r);
  const std::string html = render_report_html(r, ReportGeometry{});
  const auto gnc = html.find("<section id=\"gnc\">"), inputs = html.find("<section id=\"inputs\">");
  ASSERT_NE(gnc, std::string::npos);
  ASSERT_NE(inputs, std::string::npos);
  EXPECT_LT(gnc, inputs);
  EXPECT_NE(html.find("<b>meridian</b>"), std::string::npos);
  EXPECT_NE(html.find("0.5 &plusmn; 7.5e-7"), std::string::npos);
  EXPECT_NE(html.find("100<sup>&dagger;</sup>"), std::string::npos);  // no bar: marked, not zero
  EXPECT_NE(html.find("<section id=\"damping\">"), std::string::npos);
}

}  // namespace
}  // namespace sloshfem
