#include <fmt/format.h>

#include <avln/evaluation/comparison_table.hpp>

namespace avln::evaluation {

std::string comparison_table(const std::vector<ComparisonRow>& rows) {
  std::string out =
      fmt::format("{:<10} {:<11} {:>5} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}\n", "agent",
                  "split", "n", "SR", "OSR", "SPL", "NE", "TL", "steps", "nDTW", "SDTW", "CLS");
  for (const auto& r : rows) {
    const Summary& s = r.summary;
    out += fmt::format(
        "{:<10} {:<11} {:>5} {:>6.1f} {:>6.1f} {:>6.1f} {:>6.2f} {:>6.2f} {:>6.1f} {:>6.1f} {:>6.1f} "
        "{:>6.1f}\n",
        r.agent, r.split, s.num_scored, 100 * s.success_rate, 100 * s.oracle_success_rate, 100 * s.spl,
        s.nav_error, s.length, s.steps, 100 * s.ndtw, 100 * s.sdtw, 100 * s.cls);
  }
  return out;
}

}  // namespace avln::evaluation
