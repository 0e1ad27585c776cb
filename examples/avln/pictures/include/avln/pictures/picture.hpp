// A picture as a flat list of shapes in pixel coordinates (y down), written by the SVG and PNG
// backends alike, so that both formats show the same drawing.
// Usage: avln::pictures::Picture p{.width = 400, .height = 300};
//        p.add(avln::pictures::circle({200, 150}, 5, avln::pictures::Color{0, 200, 83})).cls = "start";
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace avln::pictures {

struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
  double alpha = 1;  // 0 = transparent, 1 = opaque

  Color with_alpha(double a) const { return {r, g, b, a}; }
  std::string hex() const;  // "#rrggbb" (alpha is written separately)
  bool operator==(const Color&) const = default;
};

struct Point {
  double x = 0, y = 0;
};

struct Stroke {
  Color color{};
  double width = 1;
  std::vector<double> dash{};  // on/off lengths in pixels; empty = solid
};

enum class Anchor { start, middle, end };

// One drawing primitive. Which fields matter depends on the kind:
//   line / polyline / polygon: points (stroke; polygon also fill);
//   circle: points[0] = centre, radius; rect: points[0] = top-left corner, width, height;
//   text: points[0] = baseline anchor, text, font_size, anchor, bold.
struct Shape {
  enum class Kind { line, polyline, polygon, circle, rect, text };
  Kind kind = Kind::line;
  std::vector<Point> points{};
  double radius = 0, width = 0, height = 0;
  std::optional<Color> fill{};
  std::optional<Stroke> stroke{};
  std::string text{};
  double font_size = 12;
  Anchor anchor = Anchor::start;
  bool bold = false;
  // SVG only: element id and class, and data-* attributes (name without the "data-" prefix).
  std::string id{}, cls{};
  std::vector<std::pair<std::string, std::string>> data{};
};

struct Picture {
  double width = 0, height = 0;
  Color background{255, 255, 255};
  std::string title{};  // SVG <title>
  std::vector<Shape> shapes{};

  // Appends a shape and returns it, to set its id, class or data.
  Shape& add(Shape s) {
    shapes.push_back(std::move(s));
    return shapes.back();
  }
};

Shape line(Point a, Point b, Stroke stroke);
Shape polyline(std::vector<Point> points, Stroke stroke);
Shape polygon(std::vector<Point> points, std::optional<Color> fill, std::optional<Stroke> stroke = {});
Shape circle(Point centre, double radius, std::optional<Color> fill, std::optional<Stroke> stroke = {});
Shape rect(Point corner, double width, double height, std::optional<Color> fill,
           std::optional<Stroke> stroke = {});
Shape text(Point anchor_point, std::string s, double font_size, Color color, Anchor anchor = Anchor::start,
           bool bold = false);

}  // namespace avln::pictures
