#pragma once
// The figures of `cmasim verify`, drawn with the renderer's 2D charts (render/chart.hpp): path
// length and deviation per obstacle count (like the paper's Fig. 10), and fields with every
// planner's path. Every planner has its own colour, dash and marker in every figure.
#include <string>
#include <string_view>
#include <vector>

#include "cmasim/planner/verify/methods.hpp"
#include "cmasim/planner/verify/statistics.hpp"
#include "cmasim/render/chart.hpp"
#include "cmasim/render/image.hpp"

namespace cmasim::cli {

// Colour, dash (the optimizations-off variants) and marker of a planner.
render::LineStyle method_style(planner::verify::Method m);

// One series of a chart over obstacle counts: mean with min..max bars at each count x.
struct CountSeries {
  std::string name;
  render::LineStyle style;
  std::vector<double> x, mean, lo, hi;
};
struct CountChart {
  std::string title, y_label;
  std::vector<CountSeries> series;
};
// Two such charts side by side (like the paper's Figs. 10 and 11) and a legend at the right.
render::RgbaImage counts_figure(std::string_view title, const CountChart& left,
                                const CountChart& right,
                                const std::vector<render::LegendEntry>& legend,
                                const std::string& legend_title);

// Path length vs obstacle count per planner (left) and deviation from A* in % (right), mean
// with min..max bars, and a shared legend (counts_figure).
render::RgbaImage verify_figure(const std::vector<planner::verify::Summary>& summaries,
                                std::string_view title);

// One field: the obstacles, grown by the clearance, and the paths of `methods`, in the view box
// [view_lo, view_hi] (field cm; empty: the whole field).
struct FieldPanel {
  const planner::verify::InstanceResult* result = nullptr;
  std::string title;
  planner::verify::Vec2 view_lo = planner::verify::Vec2::Zero();
  planner::verify::Vec2 view_hi = planner::verify::Vec2::Zero();
};

// The panels stacked top to bottom, each with axes in cm and a legend of the path lengths.
render::RgbaImage field_figure(const std::vector<FieldPanel>& panels,
                               const planner::verify::ProtocolOptions& options,
                               const std::vector<planner::verify::Method>& methods,
                               int width = 1000);

}  // namespace cmasim::cli
