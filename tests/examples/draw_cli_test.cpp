// `avln draw` on the synthetic world (and on the real data when present): the SVG's elements and the
// PNG's pixels where the documented transform puts the viewpoints, and the one-line errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/evaluation/results.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/io.hpp>
#include <avln/graph/scan.hpp>

#include "cli_runner.hpp"
#include "plan_expectations.hpp"
#include "png_pixels.hpp"
#include "small_world.hpp"
#include "svg_elements.hpp"
#include "test_data.hpp"

namespace avln::test {
namespace {

constexpr double kSvgTolerance = 0.051;  // coordinates are written with one decimal

struct World {
  std::filesystem::path connectivity, episodes, results;
  graph::Episode episode;
  graph::Scan scan;
};

// The small world's val_seen episodes and the random agent's results on them.
const World& world() {
  static const World w = [] {
    const auto dir = small_world();
    const auto out = temp_dir("draw-cli-world");
    World x{dir / "connectivity",
            dir / "R2R" / "R2R_val_seen.json",
            out / "random.json",
            {},
            graph::Scan::load(dir / "connectivity" /
                              (graph::Dataset::load(dir / "R2R" / "R2R_val_seen.json").episodes()[0].scan +
                               "_connectivity.json"))};
    x.episode = graph::Dataset::load(x.episodes).episodes()[0];
    const auto r = run_cli({"baseline", "--agent", "random", "--connectivity", x.connectivity.string(),
                            "--episodes", x.episodes.string(), "--out", x.results.string(), "--seed", "3"});
    if (r.exit_code != 0) throw std::runtime_error(r.err);
    return x;
  }();
  return w;
}

std::vector<std::string> draw_args(const World& w, const std::filesystem::path& out,
                                   bool with_results = true) {
  std::vector<std::string> args{"draw",
                                "--connectivity",
                                w.connectivity.string(),
                                "--episodes",
                                w.episodes.string(),
                                "--instr-id",
                                w.episode.instr_id,
                                "--out",
                                out.string()};
  if (with_results) {
    args.push_back("--results");
    args.push_back(w.results.string());
  }
  return args;
}

std::vector<SvgElement> draw_svg(const std::vector<std::string>& args, const std::filesystem::path& out) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return svg_elements(graph::read_text_file(out));
}

std::vector<const SvgElement*> with_class(const std::vector<SvgElement>& elements, const std::string& cls) {
  std::vector<const SvgElement*> out;
  for (const auto& e : elements)
    if (e.has_class(cls)) out.push_back(&e);
  return out;
}

const SvgElement* with_id(const std::vector<SvgElement>& elements, const std::string& id) {
  for (const auto& e : elements)
    if (e.attr("id") == id) return &e;
  return nullptr;
}

void expect_points(const std::vector<std::pair<double, double>>& points, const graph::Scan& scan,
                   const std::vector<std::string>& viewpoints, const PlanExpectation& t) {
  ASSERT_EQ(points.size(), viewpoints.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [x, y] = t.pixel(scan.position(scan.index(viewpoints[i])));
    EXPECT_NEAR(points[i].first, x, kSvgTolerance) << i;
    EXPECT_NEAR(points[i].second, y, kSvgTolerance) << i;
  }
}

// episode_plan.hpp: a viewpoint more than 1.5 m below the lowest or above the highest viewpoint of the
// reference path and the trajectory is on another floor (class other-floor), and so is an edge that
// touches one. Returns how many viewpoints are.
std::size_t expect_floors(const std::vector<SvgElement>& elements, const graph::Scan& scan,
                          const std::vector<std::string>& episode_viewpoints) {
  double lo = 1e9, hi = -1e9;
  for (const auto& v : episode_viewpoints) {
    lo = std::min(lo, scan.position(scan.index(v)).z());
    hi = std::max(hi, scan.position(scan.index(v)).z());
  }
  std::size_t other = 0;
  for (const auto& e : elements) {
    if (!e.has_class("viewpoint")) continue;
    const double z = scan.position(scan.index(e.attr("data-viewpoint"))).z();
    const bool expected = z < lo - 1.5 || z > hi + 1.5;
    EXPECT_EQ(e.has_class("other-floor"), expected) << e.attr("data-viewpoint") << " z " << z;
    other += expected;
  }
  return other;
}

std::vector<std::string> walk_of(const graph::Trajectory& t) {
  return graph::without_consecutive_repeats(t, &graph::TrajectoryEntry::viewpoint);
}

TEST(DrawCli, SvgHoldsTheGraphThePathAndTheTrajectoryWhereTheTransformPutsThem) {
  const auto& w = world();
  const auto out = temp_dir("draw-cli-svg") / "plan.svg";
  const auto elements = draw_svg(draw_args(w, out), out);
  const auto t = PlanExpectation::of(w.scan);

  // Every graph edge and every included viewpoint, each circle at its viewpoint.
  EXPECT_EQ(with_class(elements, "edge").size(), w.scan.num_edges());
  const auto viewpoints = with_class(elements, "viewpoint");
  EXPECT_EQ(viewpoints.size(), w.scan.num_included());
  for (const auto* v : viewpoints) {
    const auto [x, y] = t.pixel(w.scan.position(w.scan.index(v->attr("data-viewpoint"))));
    EXPECT_NEAR(v->number("cx"), x, kSvgTolerance);
    EXPECT_NEAR(v->number("cy"), y, kSvgTolerance);
  }
  // Start (a 16 px square) and goal markers, the 3 m circle around the goal.
  const auto* start = with_id(elements, "start");
  const auto* goal = with_id(elements, "goal");
  ASSERT_TRUE(start && goal);
  const auto [sx, sy] = t.pixel(w.scan.position(w.scan.index(w.episode.start())));
  EXPECT_NEAR(start->number("x") + start->number("width") / 2, sx, kSvgTolerance);
  EXPECT_NEAR(start->number("y") + start->number("height") / 2, sy, kSvgTolerance);
  EXPECT_EQ(start->attr("fill"), "#00c853");
  const auto [gx, gy] = t.pixel(w.scan.position(w.scan.index(w.episode.goal())));
  EXPECT_NEAR(goal->number("cx"), gx, kSvgTolerance);
  EXPECT_NEAR(goal->number("cy"), gy, kSvgTolerance);
  EXPECT_EQ(goal->attr("fill"), "#d500f9");
  const auto circles = with_class(elements, "success-circle");
  ASSERT_EQ(circles.size(), 1u);
  EXPECT_NEAR(circles[0]->number("cx"), gx, kSvgTolerance);
  EXPECT_NEAR(circles[0]->number("r"), 3 * t.scale, kSvgTolerance);
  // The reference path and the trajectory's viewpoints (consecutive repeats removed).
  const auto reference = with_class(elements, "reference");
  ASSERT_EQ(reference.size(), 1u);
  expect_points(reference[0]->points(), w.scan, w.episode.path, t);
  graph::Trajectory trajectory;
  for (const auto& r : evaluation::read_results(w.results))
    if (r.instr_id == w.episode.instr_id) trajectory = r.trajectory;
  const auto lines = with_class(elements, "trajectory");
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_GT(walk_of(trajectory).size(), 1u);
  expect_points(lines[0]->points(), w.scan, walk_of(trajectory), t);
  auto episode_viewpoints = w.episode.path;
  for (const auto& v : walk_of(trajectory)) episode_viewpoints.push_back(v);
  expect_floors(elements, w.scan, episode_viewpoints);
  const auto* end = with_id(elements, "end");
  ASSERT_TRUE(end);
  const auto [ex, ey] = t.pixel(w.scan.position(w.scan.index(trajectory.back().viewpoint)));
  EXPECT_NEAR(end->number("cx"), ex, kSvgTolerance);
  EXPECT_NEAR(end->number("cy"), ey, kSvgTolerance);
  // The scale bar is as long as the metres it says, and the title holds the instruction's first words.
  const auto bars = with_class(elements, "scale-bar");
  ASSERT_EQ(bars.size(), 1u);
  EXPECT_NEAR(bars[0]->number("x2") - bars[0]->number("x1"), bars[0]->number("data-metres") * t.scale, 0.11);
  const auto titles = with_class(elements, "title");
  ASSERT_FALSE(titles.empty());
  EXPECT_EQ(w.episode.instruction.rfind(titles[0]->text, 0), 0u) << titles[0]->text;
}

TEST(DrawCli, EdgesWalkedMoreThanOnceAreDashed) {
  const auto& w = world();
  const auto dir = temp_dir("draw-cli-back-and-forth");
  // start -> a neighbour -> start -> the reference path: the first edge is walked twice.
  const auto s = w.scan.index(w.episode.start());
  auto neighbour = w.scan.neighbors(s)[0];
  if (w.scan.viewpoint_id(neighbour) == w.episode.path[1] && w.scan.degree(s) > 1)
    neighbour = w.scan.neighbors(s)[1];
  graph::Trajectory trajectory{{w.episode.start(), 0, 0}, {w.scan.viewpoint_id(neighbour), 0, 0}};
  for (const auto& v : w.episode.path) trajectory.push_back({v, 0, 0});
  evaluation::write_results(dir / "explore.json", {{w.episode.instr_id, trajectory}});
  auto args = draw_args(w, dir / "plan.svg", false);
  for (const char* a : {"--results"}) args.push_back(a);
  args.push_back((dir / "explore.json").string());
  const auto elements = draw_svg(args, dir / "plan.svg");
  const auto dashed = with_class(elements, "back-and-forth");
  ASSERT_EQ(dashed.size(), 2u);
  EXPECT_EQ(dashed[0]->attr("data-from"), w.episode.start());
  EXPECT_EQ(dashed[0]->attr("data-to"), w.scan.viewpoint_id(neighbour));
  EXPECT_EQ(dashed[1]->attr("data-from"), w.scan.viewpoint_id(neighbour));
  EXPECT_EQ(dashed[1]->attr("data-to"), w.episode.start());
  for (const auto* d : dashed) EXPECT_TRUE(d->has("stroke-dasharray"));
  EXPECT_TRUE(with_class(elements, "trajectory")[0]->attr("stroke-dasharray").empty());
}

TEST(DrawCli, WithoutResultsThePlanHasNoTrajectory) {
  const auto& w = world();
  const auto out = temp_dir("draw-cli-plain") / "plan.svg";
  const auto elements = draw_svg(draw_args(w, out, false), out);
  EXPECT_TRUE(with_class(elements, "trajectory").empty());
  EXPECT_EQ(with_class(elements, "reference").size(), 1u);
  EXPECT_TRUE(with_id(elements, "start") && with_id(elements, "goal"));
}

TEST(DrawCli, PngMarkersLieAtTheirViewpointsPixels) {
#ifndef AVLN_TEST_HAVE_CAIRO
  GTEST_SKIP() << "built without cairo: no PNG output";
#else
  const auto& w = world();
  const auto out = temp_dir("draw-cli-png") / "plan.png";
  const auto r = run_cli(draw_args(w, out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto image = read_png(out);
  EXPECT_EQ(image.width, 1000);
  EXPECT_EQ(image.height, 870);
  const auto t = PlanExpectation::of(w.scan);
  const Region plan{0, 0, 745, 870};  // the legend's swatches lie right of the plan square
  for (const auto& [viewpoint, color] : {std::pair{w.episode.start(), PlanExpectation::kStart},
                                         std::pair{w.episode.goal(), PlanExpectation::kGoal}}) {
    int count = 0;
    const auto found = image.centroid_of({color[0], color[1], color[2]}, plan, 0, &count);
    ASSERT_TRUE(found) << viewpoint;
    EXPECT_GT(count, 60);  // most of the marker's ~200 px (16 px square, 8 px radius disc) are exact
    const auto [x, y] = t.pixel(w.scan.position(w.scan.index(viewpoint)));
    EXPECT_NEAR(found->first, x, 1.0) << viewpoint;
    EXPECT_NEAR(found->second, y, 1.0) << viewpoint;
  }
#endif
}

// cairo is opened on the first PNG only (docs/design-notes.md): avln neither links it nor loads it for
// an SVG.
TEST(DrawCli, CairoIsLoadedForPngOnly) {
  const auto ldd = run_process({"ldd", cli_program("avln").string()});
  ASSERT_EQ(ldd.exit_code, 0) << ldd.err;
  EXPECT_EQ(ldd.out.find("libcairo"), std::string::npos) << ldd.out;
  const auto dir = temp_dir("draw-cli-loads");
  const auto svg = run_cli(draw_args(world(), dir / "plan.svg"), {"LD_DEBUG=libs"});
  ASSERT_EQ(svg.exit_code, 0);
  EXPECT_EQ(svg.err.find("libcairo"), std::string::npos);
#ifdef AVLN_TEST_HAVE_CAIRO
  const auto png = run_cli(draw_args(world(), dir / "plan.png"), {"LD_DEBUG=libs"});
  ASSERT_EQ(png.exit_code, 0);
  EXPECT_NE(png.err.find("libcairo.so.2"), std::string::npos);
#endif
}

TEST(DrawCli, PngWithoutCairoIsOneLineError) {
#ifdef AVLN_TEST_HAVE_CAIRO
  GTEST_SKIP() << "built with cairo";
#else
  const auto out = temp_dir("draw-cli-no-cairo") / "plan.png";
  const auto r = run_cli(draw_args(world(), out));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "avln: error: " + out.string() +
                       ": --out: PNG output is not built (cairo was not found); write .svg instead\n");
#endif
}

TEST(DrawCli, BadInputIsOneLineErrorNamingTheFileAndTheItem) {
  const auto& w = world();
  const auto dir = temp_dir("draw-cli-bad");
  const auto one_line = [](const CliResult& r, const std::string& expected) {
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "avln: error: " + expected + "\n");
  };
  auto args = draw_args(w, dir / "plan.svg");
  args[6] = "999999_9";
  one_line(run_cli(args), w.episodes.string() + ": instr_id 999999_9: no such episode");

  const auto other = dir / "other.json";
  evaluation::write_results(other, {{"999999_0", {{w.episode.start(), 0, 0}}}});
  args = draw_args(w, dir / "plan.svg", false);
  args.push_back("--results");
  args.push_back(other.string());
  one_line(run_cli(args),
           other.string() + ": instr_id " + w.episode.instr_id + ": no trajectory for this episode");

  const auto unknown = dir / "unknown.json";
  evaluation::write_results(unknown, {{w.episode.instr_id, {{w.episode.start(), 0, 0}, {"deadbeef", 0, 0}}}});
  args.back() = unknown.string();
  one_line(run_cli(args), unknown.string() + ": instr_id " + w.episode.instr_id +
                              ": trajectory entry 1: unknown viewpoint deadbeef (scan " + w.scan.name() +
                              ")");

  one_line(run_cli(draw_args(w, dir / "plan.gif")),
           (dir / "plan.gif").string() + ": --out: unsupported extension '.gif' (use .svg or .png)");
  EXPECT_FALSE(std::filesystem::exists(dir / "plan.svg"));
}

TEST(DrawCli, RealEpisodeOfTheShortestAgent) {
  AVLN_REQUIRE_DATA();
  const auto data = data_dir();
  const auto episodes = data / "R2R" / "R2R_val_seen.json";
  // 5628_0: a scan of two floors, the lower one faded (docs/gallery.md).
  graph::Episode episode;
  const auto dataset = graph::Dataset::load(episodes);
  for (const auto& e : dataset.episodes())
    if (e.instr_id == "5628_0") episode = e;
  ASSERT_EQ(episode.instr_id, "5628_0");
  const auto scan = graph::Scan::load(data / "connectivity" / (episode.scan + "_connectivity.json"));
  const auto out = temp_dir("draw-cli-real") / "plan.svg";
  const auto elements =
      draw_svg({"draw", "--connectivity", (data / "connectivity").string(), "--episodes", episodes.string(),
                "--results", (data / "reference" / "val_seen" / "shortest_agent.json.gz").string(),
                "--instr-id", episode.instr_id, "--out", out.string()},
               out);
  const auto t = PlanExpectation::of(scan);
  EXPECT_EQ(with_class(elements, "edge").size(), scan.num_edges());
  EXPECT_EQ(with_class(elements, "viewpoint").size(), scan.num_included());
  // The shortest agent walks the reference path, once.
  const auto lines = with_class(elements, "trajectory");
  ASSERT_EQ(lines.size(), 1u);
  expect_points(lines[0]->points(), scan, episode.path, t);
  EXPECT_TRUE(with_class(elements, "back-and-forth").empty());
  EXPECT_GT(expect_floors(elements, scan, episode.path), 10u);
  bool success = false;
  for (const auto& e : with_class(elements, "subtitle"))
    success = e->text.find("NE 0.00 m") != std::string::npos;
  EXPECT_TRUE(success);
}

}  // namespace
}  // namespace avln::test
