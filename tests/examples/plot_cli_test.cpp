// `avln plot` on small written logs: the curves' elements and their points under the documented panel
// transform, several runs overlaid, the PNG, and the one-line errors for unreadable lines.
#include <gtest/gtest.h>

#include <avln/graph/io.hpp>
#include <cmath>

#include "cli_runner.hpp"
#include "png_pixels.hpp"
#include "svg_elements.hpp"
#include "test_data.hpp"

namespace avln::test {
namespace {

// A log of `lines` iterations (10, 20, ...), validation on two sets every 5th line.
std::filesystem::path write_log(const std::filesystem::path& run, int lines, double loss0) {
  std::string text;
  for (int i = 1; i <= lines; ++i) {
    text += "{\"iteration\": " + std::to_string(10 * i) +
            ", \"imitation\": 1.0, \"a2c\": 0.0, \"loss\": " + std::to_string(loss0 / i) +
            ", \"it_per_s\": 9.5, \"elapsed_s\": " + std::to_string(i);
    if (i % 5 == 0)
      text += ", \"val\": {\"seen\": {\"success_rate\": " + std::to_string(0.01 * i) +
              ", \"spl\": " + std::to_string(0.008 * i) +
              "}, \"heldout\": {\"success_rate\": 0.2, \"spl\": 0.1}}";
    text += "}\n";
  }
  return write_file(run / "log.jsonl", text);
}

// Panel rectangles of training_curves.hpp: loss, SR, SPL.
constexpr double kLeft = 80, kWidth = 660, kHeight = 200;
constexpr double kTops[] = {60, 320, 580};

TEST(PlotCli, TwoRunsOverlaidWithLossAndValidationCurves) {
  const auto dir = temp_dir("plot-cli-two");
  const auto a = write_log(dir / "runA", 20, 8.0);
  const auto b = write_log(dir / "runB", 10, 6.0);
  const auto out = dir / "curves.svg";
  const auto r = run_cli({"plot", a.string(), (dir / "runB").string(), "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto elements = svg_elements(graph::read_text_file(out));
  std::vector<const SvgElement*> curves, panels;
  for (const auto& e : elements) {
    if (e.has_class("curve")) curves.push_back(&e);
    if (e.has_class("panel")) panels.push_back(&e);
  }
  // Per run: loss, and SR and SPL of each of the two validation sets.
  ASSERT_EQ(curves.size(), 2u * (1 + 2 * 2));
  ASSERT_EQ(panels.size(), 3u);
  for (int p = 0; p < 3; ++p) {
    EXPECT_EQ(panels[p]->number("x"), kLeft);
    EXPECT_EQ(panels[p]->number("y"), kTops[p]);
  }
  std::size_t loss_curves = 0;
  for (const auto* c : curves) {
    const auto& run = c->attr("data-run");
    ASSERT_TRUE(run == "runA" || run == "runB") << run;
    const auto points = c->points();
    const int lines = run == "runA" ? 20 : 10;
    if (c->attr("data-series") != "loss") {
      EXPECT_EQ(points.size(), static_cast<std::size_t>(lines / 5)) << c->attr("data-series");
      continue;
    }
    ++loss_curves;
    ASSERT_EQ(points.size(), static_cast<std::size_t>(lines));
    // x: iterations 10..200 over the panel's width (runA spans it, runB reaches its middle).
    const double lo = panels[0]->number("data-lo"), hi = panels[0]->number("data-hi");
    for (int i = 0; i < lines; ++i) {
      const double iteration = 10.0 * (i + 1), loss = (run == "runA" ? 8.0 : 6.0) / (i + 1);
      EXPECT_NEAR(points[i].first, kLeft + (iteration - 10) / 190 * kWidth, 0.051);
      EXPECT_NEAR(points[i].second, kTops[0] + kHeight - (loss - lo) / (hi - lo) * kHeight, 0.06);
    }
  }
  EXPECT_EQ(loss_curves, 2u);
  // The legend names the runs by their folders.
  std::size_t named = 0;
  for (const auto& e : elements) named += e.tag == "text" && (e.text == "runA" || e.text == "runB");
  EXPECT_EQ(named, 2u);
}

TEST(PlotCli, PngHasTheRunColours) {
#ifndef AVLN_TEST_HAVE_CAIRO
  GTEST_SKIP() << "built without cairo: no PNG output";
#else
  const auto dir = temp_dir("plot-cli-png");
  const auto out = dir / "curves.png";
  const auto r = run_cli({"plot", write_log(dir / "run", 30, 5.0).string(), "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto image = read_png(out);
  EXPECT_EQ(image.width, 1000);
  EXPECT_EQ(image.height, 830);
  // The first run's colour (31, 119, 180) inside each of the three panels.
  for (double top : kTops) {
    int count = 0;
    image.centroid_of({31, 119, 180}, {int(kLeft), int(top), int(kLeft + kWidth), int(top + kHeight)}, 0,
                      &count);
    EXPECT_GT(count, 20) << top;
  }
#endif
}

TEST(PlotCli, UnreadableLinesAreOneLineErrors) {
  const auto dir = temp_dir("plot-cli-bad");
  const auto check = [&](const std::string& name, const std::string& text, const std::string& expected) {
    const auto log = write_file(dir / name / "log.jsonl", text);
    const auto r = run_cli({"plot", log.string(), "--out", (dir / "c.svg").string()});
    EXPECT_EQ(r.exit_code, 1) << name;
    EXPECT_EQ(r.err.rfind("avln: error: " + log.string() + ": " + expected, 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  check("garbage", "{\"iteration\": 10, \"loss\": 1}\n\n{\"iteration\": 20, \"lo", "line 3: not valid JSON");
  check("no-iteration", "{\"loss\": 1.5}\n", "line 1: missing field 'iteration'");
  check("bad-val", "{\"iteration\": 10, \"loss\": 1, \"val\": {\"seen\": {\"spl\": 0.1}}}\n",
        "line 1: val.seen: missing field 'success_rate'");
  check("empty", "\n", "no log lines");
  const auto r =
      run_cli({"plot", (dir / "garbage" / "log.jsonl").string(), "--out", (dir / "c.pdf").string()});
  EXPECT_EQ(r.err, "avln: error: " + (dir / "c.pdf").string() +
                       ": --out: unsupported extension '.pdf' (use .svg or .png)\n");
  const auto missing = run_cli({"plot", (dir / "nothing").string(), "--out", (dir / "c.svg").string()});
  EXPECT_EQ(missing.err, "avln: error: " + (dir / "nothing").string() + ": log file not found\n");
}

}  // namespace
}  // namespace avln::test
