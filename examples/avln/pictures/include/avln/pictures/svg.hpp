// A Picture as an SVG document, written directly (no library): one element per shape, in order, with
// the shape's id, class and data-* attributes; coordinates with one decimal.
// Usage: std::string svg = avln::pictures::to_svg(picture);
#pragma once

#include <avln/pictures/picture.hpp>
#include <string>
#include <string_view>

namespace avln::pictures {

std::string to_svg(const Picture& picture);
// Text with &, <, >, " and ' escaped for XML content and attribute values.
std::string xml_escape(std::string_view text);

}  // namespace avln::pictures
