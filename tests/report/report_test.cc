// `report`: report.html is one self-contained file with an SVG per figure, labelled axes with
// units; junit.xml is well-formed with a <testsuites> root; the summaries are written beside.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>

#include "core/error.h"
#include "report/io.h"
#include "report/report.h"
#include "report/test_fixtures.h"
#include "report/xml_check.h"

using namespace gaitproof;
using namespace gaitproof::testing;
namespace fs = std::filesystem;

namespace {
bool Falls(std::int64_t i) { return i % 40 >= 36; }
bool ZmpFails(std::int64_t i) { return i % 50 == 7; }

std::size_t CountOf(const std::string& s, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t p = s.find(needle); p != std::string::npos; p = s.find(needle, p + 1)) ++n;
  return n;
}

/// The top-level plot SVGs of an HTML page (each a complete <svg class="plot">…</svg>).
std::vector<std::string> PlotSvgs(const std::string& html) {
  std::vector<std::string> out;
  const std::string open = "<svg class=\"plot\"";
  for (std::size_t p = html.find(open); p != std::string::npos; p = html.find(open, p + 1)) {
    // Plots nest one inner <svg> (the clipped data area); match depth to find the end.
    int depth = 0;
    std::size_t q = p;
    while (q < html.size()) {
      const std::size_t o = html.find("<svg", q + 1), c = html.find("</svg>", q + 1);
      if (c == std::string::npos) break;
      if (o != std::string::npos && o < c) {
        ++depth;
        q = o;
      } else if (depth == 0) {
        out.push_back(html.substr(p, c + 6 - p));
        break;
      } else {
        --depth;
        q = c;
      }
    }
  }
  return out;
}

/// Where the test writes the report that tests/report/render_report.sh opens in a browser.
std::string RenderDir() { return (fs::path(GAITPROOF_BINARY_DIR) / "report_render").string(); }
}  // namespace

TEST_CASE("report writes a self-contained HTML report with labelled figures and the summaries") {
  const std::string dir = FreshDir("report");
  // ZMP-01: 4 in 200 gives p_U = 0.0445 <= 0.05 (meets); FALL-01: 20 in 200 > 0.01 (fails).
  const std::string db = BuildDb(dir, 200, 11, Falls, ZmpFails, SyntheticConfig(200, 11, 0.01, 0.05));
  std::int64_t asked = -1;
  const TraceProvider provider = [&](std::int64_t index) {
    asked = index;
    return SyntheticTrace(5.5);
  };
  const std::string out_dir = RenderDir();
  fs::create_directories(out_dir);
  const std::string baseline = (fs::path(out_dir) / "baseline.json").string();
  std::ostringstream log;
  RunReport({db, out_dir, baseline}, provider, log);
  CHECK(asked == 36);  // the worst episode (see summary_test)
  for (const char* f : {"report.html", "summary.json", "summary.md", "junit.xml"})
    CHECK(fs::exists(fs::path(out_dir) / f));
  CHECK(fs::exists(baseline));

  const std::string html = ReadWholeFile((fs::path(out_dir) / "report.html").string());
  // Self-contained: no network references, no scripts at all.
  CHECK(html.find("http://") == std::string::npos);
  CHECK(html.find("https://") == std::string::npos);
  CHECK(html.find("<script") == std::string::npos);
  CHECK(html.find("<link") == std::string::npos);
  CHECK(html.find("@import") == std::string::npos);
  CHECK(std::regex_search(html, std::regex("src\\s*=")) == false);
  // One SVG per figure: survival, one failure map (all pushes in right support), two margin
  // histograms, four trace figures (ground plane, lateral, sagittal, metre-valued margins).
  const auto svgs = PlotSvgs(html);
  CHECK(svgs.size() == 8);
  CHECK(CountOf(html, "<figure>") == svgs.size());
  for (const auto& svg : svgs) {
    INFO(svg.substr(0, 200));
    CHECK(XmlProblem(svg).empty());
    CHECK(CountOf(svg, "class=\"axis-label x-label\"") == 1);
    CHECK(CountOf(svg, "class=\"axis-label y-label\"") == 1);
    // Each axis label names its unit in parentheses.
    const std::regex label("class=\"axis-label [xy]-label\"[^>]*>[^<]*\\([^)<]+\\)[^<]*</text>");
    CHECK(std::distance(std::sregex_iterator(svg.begin(), svg.end(), label), std::sregex_iterator()) == 2);
    CHECK(svg.find("<title>") != std::string::npos);
  }
  CHECK(html.find("push impulse |J| = |F|·Δt (N·s)") != std::string::npos);
  CHECK(html.find("push direction atan2(F_y, F_x)") != std::string::npos);
  CHECK(html.find("gait phase at the push") != std::string::npos);
  CHECK(html.find("worst margin of ZMP-01 over the episode (m)") != std::string::npos);
  CHECK(html.find("worst margin of FALL-01 over the episode (rad)") != std::string::npos);
  CHECK(html.find("x in the world frame {W} (m)") != std::string::npos);
  CHECK(html.find("time t (s)") != std::string::npos);
  {
    // The margins figure draws ZMP-01 (metres), in two runs around its undefined gap, not FALL-01.
    const std::size_t at = html.find("requirement margins against time");
    REQUIRE(at != std::string::npos);
    const std::size_t begin = html.rfind("<figure>", at), end = html.find("</figure>", at);
    REQUIRE(begin != std::string::npos);
    REQUIRE(end != std::string::npos);
    const std::string svg = html.substr(begin, end - begin);
    CHECK(svg.find("ZMP-01") != std::string::npos);
    CHECK(svg.find("FALL-01") == std::string::npos);
    CHECK(svg.find("margin (m), negative = violated") != std::string::npos);
  }
  // Provenance and the requirement table.
  CHECK(html.find("hash-11") != std::string::npos);
  CHECK(html.find("report test fixture") != std::string::npos);
  CHECK(html.find("20 / 200") != std::string::npos);
  CHECK(html.find("fall attributed to this push") != std::string::npos);
  CHECK(html.find("gaitproof replay " + db + " --episode 36 --trace episode_36.csv") != std::string::npos);

  // junit.xml: well-formed, <testsuites> root, one testcase per requirement, a failure for the
  // requirement over its bound.
  const std::string junit = ReadWholeFile((fs::path(out_dir) / "junit.xml").string());
  std::string root;
  CHECK(XmlProblem(junit, &root).empty());
  CHECK(root == "testsuites");
  CHECK(CountOf(junit, "<testcase ") == 2);
  CHECK(CountOf(junit, "<failure ") == 1);
  CHECK(junit.find("<testcase name=\"FALL-01\"") < junit.find("<failure "));
  CHECK(junit.find("inconclusive") == std::string::npos);
  // The page opens with the verdict; the provenance comes last.
  CHECK(html.find("<h2>Certification</h2>") < html.find("<h2>Episodes</h2>"));
  CHECK(html.find("<h2>Campaign and provenance</h2>") > html.find("<h2>Method</h2>"));
  CHECK(html.find("NOT CERTIFIED") != std::string::npos);
  if (std::system("command -v xmllint >/dev/null 2>&1") == 0) {
    const std::string cmd = "xmllint --noout '" + (fs::path(out_dir) / "junit.xml").string() + "'";
    CHECK(std::system(cmd.c_str()) == 0);
  } else {
    WARN("xmllint not installed: junit.xml checked by the built-in well-formedness check only");
  }
}

