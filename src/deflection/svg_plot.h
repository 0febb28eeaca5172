#pragma once

// A small linear-axes SVG chart for the deflection report: series of points with error bars,
// joined or not, over labelled axes. The study report's plots are log-log panels of one fixed
// kind; these are linear with free series, so they have their own few lines here.

#include <string>
#include <vector>

namespace rtcal::deflection {

struct PlotSeries {
  std::string label;   // empty: no legend entry
  std::string colour;  // SVG colour
  std::vector<double> x, y;
  std::vector<double> error;  // ± half-length of each error bar in y; empty: none
  bool joined = true;
};

struct PlotFrame {
  std::string title;
  std::string x_label;
  std::string y_label;
  double width = 720.0;
  double height = 400.0;
};

/// The whole SVG document; an empty series list gives an empty frame.
std::string LinePlotSvg(const PlotFrame& frame, const std::vector<PlotSeries>& series);

/// Tick positions covering [low, high] at a 1-2-5 step giving 4 to 20 ticks.
std::vector<double> NiceTicks(double low, double high);

}  // namespace rtcal::deflection
