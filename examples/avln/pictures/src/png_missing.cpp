// The PNG backend of a build without cairo: every PNG request is a one-line error.
#include <avln/graph/error.hpp>
#include <avln/pictures/picture_file.hpp>

namespace avln::pictures {

bool png_supported() { return false; }

void write_png(const Picture&, const std::filesystem::path& file) {
  throw avln::Error(file.string(), "", "PNG output is not built (cairo was not found); write .svg instead");
}

}  // namespace avln::pictures
