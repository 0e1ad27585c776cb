// Writing a Picture to a file whose extension picks the format: .svg (always) or .png (cairo, when the
// build found it; otherwise a one-line error).
// Usage: auto format = avln::pictures::picture_format(out, "--out");  // throws for other extensions
//        avln::pictures::write_picture(picture, out);
#pragma once

#include <avln/pictures/picture.hpp>
#include <filesystem>
#include <string>

namespace avln::pictures {

enum class PictureFormat { svg, png };

// The format of `file` by its extension (case-insensitive); throws avln::Error(file, option,
// "unsupported extension ...") for any other, and for .png in a build without cairo.
PictureFormat picture_format(const std::filesystem::path& file, const std::string& option);
// Whether this build writes PNG (cairo was found at configure time).
bool png_supported();
// Writes atomically (a temporary file renamed into place); throws avln::Error naming the file.
void write_picture(const Picture& picture, const std::filesystem::path& file,
                   const std::string& option = "--out");
// The PNG backend alone (png_cairo.cpp, or png_missing.cpp without cairo).
void write_png(const Picture& picture, const std::filesystem::path& file);

}  // namespace avln::pictures
