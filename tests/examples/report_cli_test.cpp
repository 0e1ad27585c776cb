// `avln report` on the synthetic world (and the real reference agents when present): the page's
// metrics table and episode cards, the pictures beside it, and the one-line errors. ReportBrowser.*
// loads the page in headless chromium (its own ctest entry, examples.browser; skipped without it).
#include <gtest/gtest.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/io.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <cstdlib>

#include "cli_runner.hpp"
#include "png_pixels.hpp"
#include "small_world.hpp"
#include "svg_elements.hpp"
#include "test_data.hpp"

namespace avln::test {
namespace {

struct Report {
  std::filesystem::path world;
  std::filesystem::path dir;
  std::vector<SvgElement> elements;  // of index.html
};

// The small world's options in a folder of this test's own: ReportBrowser.* runs in a process of its
// own (examples.browser) beside the examples process, and small_world()'s folder is recreated by each
// process that first asks for it.
std::filesystem::path own_world(const std::string& name) {
  const auto dir = temp_dir(name);
  graph::SyntheticWorld::generate(small_world_options()).write(dir);
  return dir;
}

// The shortest and random agents on the world's val_seen, reported side by side, under `name`.
Report synthetic_report(const std::string& name) {
  const auto w = own_world(name + "-world");
  const auto dir = temp_dir(name);
  for (const char* agent : {"shortest", "random"}) {
    const auto r = run_cli({"baseline", "--agent", agent, "--connectivity", (w / "connectivity").string(),
                            "--episodes", (w / "R2R" / "R2R_val_seen.json").string(), "--out",
                            (dir / (std::string(agent) + ".json")).string()});
    if (r.exit_code != 0) throw std::runtime_error(r.err);
  }
  const auto r = run_cli({"report", "--connectivity", (w / "connectivity").string(), "--episodes",
                          (w / "R2R" / "R2R_val_seen.json").string(), (dir / "shortest.json").string(),
                          (dir / "random.json").string(), "--out", (dir / "page").string()});
  if (r.exit_code != 0) throw std::runtime_error(r.err);
  return Report{w, dir / "page", svg_elements(graph::read_text_file(dir / "page" / "index.html"))};
}

TEST(ReportCli, PageHoldsTheMetricsSideBySideAndEveryEpisodeWithItsPictures) {
  const auto report = synthetic_report("report-cli");
  const auto episodes = graph::Dataset::load(report.world / "R2R" / "R2R_val_seen.json").episodes();
  std::vector<std::string> headers, rows, outcomes, pictures;
  bool in_table = false;
  for (const auto& e : report.elements) {
    if (e.tag == "table") in_table = e.attr("id") == "metrics";
    if (e.tag == "div") in_table = false;
    if (in_table && e.tag == "th") headers.push_back(e.text);
    if (in_table && e.tag == "td") rows.push_back(e.text);
    if (e.tag == "article") outcomes.push_back(e.attr("data-outcomes"));
    if (e.tag == "img") pictures.push_back(e.attr("data-src"));
  }
  EXPECT_EQ(headers, (std::vector<std::string>{"metric", "shortest", "random"}));
  // 12 rows of 3 cells: episodes scored, then the summary's means; the shortest agent succeeds always.
  ASSERT_EQ(rows.size(), 12u * 3);
  EXPECT_EQ(rows[0], "episodes scored");
  EXPECT_EQ(rows[1], std::to_string(episodes.size()));
  EXPECT_EQ(rows[3], "success rate (SR)");
  EXPECT_EQ(rows[4], "100.00 %");
  // One card per scored episode (3 instructions per path: mp ids are every episode), two pictures each.
  ASSERT_EQ(outcomes.size(), episodes.size());
  for (const auto& o : outcomes) EXPECT_EQ(o.substr(0, 1), "1") << o;
  ASSERT_EQ(pictures.size(), 2 * episodes.size());
  EXPECT_EQ(pictures[0], "pictures/0/" + episodes[0].instr_id + ".svg");
  for (const auto& p : pictures) {
    const auto svg = svg_elements(graph::read_text_file(report.dir / p));
    bool start = false, trajectory = false;
    for (const auto& e : svg) {
      start = start || e.attr("id") == "start";
      trajectory = trajectory || e.has_class("trajectory");
    }
    EXPECT_TRUE(start && trajectory) << p;
  }
  // The filters: outcome per run, the scans, the text box; the page needs nothing from the network.
  const std::string html = graph::read_text_file(report.dir / "index.html");
  EXPECT_NE(html.find("<option value=\"failure:1\">failure: random</option>"), std::string::npos);
  EXPECT_NE(html.find("<option value=\"" + episodes[0].scan + "\">"), std::string::npos);
  EXPECT_NE(html.find("id=\"search\""), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
}

TEST(ReportCli, BadInputIsOneLineError) {
  const auto w = small_world();
  const auto dir = temp_dir("report-cli-bad");
  const auto episodes = graph::Dataset::load(w / "R2R" / "R2R_val_seen.json").episodes();
  const auto partial =
      write_file(dir / "partial.json", "[{\"instr_id\": \"" + episodes[0].instr_id +
                                           "\", \"trajectory\": [[\"" + episodes[0].start() + "\", 0, 0]]}]");
  const auto r = run_cli({"report", "--connectivity", (w / "connectivity").string(), "--episodes",
                          (w / "R2R" / "R2R_val_seen.json").string(), partial.string(), "--out",
                          (dir / "page").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("avln: error: " + partial.string() + ": ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const auto names = run_cli({"report", "--connectivity", (w / "connectivity").string(), "--episodes",
                              (w / "R2R" / "R2R_val_seen.json").string(), partial.string(), "--names", "a,b",
                              "--out", (dir / "page").string()});
  EXPECT_EQ(names.err, "avln: error: --names: 2 names for 1 results files\n");
}

TEST(ReportCli, RealReferenceAgents) {
  AVLN_REQUIRE_DATA();
  const auto data = data_dir();
  const auto dir = temp_dir("report-cli-real");
  const auto r = run_cli({"report", "--connectivity", (data / "connectivity").string(), "--episodes",
                          (data / "R2R" / "R2R_val_seen.json").string(),
                          (data / "reference" / "val_seen" / "random_agent.json.gz").string(),
                          (data / "reference" / "val_seen" / "shortest_agent.json.gz").string(),
                          "--max-episodes", "25", "--out", (dir / "page").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = graph::read_text_file(dir / "page" / "index.html");
  // The reference metrics of conventions.md 6.2 (mp rules, 1,020 ids), whatever the listed subset.
  EXPECT_NE(html.find("<tr><td>success rate (SR)</td><td>16.47 %</td><td>100.00 %</td></tr>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr><td>episodes scored</td><td>1020</td><td>1020</td></tr>"), std::string::npos);
  std::size_t cards = 0;
  for (const auto& e : svg_elements(html)) cards += e.tag == "article";
  EXPECT_EQ(cards, 25u);
  EXPECT_NE(r.err.find("ignored 1 unexpected instr_id(s): 757_3"), std::string::npos) << r.err;
}

// The first chromium of PATH, or empty.
std::string find_chromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    const auto r = run_process({"sh", "-c", std::string("command -v ") + name});
    if (r.exit_code == 0 && !r.out.empty()) return r.out.substr(0, r.out.find('\n'));
  }
  return "";
}

TEST(ReportBrowser, PageLoadsWithoutConsoleErrorsAndShowsTheTableAndAPicture) {
  const auto chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium not found in PATH: the headless browser test is skipped";
  const auto report = synthetic_report("report-browser");
  const auto dir = temp_dir("report-browser-chromium");
  const auto url = "file://" + std::filesystem::absolute(report.dir / "index.html").string();
  const std::vector<std::string> common{"timeout",
                                        "120",
                                        chromium,
                                        "--headless",
                                        "--disable-gpu",
                                        "--no-sandbox",
                                        "--no-first-run",
                                        "--user-data-dir=" + (dir / "profile").string(),
                                        "--enable-logging=stderr",
                                        "--v=0",
                                        "--window-size=1280,1500"};
  auto shot = common;
  shot.push_back("--screenshot=" + (dir / "page.png").string());
  shot.push_back(url);
  const auto s = run_process(shot);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  auto dom = common;
  dom.push_back("--dump-dom");
  dom.push_back(url);
  const auto d = run_process(dom);
  ASSERT_EQ(d.exit_code, 0) << d.err;
  // No console message at all: the script logs only errors (a failed picture, an exception).
  for (const auto* log : {&s.err, &d.err}) EXPECT_EQ(log->find(":CONSOLE"), std::string::npos) << *log;
  // The script ran: the count line is filled in and the shown cards' pictures got their src.
  EXPECT_NE(d.out.find("matching episodes shown"), std::string::npos);
  EXPECT_NE(d.out.find("<table id=\"metrics\">"), std::string::npos);
  EXPECT_NE(d.out.find(" src=\"pictures/0/"), std::string::npos);
  // The filters, set through the address: outcome and scan together, then text; the counts are those
  // the cards' data attributes give.
  struct Card {
    std::string scan, outcomes, text;
  };
  std::vector<Card> cards;
  for (const auto& e : report.elements)
    if (e.tag == "article")
      cards.push_back({e.attr("data-scan"), e.attr("data-outcomes"), e.attr("data-text")});
  ASSERT_FALSE(cards.empty());
  const auto count_line = [&](const std::string& hash) {
    auto args = common;
    args.push_back("--dump-dom");
    args.push_back(url + "#" + hash);
    const auto r = run_process(args);
    EXPECT_EQ(r.err.find(":CONSOLE"), std::string::npos) << r.err;
    const auto at = r.out.find("<span id=\"count\">");
    return at == std::string::npos ? r.out : r.out.substr(at + 17, r.out.find('<', at + 17) - at - 17);
  };
  const auto expected = [&](auto keep) {
    const auto n = std::count_if(cards.begin(), cards.end(), keep);
    return std::to_string(n) + " of " + std::to_string(n) + " matching episodes shown (" +
           std::to_string(cards.size()) + " in all)";
  };
  const auto scan = cards.front().scan;
  EXPECT_EQ(count_line("outcome=failure:1&scan=" + scan),
            expected([&](const Card& c) { return c.scan == scan && c.outcomes[1] == '0'; }));
  EXPECT_EQ(count_line("outcome=success:1"), expected([&](const Card& c) { return c.outcomes[1] == '1'; }));
  const std::string word = "bedroom";
  EXPECT_EQ(count_line("text=" + word),
            expected([&](const Card& c) { return c.text.find(word) != std::string::npos; }));
#ifdef AVLN_TEST_HAVE_CAIRO
  // The screenshot shows a picture: its start and goal markers' colours (scaled, so with a tolerance).
  const auto image = read_png(dir / "page.png");
  for (Rgb color : {Rgb{0, 200, 83}, Rgb{213, 0, 249}}) {
    int count = 0;
    image.centroid_of(color, {0, 0, image.width, image.height}, 12, &count);
    EXPECT_GT(count, 10) << color.r << "," << color.g << "," << color.b;
  }
  // ... and the table: its header row's grey (#f0f0f0) near the top.
  int header = 0;
  image.centroid_of({240, 240, 240}, {0, 0, image.width, 300}, 0, &header);
  EXPECT_GT(header, 1000);
#endif
}

}  // namespace
}  // namespace avln::test
