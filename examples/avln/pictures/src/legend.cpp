// The legend column (legend.hpp).
#include <avln/pictures/legend.hpp>
#include <avln/pictures/text_wrap.hpp>

namespace avln::pictures {
namespace {
constexpr double kFont = 12, kLine = 15, kSwatch = 28;
constexpr Color kInk{40, 40, 40};
}  // namespace

void Legend::heading(const std::string& label) {
  picture_.add(text({x_, y_ + kFont}, label, kFont + 1, kInk, Anchor::start, true));
  y_ += kLine + 6;
}

void Legend::entry(const Swatch& swatch, const std::string& label) {
  const auto lines = wrap_words(label, static_cast<std::size_t>((width_ - kSwatch - 6) / (0.55 * kFont)), 3);
  const double block = std::max<double>(kLine, kLine * static_cast<double>(lines.size()));
  swatch(picture_, {x_ + kSwatch / 2, y_ + kLine / 2});
  for (std::size_t i = 0; i < lines.size(); ++i)
    picture_.add(
        text({x_ + kSwatch + 6, y_ + kFont - 1 + kLine * static_cast<double>(i)}, lines[i], kFont, kInk));
  y_ += block + 6;
}

void Legend::note(const std::string& label) {
  for (const auto& line : wrap_words(label, static_cast<std::size_t>(width_ / (0.55 * kFont)), 4)) {
    picture_.add(text({x_, y_ + kFont - 1}, line, kFont, kInk));
    y_ += kLine;
  }
  y_ += 4;
}

}  // namespace avln::pictures
