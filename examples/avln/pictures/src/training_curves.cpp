// Training curves (training_curves.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <avln/graph/error.hpp>
#include <avln/pictures/legend.hpp>
#include <avln/pictures/training_curves.hpp>
#include <cmath>
#include <functional>
#include <limits>

namespace avln::pictures {
namespace {

constexpr Color kInk{40, 40, 40};
constexpr Color kGrid{228, 228, 228};
constexpr Color kRunColors[] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44},   {148, 103, 189},
                                {255, 127, 14}, {140, 86, 75}, {227, 119, 194}, {23, 190, 207}};
const std::vector<double> kDashes[] = {{}, {8, 4}, {2, 3}, {10, 3, 2, 3}};

Color run_color(std::size_t i) { return kRunColors[i % std::size(kRunColors)]; }
const std::vector<double>& dash(std::size_t i) { return kDashes[i % std::size(kDashes)]; }

std::string tick_label(double v, double step) {
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  return fmt::format("{:.{}f}", v, decimals);
}

// One series: (iteration, value) pairs.
using Series = std::vector<std::pair<double, double>>;

struct Panel {
  PanelRect rect;
  double x_first, x_last;
  Ticks y;

  Point at(double x, double v) const {
    const double fx = x_last > x_first ? (x - x_first) / (x_last - x_first) : 0.5;
    return {rect.left + fx * rect.width, rect.top + rect.height - (v - y.lo) / (y.hi - y.lo) * rect.height};
  }
};

void draw_axes(Picture& picture, const Panel& panel, const std::string& title, const std::string& y_label) {
  const auto& r = panel.rect;
  auto& frame =
      picture.add(rect({r.left, r.top}, r.width, r.height, Color{252, 252, 252}, Stroke{{190, 190, 190}, 1}));
  frame.cls = "panel";
  frame.data = {{"lo", fmt::format("{:g}", panel.y.lo)}, {"hi", fmt::format("{:g}", panel.y.hi)}};
  for (double v = panel.y.lo; v <= panel.y.hi + panel.y.step * 1e-6; v += panel.y.step) {
    const auto p = panel.at(panel.x_first, v);
    picture.add(line({r.left, p.y}, {r.left + r.width, p.y}, Stroke{kGrid, 1}));
    picture.add(text({r.left - 6, p.y + 4}, tick_label(v, panel.y.step), 11, kInk, Anchor::end));
  }
  const auto xt = nice_ticks(panel.x_first, panel.x_last);
  for (double v = xt.lo; v <= xt.hi + xt.step * 1e-6; v += xt.step) {
    if (v < panel.x_first - 1e-9 || v > panel.x_last + 1e-9) continue;
    const auto p = panel.at(v, panel.y.lo);
    picture.add(line({p.x, r.top + r.height}, {p.x, r.top + r.height + 4}, Stroke{kInk, 1}));
    picture.add(text({p.x, r.top + r.height + 16}, tick_label(v, xt.step), 11, kInk, Anchor::middle));
  }
  picture.add(text({r.left, r.top - 8}, title, 13, kInk, Anchor::start, true));
  picture.add(text({r.left + r.width, r.top + r.height + 30}, "iteration", 11, kInk, Anchor::end));
  picture.add(text({r.left - 6, r.top - 8}, y_label, 11, kInk, Anchor::end));
}

void draw_series(Picture& picture, const Panel& panel, const Series& series, Stroke stroke,
                 const std::string& run, const std::string& name, bool markers) {
  std::vector<Point> points;
  for (const auto& [x, v] : series) points.push_back(panel.at(x, v));
  if (markers)
    for (const auto& p : points) picture.add(circle(p, 2.5, stroke.color));
  auto& s = picture.add(polyline(points, std::move(stroke)));
  s.cls = "curve";
  s.data = {{"run", run}, {"series", name}};
}

}  // namespace

