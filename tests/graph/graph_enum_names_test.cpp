// The graph enums read or written as text follow the enum_names.hpp convention: every value has a
// name, names round-trip, unknown names are refused.
#include <gtest/gtest.h>

#include <avln/graph/features/feature_cache.hpp>
#include <avln/graph/features/object_observations.hpp>
#include <avln/graph/memory_graph.hpp>

namespace {

template <class E>
void expect_round_trip(std::initializer_list<E> values, const std::string& choices) {
  for (E v : values) {
    ASSERT_FALSE(avln::enum_name(v).empty());
    EXPECT_EQ(avln::parse_enum<E>(avln::enum_name(v)), v);
  }
  EXPECT_EQ(avln::enum_choices<E>(), choices);
  EXPECT_EQ(avln::parse_enum<E>("no such name"), std::nullopt);
}

TEST(GraphEnumNames, RoundTrip) {
  using namespace avln::graph;
  expect_round_trip({ObjectWeight::area_fraction, ObjectWeight::binary}, "area_fraction, binary");
  expect_round_trip({Normalisation::none, Normalisation::l1, Normalisation::l2}, "none, l1, l2");
  expect_round_trip({FeatureType::float32, FeatureType::float16}, "float32, float16");
  expect_round_trip({MemoryWeight::hops, MemoryWeight::metres}, "hops, metres");
}

}  // namespace
