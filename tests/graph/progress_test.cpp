// The one progress display: log lines, a line rewritten in place, nothing when quiet; the counters.
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/graph/progress.hpp>
#include <cstdio>
#include <sstream>

namespace {

using avln::graph::Progress;
using avln::graph::ProgressStyle;

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(Progress, LogStylePrintsPlainLinesWithCountsRateAndTimeLeft) {
  std::ostringstream out;
  {
    Progress p(out, ProgressStyle::log, "scans", 4, 0);
    for (std::size_t i = 1; i <= 4; ++i) p.update(i, std::string(i, 'x'));
    p.finish();  // the last state was printed already: no repeat
  }
  const auto text = out.str();
  EXPECT_EQ(count(text, "\n"), 4u) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos);
  EXPECT_NE(text.find("scans 1/4  "), std::string::npos) << text;
  EXPECT_NE(text.find("/s  left "), std::string::npos) << text;
  EXPECT_NE(text.find("scans 4/4"), std::string::npos) << text;
  EXPECT_NE(text.find("  xxxx\n"), std::string::npos) << text;
}

TEST(Progress, LogStyleThrottlesToItsIntervalButAlwaysShowsTheEnd) {
  std::ostringstream out;
  Progress p(out, ProgressStyle::log, "rows", 1000, 3600);
  for (std::size_t i = 1; i <= 999; ++i) p.update(i);
  EXPECT_EQ(out.str(), "");
  p.update(1000);
  EXPECT_EQ(count(out.str(), "\n"), 1u);
  EXPECT_NE(out.str().find("rows 1000/1000"), std::string::npos);
}

TEST(Progress, LineStyleRewritesOneLineAndEndsItOnFinish) {
  std::ostringstream out;
  Progress p(out, ProgressStyle::line, "episodes", 3);
  p.update(1);
  p.update(3);
  EXPECT_EQ(out.str().find('\n'), std::string::npos) << out.str();
  EXPECT_EQ(out.str().rfind("\r\033[2K", 0), 0u);
  p.note("validation SR 0.31");
  EXPECT_NE(out.str().find("\r\033[2Kvalidation SR 0.31\n\r\033[2Kepisodes 3/3"), std::string::npos);
  p.finish("done");
  EXPECT_EQ(out.str().back(), '\n');
  EXPECT_NE(out.str().find("episodes 3/3"), std::string::npos);
  EXPECT_NE(out.str().find("  done\n"), std::string::npos);
}

TEST(Progress, QuietPrintsNothingAndAnUnknownTotalHasNoTimeLeft) {
  std::ostringstream quiet, unknown;
  {
    Progress q(quiet, ProgressStyle::quiet, "iter", 10, 0);
    q.update(5);
    q.note("a note");
    Progress u(unknown, ProgressStyle::log, "viewpoints", 0, 0);
    u.update(7);
  }
  EXPECT_EQ(quiet.str(), "");
  EXPECT_NE(unknown.str().find("viewpoints 7  "), std::string::npos) << unknown.str();
  EXPECT_EQ(unknown.str().find("left"), std::string::npos) << unknown.str();
}

TEST(Progress, AResumedCountStartsItsRateWhereItResumed) {
  std::ostringstream out;
  Progress p(out, ProgressStyle::log, "iter", 100, 0, 90);
  EXPECT_EQ(p.status(90, "").find("iter 90/100  0.00/s"), 0u) << p.status(90, "");
}

TEST(Progress, StyleAndDurations) {
  EXPECT_EQ(avln::graph::progress_style(stdout, true), ProgressStyle::quiet);
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  EXPECT_EQ(avln::graph::progress_style(file, false), ProgressStyle::log);  // not a terminal
  std::fclose(file);
  EXPECT_EQ(avln::graph::format_duration(7.2), "0m07s");
  EXPECT_EQ(avln::graph::format_duration(760), "12m40s");
  EXPECT_EQ(avln::graph::format_duration(7500), "2h05m");
  EXPECT_EQ(avln::graph::format_duration(-3), "0m00s");
}

}  // namespace
