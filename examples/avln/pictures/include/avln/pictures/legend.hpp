// A legend column: entries stacked downwards, each a small swatch drawn by the caller and a label
// wrapped to the column's width.
// Usage: Legend legend(picture, {760, 110}, 230);
//        legend.entry([](Picture& p, Point c) { p.add(circle(c, 5, kGoalColor)); }, "goal");
#pragma once

#include <avln/pictures/picture.hpp>
#include <functional>
#include <string>

namespace avln::pictures {

class Legend {
 public:
  using Swatch = std::function<void(Picture&, Point centre)>;

  Legend(Picture& picture, Point top_left, double width)
      : picture_(picture), x_(top_left.x), y_(top_left.y), width_(width) {}

  void heading(const std::string& label);
  // The swatch is centred in a 28 px box left of the label.
  void entry(const Swatch& swatch, const std::string& label);
  void note(const std::string& label);  // plain text lines, no swatch
  void gap(double pixels) { y_ += pixels; }
  double bottom() const { return y_; }

 private:
  Picture& picture_;
  double x_, y_, width_;
};

}  // namespace avln::pictures
