// PNG files read back into pixels with cairo, for tests that look for markers by colour. Only in
// builds that found cairo (AVLN_TEST_HAVE_CAIRO); the tests that need it skip otherwise.
// Usage: auto image = avln::test::read_png(path);  auto c = image.centroid_of({0, 200, 83}, region);
#pragma once

#ifdef AVLN_TEST_HAVE_CAIRO
#include <cairo.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>

namespace avln::test {

struct Rgb {
  int r = 0, g = 0, b = 0;
};
struct Region {
  int x0, y0, x1, y1;  // [x0, x1) x [y0, y1)
};

struct PngImage {
  int width = 0, height = 0;
  std::vector<std::uint32_t> argb;  // premultiplied, row-major

  Rgb at(int x, int y) const {
    const auto p = argb.at(static_cast<std::size_t>(y) * width + x);
    return {int((p >> 16) & 0xff), int((p >> 8) & 0xff), int(p & 0xff)};
  }
  // The mean position (pixel centres) of the pixels within `tolerance` of `color` in `region`, and
  // how many there are.
  std::optional<std::pair<double, double>> centroid_of(Rgb color, Region region, int tolerance = 0,
                                                       int* count = nullptr) const {
    double sx = 0, sy = 0;
    int n = 0;
    for (int y = std::max(0, region.y0); y < std::min(height, region.y1); ++y)
      for (int x = std::max(0, region.x0); x < std::min(width, region.x1); ++x) {
        const auto c = at(x, y);
        if (std::abs(c.r - color.r) <= tolerance && std::abs(c.g - color.g) <= tolerance &&
            std::abs(c.b - color.b) <= tolerance) {
          sx += x + 0.5;
          sy += y + 0.5;
          ++n;
        }
      }
    if (count) *count = n;
    if (n == 0) return std::nullopt;
    return std::pair{sx / n, sy / n};
  }
};

inline PngImage read_png(const std::filesystem::path& file) {
  cairo_surface_t* surface = cairo_image_surface_create_from_png(file.c_str());
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface);
    throw std::runtime_error("cannot read PNG " + file.string());
  }
  PngImage image;
  image.width = cairo_image_surface_get_width(surface);
  image.height = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const auto* data = cairo_image_surface_get_data(surface);
  image.argb.resize(static_cast<std::size_t>(image.width) * image.height);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      image.argb[static_cast<std::size_t>(y) * image.width + x] =
          *reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x);
  cairo_surface_destroy(surface);
  return image;
}

}  // namespace avln::test
#endif
