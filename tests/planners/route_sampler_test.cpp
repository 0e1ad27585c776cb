// Route sampler: the R2R protocol on random and real scans, spread, determinism, R2R files, bad input.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/route_sampler.hpp>
#include <cmath>
#include <numbers>
#include <set>
#include <tuple>

#include "random_scan.hpp"
#include "synthetic_scans.hpp"
#include "test_data.hpp"

using avln::test::error_of;

namespace {

using avln::graph::ScanSet;
using avln::graph::VertexId;
using avln::planners::RouteExclusions;
using avln::planners::RouteSamplerOptions;
using avln::planners::sample_routes;

// Brute force: ordered pairs passing the filters, by the definition.
std::size_t count_candidates(const ScanSet& set, std::size_t i, const avln::planners::RouteBounds& b) {
  const auto& scan = set.scan_at(i);
  const auto& sp = set.paths_at(i);
  std::size_t n = 0;
  for (VertexId s = 0; s < scan.size(); ++s)
    for (VertexId g = 0; g < scan.size(); ++g) {
      if (s == g || !std::isfinite(sp.distance(s, g)) || sp.distance(s, g) < b.min_length) continue;
      const std::size_t edges = sp.path(s, g).size() - 1;
      if (edges >= b.min_edges && edges <= b.max_edges) ++n;
    }
  return n;
}

void check_route(const ScanSet& set, const avln::planners::SampledRoute& r,
                 const avln::planners::RouteBounds& b) {
  const auto& sp = set.paths_at(r.scan);
  const VertexId s = r.path.front(), g = r.path.back();
  RC_ASSERT(s != g);
  RC_ASSERT(r.path == sp.path(s, g));
  RC_ASSERT(r.path.size() - 1 >= b.min_edges && r.path.size() - 1 <= b.max_edges);
  RC_ASSERT(sp.distance(s, g) >= b.min_length);
  RC_ASSERT(r.distance == std::round(sp.distance(s, g) * 100) / 100);
  RC_ASSERT(r.heading >= 0 && r.heading < 2 * std::numbers::pi);
  RC_ASSERT(std::fabs(r.heading * 1000 - std::round(r.heading * 1000)) < 1e-6);
}

RC_GTEST_PROP(RouteSamplerProperty, RandomScansFollowTheProtocol, ()) {
  std::vector<avln::graph::Scan> scans;
  scans.push_back(*avln::test::gen_scan(16));
  const auto set = ScanSet::from_scans(std::move(scans), 1);
  avln::planners::RouteBounds b;
  b.min_edges = *rc::gen::inRange<std::size_t>(1, 4);
  b.max_edges = b.min_edges + *rc::gen::inRange<std::size_t>(0, 3);
  b.min_length = *rc::gen::element(0.0, 5.0, 20.0);
  const std::vector<std::string> names{set.scan_at(0).name()};
  const auto count = *rc::gen::inRange<std::size_t>(0, 40);
  const auto sample = sample_routes(set, names, count, {}, {b, *rc::gen::arbitrary<std::uint64_t>()});
  const std::size_t expected = count_candidates(set, 0, b);
  RC_ASSERT(sample.available == expected);
  RC_ASSERT(sample.routes.size() == std::min(count, expected));
  std::set<std::pair<VertexId, VertexId>> seen;
  for (const auto& r : sample.routes) {
    check_route(set, r, b);
    RC_ASSERT(seen.insert({r.path.front(), r.path.back()}).second);
  }
}

// Two real scans, loaded once.
const ScanSet& two_scans() {
  static const ScanSet set =
      ScanSet::load(avln::test::data_dir() / "connectivity", {"2t7WUuJeko7", "gZ6f7yhEvPG"}, 2);
  return set;
}
const std::vector<std::string> kTwo{"2t7WUuJeko7", "gZ6f7yhEvPG"};

// Train's routes, scans and (scan, start, goal) exclusions, loaded once.
struct Train {
  avln::graph::Dataset dataset;
  std::vector<std::string> names;
  RouteExclusions exclusions;
};
const Train& train() {
  static const Train t = [] {
    Train x{avln::graph::Dataset::load(avln::test::data_dir() / "R2R" / "R2R_train.json"), {}, {}};
    x.names = x.dataset.scans();
    for (const auto& r : x.dataset.paths()) x.exclusions.add(r.scan, r.path.front(), r.path.back());
    return x;
  }();
  return t;
}

// The tests below run twice: on two real scans (skipped without the data) and on the first two
// houses of a synthetic world generated in the test (at positions 0 and 1 of its ScanSet).
enum class Source { real, synthetic };

class RouteSamplerOnScans : public ::testing::TestWithParam<Source> {
 protected:
  void SetUp() override {
    if (GetParam() == Source::real) AVLN_REQUIRE_DATA();
  }
  bool real() const { return GetParam() == Source::real; }
  const ScanSet& scans() const { return real() ? two_scans() : avln::test::synthetic_scans().scans; }
  const std::vector<std::string>& names() const {
    static const std::vector<std::string> synthetic(
        avln::test::synthetic_scans().world.train_scans().begin(),
        avln::test::synthetic_scans().world.train_scans().begin() + 2);
    return real() ? kTwo : synthetic;
  }
  // The routes to match: R2R train, or the synthetic world's train split.
  const std::vector<avln::graph::PathRecord>& reference_routes() const {
    return real() ? train().dataset.paths() : avln::test::synthetic_scans().train.paths();
  }
};

INSTANTIATE_TEST_SUITE_P(, RouteSamplerOnScans, ::testing::Values(Source::real, Source::synthetic),
                         [](const auto& p) { return p.param == Source::real ? "real" : "synthetic"; });

TEST_P(RouteSamplerOnScans, SameSeedSameBytesOtherSeedOtherRoutes) {
  const auto a = sample_routes(scans(), names(), 300, {}, {{}, 5});
  const auto b = sample_routes(scans(), names(), 300, {}, {{}, 5});
  const auto c = sample_routes(scans(), names(), 300, {}, {{}, 6});
  EXPECT_EQ(avln::planners::routes_json(scans(), a.routes), avln::planners::routes_json(scans(), b.routes));
  EXPECT_NE(avln::planners::routes_json(scans(), a.routes), avln::planners::routes_json(scans(), c.routes));
}

TEST_P(RouteSamplerOnScans, ExcludedRoutesAreNeverSampled) {
  const auto all = sample_routes(scans(), names(), avln::planners::kAllRoutes, {});
  RouteExclusions ex;
  for (std::size_t i = 0; i < all.routes.size(); i += 2) {
    const auto& r = all.routes[i];
    const auto& scan = scans().scan_at(r.scan);
    ex.add(scan.name(), scan.viewpoint_id(r.path.front()), scan.viewpoint_id(r.path.back()));
  }
  const auto rest = sample_routes(scans(), names(), avln::planners::kAllRoutes, ex);
  EXPECT_EQ(rest.available, all.routes.size() - ex.size());
  EXPECT_EQ(rest.routes.size(), rest.available);
  for (const auto& r : rest.routes) {
    const auto& scan = scans().scan_at(r.scan);
    EXPECT_FALSE(
        ex.contains(scan.name(), scan.viewpoint_id(r.path.front()), scan.viewpoint_id(r.path.back())));
  }
}

TEST(RouteSampler, ExclusionsFromAnR2RFile) {
  AVLN_REQUIRE_DATA();
  const auto file = avln::test::data_dir() / "R2R" / "R2R_val_seen.json";
  RouteExclusions ex;
  ex.add_file(file);
  EXPECT_EQ(ex.size(), 340u);
  const auto data = avln::graph::Dataset::load(file);
  const auto& first = data.paths().front();
  EXPECT_TRUE(ex.contains(first.scan, first.path.front(), first.path.back()));
  EXPECT_FALSE(ex.contains(first.scan, first.path.back(), first.path.front()));
}

TEST(RouteSamplerSynthetic, ExclusionsFromAnR2RFile) {
  const auto& world = avln::test::synthetic_scans();
  const auto file = avln::test::write_file(avln::test::temp_dir("routes-synthetic-exclude") / "val_seen.json",
                                           world.world.files().at("R2R/R2R_val_seen.json"));
  RouteExclusions ex;
  ex.add_file(file);
  std::set<std::tuple<std::string, std::string, std::string>> distinct;
  for (const auto& r : world.val_seen.paths()) distinct.insert({r.scan, r.path.front(), r.path.back()});
  ASSERT_GT(distinct.size(), 5u);
  EXPECT_EQ(ex.size(), distinct.size());
  for (const auto& [scan, start, goal] : distinct) {
    EXPECT_TRUE(ex.contains(scan, start, goal));
    if (!distinct.contains({scan, goal, start})) {
      EXPECT_FALSE(ex.contains(scan, goal, start));
    }
  }
}

TEST_P(RouteSamplerOnScans, SpreadFollowsFilteredYieldOfSize) {
  const auto& set = scans();
  double w[2];
  for (std::size_t i = 0; i < 2; ++i)
    w[i] = static_cast<double>(count_candidates(set, i, {})) /
           static_cast<double>(set.scan_at(i).num_nodes() - 1);
  const auto sample = sample_routes(set, names(), 300, {});
  ASSERT_EQ(sample.routes.size(), 300u);
  std::size_t first = 0;
  for (const auto& r : sample.routes) first += r.scan == 0 ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(first), 300 * w[0] / (w[0] + w[1]), 1.0);
  EXPECT_NE(first, 150u);  // the two scans differ in yield
}

