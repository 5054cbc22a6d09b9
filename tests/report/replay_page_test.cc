// The replay page's data (report/replay_page.h): the series rounded to their scales, the events,
// the footholds, a trace lacking a drawn column refused, and the inlined data unable to close
// its script element.
#include <catch2/catch.hpp>

#include <limits>
#include <string>

#include "core/error.h"
#include "report/replay_page.h"

using namespace gaitproof;

namespace {

/// A three-tick trace with every column the page draws; a push in the second tick, a support
/// exchange in the third.
Trace PageTrace() {
  Trace t;
  t.columns = {"t", "step_count", "foot_x_W", "foot_y_W", "foot_yaw_W", "L_x", "L_y", "com_x_W", "com_y_W",
               "com_z_W", "zmp_x_W", "zmp_y_W", "cp_x_W", "cp_y_W", "foot_r_x_W", "foot_r_y_W", "foot_r_yaw_W",
               "foot_r_contact", "foot_l_x_W", "foot_l_y_W", "foot_l_yaw_W", "foot_l_contact", "push_x_N",
               "push_y_N", "push_z_N", "true_cx", "true_cy", "zmp_x", "zmp_y", "cp_x", "cp_y", "margin_ZMP-01"};
  auto row = [&](double time, double steps, double push, double com_x) {
    std::vector<double> r(t.columns.size(), 0.0);
    r[0] = time;
    r[1] = steps;
    r[2] = steps * 0.1;  // the support ankle moves at the exchange
    r[5] = 0.05;         // L_x: the planned step, 5 cm ahead
    r[6] = 0.1;
    r[7] = com_x;
    r[23] = push;
    r[31] = std::numeric_limits<double>::quiet_NaN();
    return r;
  };
  t.rows = {row(0.0, 0, 0.0, 0.01234), row(0.008, 0, 7.25, 0.0126), row(0.016, 1, 0.0, 0.0131)};
  return t;
}

ReplayPageData Page() {
  ReplayPageData p;
  p.title = "test";
  ReplayRun run;
  run.label = "lipm";
  run.trace = PageTrace();
  Verdict v;
  v.requirement_id = "ZMP-01";
  v.first_violation_s = 0.0081;
  run.result.verdicts = {v};
  run.result.fell = true;
  run.result.t_fall_s = 0.016;
  run.result.fall_reason = "fallen reason=tilt";
  p.runs.push_back(run);
  return p;
}

}  // namespace

TEST_CASE("The replay page's data: series at their scales, events, footholds") {
  const nlohmann::json j = ReplayPageJson(Page());
  const nlohmann::json& r = j["runs"][0];
  CHECK(r["series"]["com_x"]["k"] == 1000.0);
  CHECK(r["series"]["com_x"]["v"] == nlohmann::json::array({12, 13, 13}));  // 1 mm
  CHECK(r["series"]["push_y"]["v"][1] == 725);                               // 0.01 N
  CHECK(r["series"]["plan_x"]["v"] == nlohmann::json::array({50, 50, 150}));  // support ankle + L
  CHECK(r["series"]["m_ZMP-01"]["v"][0].is_null());                           // NaN: undefined
  CHECK(r["footholds"].size() == 2);  // the start and the exchange
  CHECK(r["footholds"][1]["x"] == 0.1);
  bool push = false, violation = false, fall = false;
  for (const auto& e : r["events"]) {
    push = push || (e["kind"] == "push" && e["t"] == 0.008 && e["label"] == "push 7.2 N");
    violation = violation || (e["kind"] == "violation" && e["label"] == "ZMP-01" && e["t"] == 0.008);
    fall = fall || (e["kind"] == "fall" && e["t"] == 0.016);
  }
  CHECK(push);
  CHECK(violation);
  CHECK(fall);
  CHECK(r["joints"].empty());  // no URDF: drawn as a pendulum
  CHECK(!r.contains("urdf"));
}

TEST_CASE("A trace lacking a column the page draws is refused, naming it") {
  ReplayPageData p = Page();
  p.runs[0].trace.columns[9] = "renamed";
  CHECK_THROWS_WITH(ReplayPageJson(p), Catch::Contains("no column 'com_z_W'"));
  ReplayPageData urdf = Page();
  urdf.runs[0].urdf = "<robot name=\"r\"></robot>";
  CHECK_THROWS_WITH(ReplayPageJson(urdf), Catch::Contains("no column 'base_x_W'"));
}

TEST_CASE("The page inlines its data where no text can close its script element") {
  ReplayPageData p = Page();
  p.runs[0].label = "a</script><b>";
  if (!ReplayPagesAvailable()) {
    CHECK_THROWS_AS(ReplayPageHtml(p), RuntimeFailure);
    return;
  }
  const std::string html = ReplayPageHtml(p);
  const std::size_t data = html.find("<script id=\"gp-data\"");
  REQUIRE(data != std::string::npos);
  const std::size_t end = html.find("</script>", data);
  CHECK(html.substr(data, end - data).find("a<\\/script>") != std::string::npos);
  CHECK(html.find("default-src 'none'") != std::string::npos);
}

TEST_CASE("Report links name the pages the printed command writes") {
  ReplayLinks links("run/results.db");
  CHECK(links.Link(9, "x") == "<a href=\"replay/episode-9.html\">x</a>");
  (void)links.Link(3, "y");
  (void)links.Link(9, "z");
  CHECK(links.episodes().size() == 2);
  CHECK(links.Command("out") == "gaitproof replay run/results.db --episodes 3,9 --html-dir out/replay");
  ReplayLinks two("a.db", "b.db");
  (void)two.Link(4, "w");
  CHECK(two.Command(".") == "gaitproof replay a.db --episodes 4 --against b.db --html-dir ./replay");
}
