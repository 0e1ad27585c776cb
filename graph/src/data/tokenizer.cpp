#include <fmt/format.h>

#include <algorithm>
#include <avln/graph/data/tokenizer.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/io.hpp>
#include <cctype>
#include <cstring>
#include <sstream>

namespace avln::graph {
namespace {

const std::string kPadToken = "<PAD>";
const std::string kUnkToken = "<UNK>";
const std::string kEosToken = "<EOS>";
const std::string kBosToken = "<BOS>";

bool is_word_char(unsigned char c) { return c >= 0x80 || c == '_' || std::isalnum(c) != 0; }

// Python's str.isspace() on ASCII.
bool is_space(unsigned char c) { return c == ' ' || (c >= '\t' && c <= '\r') || (c >= 0x1c && c <= 0x1f); }

bool is_punctuation(char c) {
  return c != '\0' && std::strchr("!\"#$%&'()*+,-./:;<=>?@[\\]^_`{|}~", c) != nullptr;
}

std::string_view strip(std::string_view s) {
  while (!s.empty() && is_space(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && is_space(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

void add_piece(std::string_view raw, std::vector<std::string>& out) {
  const std::string_view piece = strip(raw);
  if (piece.empty()) return;
  std::string word(piece);
  for (char& c : word) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  const bool punctuation_only = std::all_of(word.begin(), word.end(), is_punctuation);
  const bool dots_only = std::all_of(word.begin(), word.end(), [](char c) { return c == '.'; });
  if (punctuation_only && !dots_only) {
    for (char c : word) out.emplace_back(1, c);
  } else {
    out.push_back(std::move(word));
  }
}

}  // namespace

std::vector<std::string> split_sentence(std::string_view sentence) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (begin < sentence.size()) {
    const bool word = is_word_char(static_cast<unsigned char>(sentence[begin]));
    std::size_t end = begin + 1;
    while (end < sentence.size() && is_word_char(static_cast<unsigned char>(sentence[end])) == word) ++end;
    add_piece(sentence.substr(begin, end - begin), out);
    begin = end;
  }
  return out;
}

Vocabulary Vocabulary::build(const std::vector<const Dataset*>& datasets, std::size_t min_count) {
  std::unordered_map<std::string, std::size_t> counts;
  for (const Dataset* data : datasets) {
    for (const auto& record : data->paths()) {
      for (const auto& text : record.instructions) {
        for (auto& token : split_sentence(text)) ++counts[std::move(token)];
      }
    }
  }
  std::vector<std::pair<std::string, std::size_t>> kept;
  for (auto& [word, count] : counts) {
    if (count >= min_count) kept.emplace_back(word, count);
  }
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second > b.second : a.first < b.first;
  });
  std::vector<std::string> tokens{kPadToken, kUnkToken, kEosToken};
  for (auto& [word, count] : kept) tokens.push_back(std::move(word));
  return from_tokens(std::move(tokens), "built vocabulary");
}

Vocabulary Vocabulary::from_tokens(std::vector<std::string> tokens, const std::string& source) {
  if (tokens.size() < 3 || tokens[0] != kPadToken || tokens[1] != kUnkToken || tokens[2] != kEosToken) {
    throw Error(source, "line 1", "a vocabulary must start with <PAD>, <UNK>, <EOS>");
  }
  Vocabulary vocab;
  if (tokens.back() != kBosToken) tokens.push_back(kBosToken);
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string item = fmt::format("line {}", i + 1);
    if (tokens[i].empty()) throw Error(source, item, "empty token");
    if (tokens[i] == kBosToken && i + 1 != tokens.size())
      throw Error(source, item, "<BOS> must be the last token");
    if (!vocab.index_.emplace(tokens[i], static_cast<int>(i)).second) {
      throw Error(source, item, fmt::format("duplicate token '{}'", tokens[i]));
    }
  }
  vocab.tokens_ = std::move(tokens);
  return vocab;
}

Vocabulary Vocabulary::load(const std::filesystem::path& file) {
  std::istringstream in(read_text_file(file));
  std::vector<std::string> tokens;
  for (std::string line; std::getline(in, line);) tokens.emplace_back(strip(line));
  if (!tokens.empty() && tokens.back().empty()) tokens.pop_back();
  return from_tokens(std::move(tokens), file.string());
}

void Vocabulary::save(const std::filesystem::path& file) const {
  std::string text;
  for (std::size_t i = 0; i + 1 < tokens_.size(); ++i) {
    text += tokens_[i];
    text += '\n';
  }
  write_text_file_atomic(file, text);
}

int Vocabulary::id(std::string_view token) const {
  const auto it = index_.find(std::string(token));
  return it == index_.end() ? kUnk : it->second;
}

std::optional<std::vector<int>> Vocabulary::encode(std::string_view sentence, std::size_t max_length) const {
  if (max_length < 2) throw Error("", "max_length", "an encoding needs room for <BOS> and <EOS>");
  std::vector<int> ids{bos()};
  for (const auto& token : split_sentence(sentence)) ids.push_back(id(token));
  ids.push_back(kEos);
  if (ids.size() <= 2) return std::nullopt;
  if (ids.size() < max_length) {
    ids.resize(max_length, kPad);
  } else if (ids.size() > max_length) {
    ids.resize(max_length);
    ids.back() = kEos;
  }
  return ids;
}

}  // namespace avln::graph
