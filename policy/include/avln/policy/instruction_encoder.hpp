// The follower's instruction encoder from a graph::Vocabulary: [<BOS>] + ids + [<EOS>], padded/cut to
// the follower's max_instruction_length (docs/agent.md 1.1); instructions without tokens give
// an empty encoding, which the follower rejects naming the episode. The encoder shares ownership of
// the vocabulary and only reads it: calls from several threads are safe.
// Usage: using avln::graph::Vocabulary;
//        auto vocab = std::make_shared<const Vocabulary>(Vocabulary::build({&train}));
//        avln::policy::Follower f(config, avln::policy::vocabulary_encoder(vocab, 80), 1);
#pragma once

#include <avln/graph/data/tokenizer.hpp>
#include <avln/policy/follower.hpp>
#include <memory>

namespace avln::policy {

InstructionEncoder vocabulary_encoder(std::shared_ptr<const graph::Vocabulary> vocabulary,
                                      std::size_t max_length);

// The vocabulary a follower was built with (its config's token list, <BOS> last).
std::shared_ptr<const graph::Vocabulary> follower_vocabulary(const FollowerConfig& config,
                                                             const std::string& source);

}  // namespace avln::policy