Ticks nice_ticks(double min, double max) {
  if (!(max > min)) {
    min -= 0.5;
    max += 0.5;
  }
  const double raw = (max - min) / 5;
  const double magnitude = std::pow(10, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  return {std::floor(min / step + 1e-9) * step, std::ceil(max / step - 1e-9) * step, step};
}

Picture training_curves(std::span<const TrainingLog> logs) {
  if (logs.empty()) throw avln::Error("", "LOG", "no training log given");
  Picture picture{.width = kCurveCanvasWidth, .height = kCurveCanvasHeight};
  std::string names;
  for (const auto& log : logs) names += (names.empty() ? "" : ", ") + log.name;
  picture.title = "training curves: " + names;

  // Series and ranges.
  double x_first = std::numeric_limits<double>::infinity(), x_last = -x_first;
  double loss_lo = x_first, loss_hi = -x_first, sr_hi = 0, spl_hi = 0;
  std::vector<std::string> sets;
  for (const auto& log : logs) {
    for (const auto& e : log.entries) {
      x_first = std::min(x_first, static_cast<double>(e.iteration));
      x_last = std::max(x_last, static_cast<double>(e.iteration));
      loss_lo = std::min(loss_lo, e.loss);
      loss_hi = std::max(loss_hi, e.loss);
      for (const auto& [name, v] : e.val) {
        sr_hi = std::max(sr_hi, 100 * v.success_rate);
        spl_hi = std::max(spl_hi, 100 * v.spl);
      }
    }
    for (const auto& s : log.validation_sets())
      if (std::find(sets.begin(), sets.end(), s) == sets.end()) sets.push_back(s);
  }
  const Panel loss{kCurvePanels[0], x_first, x_last, nice_ticks(loss_lo, loss_hi)};
  const Panel sr{kCurvePanels[1], x_first, x_last, nice_ticks(0, std::max(sr_hi, 1.0))};
  const Panel spl{kCurvePanels[2], x_first, x_last, nice_ticks(0, std::max(spl_hi, 1.0))};
  picture.add(text({kCurvePanels[0].left, 24}, "Training curves: " + names, 15, kInk, Anchor::start, true));
  draw_axes(picture, loss, "loss", "");
  draw_axes(picture, sr, "validation success rate (SR)", "%");
  draw_axes(picture, spl, "validation SPL", "%");
  if (sets.empty()) {
    for (const auto* p : {&sr, &spl})
      picture.add(text({p->rect.left + p->rect.width / 2, p->rect.top + p->rect.height / 2},
                       "no validation entries in the log(s)", 13, {150, 150, 150}, Anchor::middle));
  }

  for (std::size_t r = 0; r < logs.size(); ++r) {
    const auto& log = logs[r];
    Series series;
    for (const auto& e : log.entries) series.emplace_back(static_cast<double>(e.iteration), e.loss);
    draw_series(picture, loss, series, Stroke{run_color(r), 1.5}, log.name, "loss", false);
    for (std::size_t k = 0; k < sets.size(); ++k) {
      Series sr_series, spl_series;
      for (const auto& e : log.entries) {
        const auto it = e.val.find(sets[k]);
        if (it == e.val.end()) continue;
        sr_series.emplace_back(static_cast<double>(e.iteration), 100 * it->second.success_rate);
        spl_series.emplace_back(static_cast<double>(e.iteration), 100 * it->second.spl);
      }
      if (sr_series.empty()) continue;
      draw_series(picture, sr, sr_series, Stroke{run_color(r), 2, dash(k)}, log.name, "sr:" + sets[k], true);
      draw_series(picture, spl, spl_series, Stroke{run_color(r), 2, dash(k)}, log.name, "spl:" + sets[k],
                  true);
    }
  }

  Legend legend(picture, {kCurvePanels[0].left + kCurvePanels[0].width + 30, kCurvePanels[0].top}, 220);
  legend.heading("Runs");
  for (std::size_t r = 0; r < logs.size(); ++r)
    legend.entry(
        [c = run_color(r)](Picture& p, Point at) {
          p.add(line({at.x - 12, at.y}, {at.x + 12, at.y}, Stroke{c, 3}));
        },
        logs[r].name);
  if (!sets.empty()) {
    legend.gap(10);
    legend.heading("Validation sets");
    for (std::size_t k = 0; k < sets.size(); ++k)
      legend.entry(
          [k](Picture& p, Point at) {
            p.add(line({at.x - 12, at.y}, {at.x + 12, at.y}, Stroke{kInk, 2, dash(k)}));
          },
          sets[k]);
  }
  return picture;
}

}  // namespace avln::pictures
