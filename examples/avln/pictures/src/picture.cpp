// Shape constructors and colour formatting (picture.hpp).
#include <avln/pictures/picture.hpp>
#include <cstdio>

namespace avln::pictures {

std::string Color::hex() const {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", r, g, b);
  return buffer;
}

Shape line(Point a, Point b, Stroke stroke) {
  return Shape{.kind = Shape::Kind::line, .points = {a, b}, .stroke = std::move(stroke)};
}

Shape polyline(std::vector<Point> points, Stroke stroke) {
  return Shape{.kind = Shape::Kind::polyline, .points = std::move(points), .stroke = std::move(stroke)};
}

Shape polygon(std::vector<Point> points, std::optional<Color> fill, std::optional<Stroke> stroke) {
  return Shape{
      .kind = Shape::Kind::polygon, .points = std::move(points), .fill = fill, .stroke = std::move(stroke)};
}

Shape circle(Point centre, double radius, std::optional<Color> fill, std::optional<Stroke> stroke) {
  return Shape{.kind = Shape::Kind::circle,
               .points = {centre},
               .radius = radius,
               .fill = fill,
               .stroke = std::move(stroke)};
}

Shape rect(Point corner, double width, double height, std::optional<Color> fill,
           std::optional<Stroke> stroke) {
  return Shape{.kind = Shape::Kind::rect,
               .points = {corner},
               .width = width,
               .height = height,
               .fill = fill,
               .stroke = std::move(stroke)};
}

Shape text(Point anchor_point, std::string s, double font_size, Color color, Anchor anchor, bool bold) {
  return Shape{.kind = Shape::Kind::text,
               .points = {anchor_point},
               .fill = color,
               .text = std::move(s),
               .font_size = font_size,
               .anchor = anchor,
               .bold = bold};
}

}  // namespace avln::pictures
