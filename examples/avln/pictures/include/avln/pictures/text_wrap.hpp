// Word wrapping for titles and legends, by a character budget (the pictures use one sans-serif font,
// about 0.55 em per character).
// Usage: auto lines = avln::pictures::wrap_words(instruction, 100, 3);  // at most 3 lines, "..." if cut
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace avln::pictures {

// Lines of at most `max_chars` characters (a longer word is cut), broken at spaces; whitespace runs
// become one space. When more than `max_lines` would be needed, the last line ends with "...".
std::vector<std::string> wrap_words(std::string_view text, std::size_t max_chars, std::size_t max_lines);

}  // namespace avln::pictures
