#include "view_encoding.hpp"

#include <unordered_map>

namespace avln::policy::detail {

ViewEncoderImpl::ViewEncoderImpl(const ObservationSpec& spec,
                                 const std::vector<std::string>& instruction_vocabulary, int word_embedding)
    : tied(spec.view_encoding == ViewEncoding::tied_words),
      visual_size(static_cast<std::int64_t>(spec.visual_size())) {
  if (!tied) return;
  std::unordered_map<std::string, std::int64_t> token_of;
  for (std::size_t i = 0; i < instruction_vocabulary.size(); ++i)
    token_of.emplace(instruction_vocabulary[i], static_cast<std::int64_t>(i));
  std::vector<std::int64_t> tied_tokens, tied_rows, absent_rows;
  for (std::size_t w = 0; w < spec.vocabulary.size(); ++w) {
    const auto it = token_of.find(spec.vocabulary[w]);
    if (it != token_of.end() && it->second != 0) {
      tied_tokens.push_back(it->second);
      tied_rows.push_back(static_cast<std::int64_t>(w));
    } else {
      absent_rows.push_back(static_cast<std::int64_t>(w));
    }
  }
  std::vector<std::int64_t> order(spec.vocabulary.size());
  for (std::size_t i = 0; i < tied_rows.size(); ++i) order[tied_rows[i]] = static_cast<std::int64_t>(i);
  for (std::size_t i = 0; i < absent_rows.size(); ++i)
    order[absent_rows[i]] = static_cast<std::int64_t>(tied_rows.size() + i);
  tokens = torch::tensor(tied_tokens, torch::kLong);
  table_order = torch::tensor(order, torch::kLong);
  absent_count = absent_rows.size();
  if (absent_count > 0)
    absent_words = register_parameter(
        "absent_words", torch::randn({static_cast<std::int64_t>(absent_count), word_embedding}));
}

torch::Tensor ViewEncoderImpl::word_table(const torch::Tensor& word_embedding) const {
  auto rows = word_embedding.index_select(0, tokens);
  if (absent_count > 0) rows = torch::cat({rows, absent_words}, 0);
  return rows.index_select(0, table_order);
}

torch::Tensor ViewEncoderImpl::forward(const torch::Tensor& rows, const torch::Tensor& word_embedding) {
  if (!tied) return rows;
  const auto last = rows.dim() - 1;
  const auto visual = torch::matmul(rows.narrow(last, 0, visual_size), word_table(word_embedding));
  return torch::cat({visual, rows.narrow(last, visual_size, rows.size(last) - visual_size)}, last);
}

torch::Tensor environment_mask(std::int64_t size, double p) {
  if (p <= 0) return torch::ones({size});
  return torch::bernoulli(torch::full({size}, 1.0 - p)).div_(1.0 - p);
}

std::map<std::string, torch::Tensor> environment_masks(const std::vector<std::string>& scans,
                                                       std::int64_t size, double p) {
  std::map<std::string, torch::Tensor> out;
  for (const auto& scan : scans)
    if (!out.count(scan)) out.emplace(scan, environment_mask(size, p));
  return out;
}

torch::Tensor apply_environment_masks(const torch::Tensor& rows, const torch::Tensor& masks) {
  const auto m = masks.size(1);
  return torch::cat({rows.narrow(2, 0, m) * masks.unsqueeze(1), rows.narrow(2, m, rows.size(2) - m)}, 2);
}

}  // namespace avln::policy::detail