TEST_CASE("The well-formedness check rejects broken XML") {
  CHECK(XmlProblem("<a><b/></a>").empty());
  CHECK_FALSE(XmlProblem("<a><b></a>").empty());
  CHECK_FALSE(XmlProblem("<a x=1/>").empty());
  CHECK_FALSE(XmlProblem("<a>1 < 2</a>").empty());
  CHECK_FALSE(XmlProblem("<a>&nbsp;</a>").empty());
  CHECK_FALSE(XmlProblem("<a/><b/>").empty());
  CHECK_FALSE(XmlProblem("<a x=\"1\" x=\"2\"/>").empty());
}

TEST_CASE("report survives a failing replay and says why the trace is missing") {
  const std::string dir = FreshDir("report_notrace");
  const std::string db = BuildDb(dir, 40, 2, Falls, ZmpFails);
  std::ostringstream log;
  RunReport({db, "", ""}, [](std::int64_t) -> Trace { throw RuntimeFailure("plant not built"); }, log);
  const std::string html = ReadWholeFile((fs::path(dir) / "report.html").string());
  CHECK(html.find("trace is not available") != std::string::npos);
  CHECK(html.find("plant not built") != std::string::npos);
  CHECK(PlotSvgs(html).size() == 4);  // survival, failure map, two histograms
  CHECK(log.str().find("trace unavailable") != std::string::npos);
  // A trace without the world-frame columns is reported, not fatal.
  Trace bad;
  bad.columns = {"t"};
  bad.rows = {{0.0}, {0.008}};
  RunReport({db, "", ""}, [&](std::int64_t) { return bad; }, log);
  CHECK(ReadWholeFile((fs::path(dir) / "report.html").string()).find("cannot be drawn") != std::string::npos);
  CHECK_THROWS_AS(RunReport({(fs::path(dir) / "none.db").string(), "", ""}, nullptr, log), InputError);
}

TEST_CASE("An undecided requirement is inconclusive in the page and a skipped test case in JUnit, not a failure") {
  const std::string dir = FreshDir("report_inconclusive");
  // FALL-01: 1 in 3000 against 1e-3: p_U = 1.58e-3 > 1e-3, p_L = 1.7e-5 < 1e-3.
  const std::string db = BuildDb(
      dir, 3000, 5, [](std::int64_t i) { return i == 1234; }, [](std::int64_t) { return false; },
      SyntheticConfig(3000, 5, 1e-3, 1e-3));
  const std::string out_dir = (fs::path(dir) / "out").string();
  std::ostringstream log;
  RunReport({db, out_dir, ""}, [](std::int64_t) { return SyntheticTrace(5.5); }, log);
  const std::string junit = ReadWholeFile((fs::path(out_dir) / "junit.xml").string());
  CHECK(XmlProblem(junit).empty());
  CHECK(CountOf(junit, "<failure ") == 0);
  CHECK(CountOf(junit, "<skipped message=\"inconclusive: ") == 1);
  CHECK(junit.find("failures=\"0\" errors=\"0\" skipped=\"1\"") != std::string::npos);
  const std::string html = ReadWholeFile((fs::path(out_dir) / "report.html").string());
  CHECK(html.find("NOT YET DECIDED") != std::string::npos);
  CHECK(html.find("<span class=\"open\">inconclusive</span>") != std::string::npos);
  const std::string md = ReadWholeFile((fs::path(out_dir) / "summary.md").string());
  CHECK(md.find("| inconclusive |") != std::string::npos);
  const auto j = nlohmann::json::parse(ReadWholeFile((fs::path(out_dir) / "summary.json").string()));
  CHECK(j["certification"]["decision"] == "inconclusive");
  CHECK(j["requirements"][1]["decision"] == "inconclusive");
}