TEST_P(RouteSamplerOnScans, JsonRoundTripsThroughTheR2RReader) {
  const auto sample = sample_routes(scans(), names(), 50, {}, {{}, 9});
  const auto data =
      avln::graph::Dataset::parse(avln::planners::routes_json(scans(), sample.routes, 100), "x");
  const auto& back = data.paths();
  ASSERT_EQ(back.size(), 50u);
  EXPECT_NO_THROW(data.validate(scans()));
  for (std::size_t i = 0; i < back.size(); ++i) {
    const auto& scan = scans().scan_at(sample.routes[i].scan);
    EXPECT_EQ(back[i].path_id, 100 + static_cast<long long>(i));
    EXPECT_EQ(back[i].scan, scan.name());
    ASSERT_EQ(back[i].path.size(), sample.routes[i].path.size());
    EXPECT_EQ(back[i].path.back(), scan.viewpoint_id(sample.routes[i].path.back()));
    EXPECT_EQ(back[i].heading, sample.routes[i].heading);
    EXPECT_EQ(back[i].distance, sample.routes[i].distance);
  }
}

avln::planners::RouteStats stats_of(const avln::planners::RouteSample& sample) {
  std::vector<avln::graph::PathRecord> as_r2r;
  for (const auto& r : sample.routes) {
    avln::graph::PathRecord x;
    x.path.resize(r.path.size());
    x.distance = r.distance;
    as_r2r.push_back(x);
  }
  return avln::planners::route_stats(as_r2r);
}

