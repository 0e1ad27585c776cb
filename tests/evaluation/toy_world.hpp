// A tiny hand-made scan for exact metric checks: a-b-c-d on a line 1 m apart, e 4 m from b.
// Usage: const auto& scans = avln::test::toy_scans();  // scan "toy"
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/scan_set.hpp>
#include <string>

namespace avln::test {

// Scan "toy": viewpoints a=(0,0,0), b=(1,0,0), c=(2,0,0), d=(3,0,0), e=(1,4,0); edges a-b, b-c, c-d, b-e.
const graph::ScanSet& toy_scans();
// One path record in the toy scan with `instructions` instructions (path_id 1, path a -> b -> c).
graph::Dataset toy_dataset(int instructions = 3);

}  // namespace avln::test
