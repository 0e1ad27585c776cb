#include <avln/policy/instruction_encoder.hpp>

namespace avln::policy {

InstructionEncoder vocabulary_encoder(std::shared_ptr<const graph::Vocabulary> vocabulary,
                                      std::size_t max_length) {
  return [vocabulary = std::move(vocabulary), max_length](const std::string& text) {
    const auto ids = vocabulary->encode(text, max_length);
    return ids ? std::vector<std::int64_t>(ids->begin(), ids->end()) : std::vector<std::int64_t>{};
  };
}

std::shared_ptr<const graph::Vocabulary> follower_vocabulary(const FollowerConfig& config,
                                                             const std::string& source) {
  std::vector<std::string> tokens(config.vocabulary.begin(), config.vocabulary.end());
  if (!tokens.empty()) tokens.pop_back();  // <BOS>, appended again by from_tokens
  return std::make_shared<const graph::Vocabulary>(graph::Vocabulary::from_tokens(std::move(tokens), source));
}

}  // namespace avln::policy