double edge_share(const avln::planners::RouteStats& s, std::size_t e) {
  for (auto [k, n] : s.edges)
    if (k == e) return 100.0 * static_cast<double>(n) / static_cast<double>(s.routes);
  return 0.0;
}

// The requirement: 5000 routes sampled on the train scans matching train have train's edges histogram
// within 5 points and its length quartiles within 10%. (Uniform sampling misses it: measured seed 1,
// 30.9/33.4/35.7% vs 35.4/28.3/36.1%, 8.40/10.43/12.87 m vs 7.51/9.45/11.83 m.)
TEST(RouteSampler, MatchingTrainFollowsTrainsDistribution) {
  AVLN_REQUIRE_DATA();
  const auto& t = train();
  RouteSamplerOptions o;
  o.seed = 1;
  o.match = avln::planners::RouteDistribution(t.dataset.paths(), "R2R_train.json");
  const auto sample = sample_routes(avln::test::real_scans(), t.names, 5000, t.exclusions, o);
  ASSERT_EQ(sample.routes.size(), 5000u);
  const auto got = stats_of(sample);
  const auto want = avln::planners::route_stats(t.dataset.paths());
  for (std::size_t e = 4; e <= 6; ++e)
    EXPECT_NEAR(edge_share(got, e), edge_share(want, e), 5.0) << e << " edges";
  for (int q = 0; q < 3; ++q)
    EXPECT_NEAR(got.quartiles[q] / want.quartiles[q], 1.0, 0.10) << "quartile " << q;
}

