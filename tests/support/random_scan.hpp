// RapidCheck generator of random connectivity files (random positions, symmetric unobstructed
// relation, some excluded viewpoints), parsed through Scan::parse like a real file.
// Usage: const auto scan = *avln::test::gen_scan(); // inside an RC_GTEST_PROP
#pragma once

#include <rapidcheck.h>

#include <avln/graph/scan.hpp>
#include <string>

namespace avln::test {

// Connectivity JSON text for `n` viewpoints; `positions` has 3n entries, `edges` n*n flags (only the
// upper triangle is read and mirrored), `excluded` n flags.
std::string connectivity_json(int n, const std::vector<double>& positions, const std::vector<bool>& edges,
                              const std::vector<bool>& excluded);

rc::Gen<graph::Scan> gen_scan(int max_viewpoints = 24);

}  // namespace avln::test
