// A plain-text table comparing agents' summaries side by side (one row per agent and split).
// Usage: std::fputs(avln::evaluation::comparison_table({{"shortest", "val_seen", summary}}).c_str(), stdout);
#pragma once

#include <avln/evaluation/evaluator.hpp>
#include <string>
#include <vector>

namespace avln::evaluation {

struct ComparisonRow {
  std::string agent;
  std::string split;
  Summary summary;
};

// Columns: agent, split, n, SR, OSR, SPL, NE, TL, steps, nDTW, SDTW, CLS (rates in percent).
std::string comparison_table(const std::vector<ComparisonRow>& rows);

}  // namespace avln::evaluation
