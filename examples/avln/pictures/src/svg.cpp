// The SVG backend (svg.hpp).
#include <fmt/format.h>

#include <avln/pictures/svg.hpp>

namespace avln::pictures {
namespace {

void fill_attributes(std::string& out, const std::optional<Color>& fill) {
  if (!fill) {
    out += " fill=\"none\"";
    return;
  }
  out += fmt::format(" fill=\"{}\"", fill->hex());
  if (fill->alpha < 1) out += fmt::format(" fill-opacity=\"{:.3g}\"", fill->alpha);
}

void stroke_attributes(std::string& out, const std::optional<Stroke>& stroke) {
  if (!stroke) return;
  out += fmt::format(" stroke=\"{}\" stroke-width=\"{:.3g}\"", stroke->color.hex(), stroke->width);
  if (stroke->color.alpha < 1) out += fmt::format(" stroke-opacity=\"{:.3g}\"", stroke->color.alpha);
  if (!stroke->dash.empty()) {
    out += " stroke-dasharray=\"";
    for (std::size_t i = 0; i < stroke->dash.size(); ++i)
      out += fmt::format("{}{:.3g}", i ? " " : "", stroke->dash[i]);
    out += '"';
  }
}

void common_attributes(std::string& out, const Shape& s) {
  if (!s.id.empty()) out += fmt::format(" id=\"{}\"", xml_escape(s.id));
  if (!s.cls.empty()) out += fmt::format(" class=\"{}\"", xml_escape(s.cls));
  for (const auto& [name, value] : s.data) out += fmt::format(" data-{}=\"{}\"", name, xml_escape(value));
}

std::string points_attribute(const std::vector<Point>& points) {
  std::string out;
  for (std::size_t i = 0; i < points.size(); ++i)
    out += fmt::format("{}{:.1f},{:.1f}", i ? " " : "", points[i].x, points[i].y);
  return out;
}

void write_shape(std::string& out, const Shape& s) {
  using Kind = Shape::Kind;
  switch (s.kind) {
    case Kind::line:
      out += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\"", s.points.at(0).x,
                         s.points.at(0).y, s.points.at(1).x, s.points.at(1).y);
      stroke_attributes(out, s.stroke);
      break;
    case Kind::polyline:
    case Kind::polygon:
      out += fmt::format("<{} points=\"{}\"", s.kind == Kind::polyline ? "polyline" : "polygon",
                         points_attribute(s.points));
      fill_attributes(out, s.kind == Kind::polyline ? std::nullopt : s.fill);
      stroke_attributes(out, s.stroke);
      out += " stroke-linejoin=\"round\" stroke-linecap=\"round\"";
      break;
    case Kind::circle:
      out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\"", s.points.at(0).x,
                         s.points.at(0).y, s.radius);
      fill_attributes(out, s.fill);
      stroke_attributes(out, s.stroke);
      break;
    case Kind::rect:
      out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\"",
                         s.points.at(0).x, s.points.at(0).y, s.width, s.height);
      fill_attributes(out, s.fill);
      stroke_attributes(out, s.stroke);
      break;
    case Kind::text: {
      static constexpr const char* anchors[] = {"start", "middle", "end"};
      out +=
          fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"{:.3g}\" text-anchor=\"{}\"",
                      s.points.at(0).x, s.points.at(0).y, s.font_size, anchors[static_cast<int>(s.anchor)]);
      if (s.bold) out += " font-weight=\"bold\"";
      fill_attributes(out, s.fill);
      common_attributes(out, s);
      out += fmt::format(">{}</text>\n", xml_escape(s.text));
      return;
    }
  }
  common_attributes(out, s);
  out += "/>\n";
}

}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string to_svg(const Picture& picture) {
  std::string out = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} "
      "{1:.0f}\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n",
      picture.width, picture.height);
  if (!picture.title.empty()) out += fmt::format("<title>{}</title>\n", xml_escape(picture.title));
  out += fmt::format(
      "<rect id=\"background\" x=\"0\" y=\"0\" width=\"{:.0f}\" height=\"{:.0f}\" fill=\"{}\"/>\n",
      picture.width, picture.height, picture.background.hex());
  for (const auto& shape : picture.shapes) write_shape(out, shape);
  out += "</svg>\n";
  return out;
}

}  // namespace avln::pictures
