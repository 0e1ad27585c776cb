// Instruction tokenizer and vocabulary of the R2R Python code (MP / EnvDrop / Active VLN `utils.py`).
// Usage: auto vocab = avln::graph::Vocabulary::build({&train}, 5);
//        std::optional<std::vector<int>> ids = vocab.encode("Walk past the sofa.", 80);
//
// Splitting (`Tokenizer.split_sentence`): split on the regex `(\W+)`, keeping the separators; strip
// and lowercase every piece and drop the empty ones; a piece made only of ASCII punctuation is
// exploded into its characters unless it is made only of dots ("..", kept whole). Word characters are
// ASCII letters, digits and '_' and every non-ASCII byte (so UTF-8 letters stay inside words, as with
// Python's Unicode `\w`); only ASCII whitespace is stripped and only ASCII letters are lowercased.
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace avln::graph {

// The tokens of one instruction, as `Tokenizer.split_sentence` returns them.
std::vector<std::string> split_sentence(std::string_view sentence);

class Vocabulary {
 public:
  static constexpr int kPad = 0;
  static constexpr int kUnk = 1;
  static constexpr int kEos = 2;

  // The words of the instructions of `datasets` with count >= min_count, after <PAD>, <UNK>, <EOS>.
  // Order: descending count, ties alphabetically by byte value. (Python's Counter.most_common breaks
  // ties by first occurrence instead, so tied words of the released train_vocab.txt may be ordered
  // differently; the word set is the same rule.) <BOS> is appended last, as the Tokenizer does.
  static Vocabulary build(const std::vector<const Dataset*>& datasets, std::size_t min_count = 5);
  // Builds from the token list of a vocabulary file (without <BOS>, which is appended). The first three
  // tokens must be <PAD>, <UNK>, <EOS>; tokens must be unique and non-empty. `source` names it in errors.
  static Vocabulary from_tokens(std::vector<std::string> tokens, const std::string& source);
  // Reads a vocabulary text file, one token per line (train_vocab.txt). Throws graph::Error on bad input.
  static Vocabulary load(const std::filesystem::path& file);
  // Writes one token per line without <BOS> (the train_vocab.txt layout), atomically.
  void save(const std::filesystem::path& file) const;

  // Number of ids, <BOS> included (992 for the released train_vocab.txt).
  std::size_t size() const noexcept { return tokens_.size(); }
  int bos() const noexcept { return static_cast<int>(tokens_.size()) - 1; }
  // Id of a token, kUnk for unknown ones.
  int id(std::string_view token) const;
  const std::string& token(int id) const { return tokens_.at(static_cast<std::size_t>(id)); }
  const std::vector<std::string>& tokens() const noexcept { return tokens_; }

  // [<BOS>] + ids + [<EOS>], right-padded with <PAD> to max_length, or cut to max_length with the last
  // slot overwritten by <EOS>. std::nullopt when the instruction has no token (the sample is dropped).
  std::optional<std::vector<int>> encode(std::string_view sentence, std::size_t max_length) const;

 private:
  std::vector<std::string> tokens_;  // ids in order, <BOS> last
  std::unordered_map<std::string, int> index_;
};

}  // namespace avln::graph
