// Word wrapping (text_wrap.hpp).
#include <avln/pictures/text_wrap.hpp>

namespace avln::pictures {

std::vector<std::string> wrap_words(std::string_view text, std::size_t max_chars, std::size_t max_lines) {
  std::vector<std::string> words;
  std::string word;
  for (char c : text) {
    if (c == ' ' || c == '\n' || c == '\t' || c == '\r') {
      if (!word.empty()) words.push_back(std::move(word));
      word.clear();
    } else {
      word += c;
    }
  }
  if (!word.empty()) words.push_back(std::move(word));
  std::vector<std::string> lines;
  std::string current;
  for (auto& w : words) {
    while (w.size() > max_chars) {  // a word longer than a line is cut
      if (!current.empty()) lines.push_back(std::move(current));
      current.clear();
      lines.push_back(w.substr(0, max_chars));
      w.erase(0, max_chars);
    }
    if (!current.empty() && current.size() + 1 + w.size() > max_chars) {
      lines.push_back(std::move(current));
      current.clear();
    }
    if (!current.empty()) current += ' ';
    current += w;
  }
  if (!current.empty()) lines.push_back(std::move(current));
  if (max_lines > 0 && lines.size() > max_lines) {
    lines.resize(max_lines);
    auto& last = lines.back();
    if (last.size() + 3 > max_chars) last.resize(max_chars > 3 ? max_chars - 3 : 0);
    last += "...";
  }
  return lines;
}

}  // namespace avln::pictures