TEST_P(RouteSamplerOnScans, MatchingIsSeededAndFollowsTheProtocol) {
  RouteSamplerOptions o;
  o.match = avln::planners::RouteDistribution(reference_routes(), "R2R_train.json");
  o.seed = 3;
  const auto a = sample_routes(scans(), names(), 300, {}, o);
  const auto b = sample_routes(scans(), names(), 300, {}, o);
  o.seed = 4;
  const auto c = sample_routes(scans(), names(), 300, {}, o);
  const auto uniform = sample_routes(scans(), names(), 300, {}, {{}, 3});
  const auto json = avln::planners::routes_json(scans(), a.routes);
  EXPECT_EQ(json, avln::planners::routes_json(scans(), b.routes));
  EXPECT_NE(json, avln::planners::routes_json(scans(), c.routes));
  EXPECT_NE(json, avln::planners::routes_json(scans(), uniform.routes));
  std::size_t first = 0, first_uniform = 0;  // same per-scan allocation as uniform sampling
  for (const auto& r : a.routes) first += r.scan == 0 ? 1 : 0;
  for (const auto& r : uniform.routes) first_uniform += r.scan == 0 ? 1 : 0;
  EXPECT_EQ(first, first_uniform);
  std::set<std::pair<std::size_t, std::pair<VertexId, VertexId>>> seen;
  for (const auto& r : a.routes) {
    const auto& sp = scans().paths_at(r.scan);
    EXPECT_EQ(r.path, sp.path(r.path.front(), r.path.back()));
    EXPECT_GE(r.path.size(), 5u);
    EXPECT_LE(r.path.size(), 7u);
    EXPECT_GE(r.distance, 5.0);
    EXPECT_TRUE(seen.insert({r.scan, {r.path.front(), r.path.back()}}).second);
  }
}

TEST_P(RouteSamplerOnScans, MatchingEveryCandidateWritesThemAll) {
  RouteSamplerOptions o;
  o.match = avln::planners::RouteDistribution(reference_routes(), "R2R_train.json");
  const auto all = sample_routes(scans(), names(), avln::planners::kAllRoutes, {}, o);
  EXPECT_EQ(all.routes.size(), all.available);
  std::set<std::pair<std::size_t, std::pair<VertexId, VertexId>>> seen;
  for (const auto& r : all.routes) seen.insert({r.scan, {r.path.front(), r.path.back()}});
  EXPECT_EQ(seen.size(), all.available);
}

TEST(RouteDistribution, DecileBinsAndCellShares) {
  std::vector<avln::graph::PathRecord> routes(20);
  for (std::size_t i = 0; i < routes.size(); ++i) {
    routes[i].path.resize(i % 2 ? 5 : 6);  // 4 or 5 edges
    routes[i].distance = static_cast<double>(i + 1);
  }
  const avln::planners::RouteDistribution d(routes, "x");
  ASSERT_EQ(d.bin_edges().size(), 9u);
  EXPECT_DOUBLE_EQ(d.bin_edges()[0], 2.9);  // 10th percentile of 1..20
  EXPECT_DOUBLE_EQ(d.bin_edges()[8], 18.1);
  EXPECT_EQ(d.length_bin(1.0), 0u);
  EXPECT_EQ(d.length_bin(d.bin_edges()[0]), 1u);  // bins are [lower edge, upper edge)
  EXPECT_EQ(d.length_bin(100.0), 9u);
  EXPECT_DOUBLE_EQ(d.share(5, 0), 0.05);  // length 1, path of 6 viewpoints
  EXPECT_DOUBLE_EQ(d.share(4, 0), 0.05);  // length 2
  EXPECT_DOUBLE_EQ(d.share(6, 0), 0.0);
  double total = 0;
  for (std::size_t e = 4; e <= 5; ++e)
    for (std::size_t b = 0; b < 10; ++b) total += d.share(e, b);
  EXPECT_NEAR(total, 1.0, 1e-12);
}

TEST(RouteSampler, StatsHistogramAndQuartiles) {
  std::vector<avln::graph::PathRecord> routes(4);
  for (std::size_t i = 0; i < 4; ++i) {
    routes[i].path.resize(i < 3 ? 5 : 7);
    routes[i].distance = static_cast<double>(i + 1);
  }
  const auto s = avln::planners::route_stats(routes);
  EXPECT_EQ(s.edges, (std::vector<std::pair<std::size_t, std::size_t>>{{4, 3}, {6, 1}}));
  EXPECT_DOUBLE_EQ(s.quartiles[0], 1.75);
  EXPECT_DOUBLE_EQ(s.quartiles[1], 2.5);
  EXPECT_DOUBLE_EQ(s.quartiles[2], 3.25);
}

