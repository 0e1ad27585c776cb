// Format choice and atomic writing of pictures (picture_file.hpp).
#include <avln/graph/error.hpp>
#include <avln/graph/io.hpp>
#include <avln/pictures/picture_file.hpp>
#include <avln/pictures/svg.hpp>
#include <cctype>

namespace avln::pictures {

PictureFormat picture_format(const std::filesystem::path& file, const std::string& option) {
  std::string ext = file.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".svg") return PictureFormat::svg;
  if (ext == ".png") {
    if (!png_supported())
      throw avln::Error(file.string(), option,
                        "PNG output is not built (cairo was not found); write .svg instead");
    return PictureFormat::png;
  }
  throw avln::Error(file.string(), option, "unsupported extension '" + ext + "' (use .svg or .png)");
}

void write_picture(const Picture& picture, const std::filesystem::path& file, const std::string& option) {
  if (picture_format(file, option) == PictureFormat::svg) {
    graph::write_text_file_atomic(file, to_svg(picture));
  } else {
    write_png(picture, file);
  }
}

}  // namespace avln::pictures
