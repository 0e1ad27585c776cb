// Training curves of one or more runs (`avln plot`): three panels over iterations, the loss, the
// validation success rate and the validation SPL; one colour per run, one dash pattern per validation
// set, legend names = the run folder names.
// Usage: auto picture = avln::pictures::training_curves({read_training_log("RUN/log.jsonl")});
//
// Each panel's transform (tests recompute it): the x range is [first, last] iteration over all logs;
// the y range is the nice-tick range (steps of 1, 2 or 5 x 10^k, about 5 ticks) around the values
// (from 0 for SR and SPL, which are drawn in percent). px = left + (it - first) / (last - first) * width,
// py = top + height - (y - lo) / (hi - lo) * height, the panel rectangles being kCurvePanels.
// SVG classes: curve (data-run, data-series = "loss", "sr:<set>" or "spl:<set>"), panel (data-lo, data-hi).
#pragma once

#include <array>
#include <avln/pictures/picture.hpp>
#include <avln/pictures/training_log.hpp>
#include <span>

namespace avln::pictures {

struct PanelRect {
  double left, top, width, height;
};
inline constexpr double kCurveCanvasWidth = 1000, kCurveCanvasHeight = 830;
inline constexpr std::array<PanelRect, 3> kCurvePanels{
    {{80, 60, 660, 200}, {80, 320, 660, 200}, {80, 580, 660, 200}}};

// Throws avln::Error when `logs` is empty.
Picture training_curves(std::span<const TrainingLog> logs);

// Nice axis ticks: lo, hi and the step, with lo <= min and hi >= max (min == max gets a unit range).
struct Ticks {
  double lo, hi, step;
};
Ticks nice_ticks(double min, double max);

}  // namespace avln::pictures