TEST_P(RouteSamplerOnScans, EmptyScanList) {
  EXPECT_EQ(error_of([this] { (void)sample_routes(scans(), {}, 10, {}); }),
            "route sampler: scan list: empty: name at least one scan");
}

TEST_P(RouteSamplerOnScans, CountTheScansCannotSupplyWritesWhatExists) {
  const auto sample = sample_routes(scans(), names(), 1000000, {});
  EXPECT_TRUE(sample.short_of_request());
  EXPECT_EQ(sample.routes.size(), sample.available);
  EXPECT_GT(sample.available, 100u);
}

TEST_P(RouteSamplerOnScans, UnknownScan) {
  const std::vector<std::string> names{"nope"};
  EXPECT_NE(error_of([&] { (void)sample_routes(scans(), names, 10, {}); }).find("scan nope: unknown scan"),
            std::string::npos);
}

TEST_P(RouteSamplerOnScans, BadBounds) {
  RouteSamplerOptions o;
  o.bounds.min_edges = 5;
  o.bounds.max_edges = 4;
  EXPECT_EQ(error_of([&] { (void)sample_routes(scans(), names(), 10, {}, o); }),
            "route sampler: bounds: need 1 <= min_edges <= max_edges, got 5..4");
}

TEST(RouteSamplerErrors, ExcludeFileNotR2RFormatNamesFileAndRecord) {
  const auto dir = avln::test::temp_dir("routes-bad-exclude");
  const auto file =
      avln::test::write_file(dir / "bad.json", R"([{"path_id": 3, "scan": "x", "heading": 1.0}])");
  RouteExclusions ex;
  EXPECT_EQ(error_of([&] { ex.add_file(file); }), file.string() + ": path_id 3: missing field 'path'");
}

TEST(RouteSamplerErrors, ExcludeFileNotAList) {
  const auto dir = avln::test::temp_dir("routes-bad-exclude-object");
  const auto file = avln::test::write_file(dir / "obj.json", R"({"path_id": 3})");
  RouteExclusions ex;
  const std::string message = error_of([&] { ex.add_file(file); });
  EXPECT_EQ(message.rfind(file.string() + ": ", 0), 0u) << message;
  EXPECT_EQ(ex.size(), 0u);
}

TEST(RouteSamplerErrors, EmptyPathInExcludeRecord) {
  const auto dir = avln::test::temp_dir("routes-bad-exclude-empty");
  const auto file =
      avln::test::write_file(dir / "e.json", R"([{"path_id": 1, "scan": "s", "path": [], "heading": 0}])");
  RouteExclusions ex;
  EXPECT_EQ(error_of([&] { ex.add_file(file); }), file.string() + ": path_id 1.path: empty path");
}

TEST(RouteSamplerErrors, MatchFileNotR2RFormatNamesFileAndRecord) {
  const auto dir = avln::test::temp_dir("routes-bad-match");
  const std::vector<std::filesystem::path> files{
      avln::test::write_file(dir / "bad.json", R"([{"path_id": 7, "scan": "x", "heading": 1.0}])")};
  EXPECT_EQ(error_of([&] { (void)avln::planners::RouteDistribution::load(files); }),
            files[0].string() + ": path_id 7: missing field 'path'");
}

TEST(RouteSamplerErrors, MatchFileEmpty) {
  const auto dir = avln::test::temp_dir("routes-empty-match");
  const std::vector<std::filesystem::path> files{avln::test::write_file(dir / "empty.json", "[]")};
  EXPECT_EQ(error_of([&] { (void)avln::planners::RouteDistribution::load(files); }),
            files[0].string() + ": routes: empty: no reference routes to match");
}

TEST(RouteSamplerErrors, MatchRecordWithoutDistance) {
  const auto dir = avln::test::temp_dir("routes-match-no-distance");
  const std::vector<std::filesystem::path> files{avln::test::write_file(
      dir / "d.json", R"([{"path_id": 2, "scan": "s", "path": ["a", "b"], "heading": 0}])")};
  EXPECT_EQ(error_of([&] { (void)avln::planners::RouteDistribution::load(files); }),
            files[0].string() + ": path_id 2: no finite 'distance': cannot match route lengths");
}

TEST(RouteSamplerErrors, MatchWithoutFiles) {
  EXPECT_EQ(error_of([] { (void)avln::planners::RouteDistribution::load({}); }),
            "route distribution: files: empty: name at least one route file");
}

}  // namespace
