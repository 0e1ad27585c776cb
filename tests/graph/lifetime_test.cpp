// Classes that keep a pointer to a Scan refuse temporaries at compile time, and accept lvalues.
#include <gtest/gtest.h>

#include <avln/graph/discrete_motion.hpp>
#include <avln/graph/memory_graph.hpp>
#include <avln/graph/scan_graph_traits.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <type_traits>

namespace {

using avln::graph::Scan;

static_assert(!std::is_constructible_v<avln::graph::ShortestPaths, Scan&&>);
static_assert(!std::is_constructible_v<avln::graph::DiscreteMotion, Scan&&>);
static_assert(
    !std::is_constructible_v<avln::graph::DiscreteMotion, Scan&&, avln::graph::DiscreteMotion::Options>);
static_assert(!std::is_constructible_v<avln::graph::MemoryGraph, Scan&&>);
static_assert(!std::is_constructible_v<avln::graph::ScanEdgeLengthMap, Scan&&>);

static_assert(std::is_constructible_v<avln::graph::ShortestPaths, const Scan&>);
static_assert(std::is_constructible_v<avln::graph::DiscreteMotion, const Scan&>);
static_assert(
    std::is_constructible_v<avln::graph::DiscreteMotion, Scan&, avln::graph::DiscreteMotion::Options>);
static_assert(std::is_constructible_v<avln::graph::MemoryGraph, Scan&>);
static_assert(std::is_constructible_v<avln::graph::ScanEdgeLengthMap, const Scan&>);

TEST(Lifetime, TemporariesRefusedAtCompileTime) { SUCCEED() << "checked by the static_asserts above"; }

}  // namespace
