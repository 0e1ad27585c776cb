// The PNG backend (picture_file.hpp): the Picture painted by cairo on an ARGB32 image surface of
// width x height pixels, one pixel per picture unit, then written as PNG through a temporary file.
// cairo is opened with dlopen on the first PNG (libcairo.so.2), not linked: linking it loads cairo and
// its X11 and font libraries into every avln command and about doubled `avln --help` (11 -> 19 ms).
#include <cairo.h>
#include <dlfcn.h>

#include <avln/graph/error.hpp>
#include <avln/graph/io.hpp>
#include <avln/pictures/picture_file.hpp>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

namespace avln::pictures {
namespace {

// The cairo functions used, resolved once; each pointer has the type of the header's declaration.
// clang-format off
#define AVLN_CAIRO_FUNCTIONS(X)                                                         \
  X(image_surface_create) X(surface_destroy) X(create) X(destroy) X(set_line_cap)      \
  X(set_line_join) X(set_source_rgba) X(paint) X(status) X(status_to_string)          \
  X(surface_flush) X(surface_write_to_png_stream) X(move_to) X(line_to) X(close_path)        \
  X(new_sub_path) X(arc) X(rectangle) X(select_font_face) X(set_font_size)            \
  X(text_extents) X(show_text) X(new_path) X(fill) X(fill_preserve) X(set_line_width) \
  X(set_dash) X(stroke)
// clang-format on

struct Cairo {
#define AVLN_CAIRO_POINTER(name) decltype(&::cairo_##name) name = nullptr;
  AVLN_CAIRO_FUNCTIONS(AVLN_CAIRO_POINTER)
#undef AVLN_CAIRO_POINTER
  std::string error;  // why it could not be loaded; empty when loaded
};

const Cairo& cairo() {
  static const Cairo api = [] {
    Cairo c;
    void* library = dlopen("libcairo.so.2", RTLD_NOW | RTLD_LOCAL);
    if (!library) {
      c.error = std::string("cannot load cairo for PNG output: ") + dlerror();
      return c;
    }
#define AVLN_CAIRO_RESOLVE(name)                                                        \
  c.name = reinterpret_cast<decltype(&::cairo_##name)>(dlsym(library, "cairo_" #name)); \
  if (!c.name && c.error.empty()) c.error = "cairo lacks cairo_" #name;
    AVLN_CAIRO_FUNCTIONS(AVLN_CAIRO_RESOLVE)
#undef AVLN_CAIRO_RESOLVE
    return c;
  }();
  return api;
}

void set_color(cairo_t* cr, const Color& c) {
  cairo().set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, c.alpha);
}

void path_of(cairo_t* cr, const Shape& s) {
  using Kind = Shape::Kind;
  switch (s.kind) {
    case Kind::line:
    case Kind::polyline:
    case Kind::polygon:
      for (std::size_t i = 0; i < s.points.size(); ++i) {
        if (i == 0) {
          cairo().move_to(cr, s.points[i].x, s.points[i].y);
        } else {
          cairo().line_to(cr, s.points[i].x, s.points[i].y);
        }
      }
      if (s.kind == Kind::polygon) cairo().close_path(cr);
      break;
    case Kind::circle:
      cairo().new_sub_path(cr);
      cairo().arc(cr, s.points.at(0).x, s.points.at(0).y, s.radius, 0, 2 * std::numbers::pi);
      break;
    case Kind::rect:
      cairo().rectangle(cr, s.points.at(0).x, s.points.at(0).y, s.width, s.height);
      break;
    case Kind::text:
      break;
  }
}

void paint_text(cairo_t* cr, const Shape& s) {
  cairo().select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           s.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo().set_font_size(cr, s.font_size);
  cairo_text_extents_t extents;
  cairo().text_extents(cr, s.text.c_str(), &extents);
  double x = s.points.at(0).x;
  if (s.anchor == Anchor::middle) x -= extents.x_advance / 2;
  if (s.anchor == Anchor::end) x -= extents.x_advance;
  set_color(cr, s.fill.value_or(Color{}));
  cairo().move_to(cr, x, s.points.at(0).y);
  cairo().show_text(cr, s.text.c_str());
  cairo().new_path(cr);
}

void paint(cairo_t* cr, const Shape& s) {
  if (s.kind == Shape::Kind::text) return paint_text(cr, s);
  path_of(cr, s);
  const bool fills = s.fill && s.kind != Shape::Kind::line && s.kind != Shape::Kind::polyline;
  if (fills) {
    set_color(cr, *s.fill);
    if (s.stroke) {
      cairo().fill_preserve(cr);
    } else {
      cairo().fill(cr);
    }
  }
  if (s.stroke) {
    set_color(cr, s.stroke->color);
    cairo().set_line_width(cr, s.stroke->width);
    cairo().set_dash(cr, s.stroke->dash.data(), static_cast<int>(s.stroke->dash.size()), 0);
    cairo().stroke(cr);
  }
  cairo().new_path(cr);
}

}  // namespace

bool png_supported() { return true; }

void write_png(const Picture& picture, const std::filesystem::path& file) {
  if (!cairo().error.empty()) throw avln::Error(file.string(), "", cairo().error);
  const int width = static_cast<int>(std::ceil(picture.width));
  const int height = static_cast<int>(std::ceil(picture.height));
  std::unique_ptr<cairo_surface_t, decltype(Cairo::surface_destroy)> surface(
      cairo().image_surface_create(CAIRO_FORMAT_ARGB32, width, height), cairo().surface_destroy);
  std::unique_ptr<cairo_t, decltype(Cairo::destroy)> cr(cairo().create(surface.get()), cairo().destroy);
  cairo().set_line_cap(cr.get(), CAIRO_LINE_CAP_ROUND);
  cairo().set_line_join(cr.get(), CAIRO_LINE_JOIN_ROUND);
  set_color(cr.get(), picture.background);
  cairo().paint(cr.get());
  for (const auto& shape : picture.shapes) paint(cr.get(), shape);
  if (cairo().status(cr.get()) != CAIRO_STATUS_SUCCESS)
    throw avln::Error(file.string(), "",
                      std::string("cairo: ") + cairo().status_to_string(cairo().status(cr.get())));
  cairo().surface_flush(surface.get());
  // Encoded in memory, then written as every output is (graph::write_text_file_atomic), so that a full
  // disk gives the same error and leaves nothing behind.
  std::string png;
  const auto append = [](void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  };
  const auto status = cairo().surface_write_to_png_stream(surface.get(), append, &png);
  if (status != CAIRO_STATUS_SUCCESS)
    throw avln::Error(file.string(), "",
                      std::string("cannot encode PNG: ") + cairo().status_to_string(status));
  graph::write_text_file_atomic(file, png);
}

}  // namespace avln::pictures
