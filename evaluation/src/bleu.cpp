#include <algorithm>
#include <avln/evaluation/bleu.hpp>
#include <avln/evaluation/error.hpp>
#include <cmath>
#include <cstdlib>
#include <map>

namespace avln::evaluation {
namespace {

constexpr int kMaxOrder = 4;

using NgramCounts = std::map<std::vector<std::string>, std::size_t>;

NgramCounts ngrams(const Sentence& s, int n) {
  NgramCounts out;
  const auto size = static_cast<std::size_t>(n);
  for (std::size_t i = 0; i + size <= s.size(); ++i) ++out[Sentence(s.begin() + i, s.begin() + i + size)];
  return out;
}

}  // namespace

BleuScore corpus_bleu(std::span<const Sentence> hypotheses,
                      std::span<const std::vector<Sentence>> references) {
  if (hypotheses.size() != references.size())
    throw Error("", "bleu",
                std::to_string(hypotheses.size()) + " hypotheses but " + std::to_string(references.size()) +
                    " reference sets");
  std::array<std::size_t, kMaxOrder> matches{}, totals{};
  BleuScore out;
  for (std::size_t i = 0; i < hypotheses.size(); ++i) {
    const auto& hypothesis = hypotheses[i];
    const auto& refs = references[i];
    if (refs.empty()) throw Error("", "bleu hypothesis " + std::to_string(i), "has no reference");
    out.hypothesis_length += hypothesis.size();
    std::size_t closest = refs.front().size();
    for (const auto& r : refs) {
      const auto d = [&](std::size_t len) {
        return len > hypothesis.size() ? len - hypothesis.size() : hypothesis.size() - len;
      };
      if (d(r.size()) < d(closest) || (d(r.size()) == d(closest) && r.size() < closest)) closest = r.size();
    }
    out.reference_length += closest;
    for (int n = 1; n <= kMaxOrder; ++n) {
      NgramCounts best;
      for (const auto& r : refs)
        for (const auto& [gram, count] : ngrams(r, n)) best[gram] = std::max(best[gram], count);
      for (const auto& [gram, count] : ngrams(hypothesis, n)) {
        const auto it = best.find(gram);
        matches[n - 1] += std::min(count, it == best.end() ? std::size_t{0} : it->second);
        totals[n - 1] += count;
      }
    }
  }
  double log_sum = 0;
  bool zero = false;
  for (int n = 0; n < kMaxOrder; ++n) {
    out.precisions[n] = totals[n] ? static_cast<double>(matches[n]) / static_cast<double>(totals[n]) : 0.0;
    if (out.precisions[n] == 0)
      zero = true;
    else
      log_sum += std::log(out.precisions[n]);
  }
  const double c = static_cast<double>(out.hypothesis_length), r = static_cast<double>(out.reference_length);
  out.brevity_penalty = c == 0 ? 0.0 : (c > r ? 1.0 : std::exp(1.0 - r / c));
  out.bleu = zero ? 0.0 : out.brevity_penalty * std::exp(log_sum / kMaxOrder);
  return out;
}

}  // namespace avln::evaluation
