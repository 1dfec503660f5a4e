// Campaign plots like Fig. 4 of the paper: per series (e.g. a method) a line
// with markers through the means over a translucent band of mean +- one
// standard deviation, on axes with round ticks, labels and a legend.
// Rendered with OpenGL. Points whose x or mean is not finite are left out, and
// so is the band where the deviation is not finite.
#pragma once

#include <cmath>

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "visualizer/canvas.h"
#include "visualizer/gl_context.h"

namespace rendezvous {

struct PlotPoint {
  double x = 0.0;
  double mean = 0.0;
  double stddev = 0.0;
};

struct PlotSeries {
  std::string label;
  std::vector<PlotPoint> points;  // Any order; drawn by increasing x.
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  bool whole_x = false;  // x counts things (robots): ticks only at whole numbers.
  // No value lies below this (times: 0), so neither the band nor the y axis
  // goes below it, whatever the deviation.
  double y_min = -INFINITY;
};

struct LinePlotOptions {
  RenderBackend backend = RenderBackend::kAuto;
  int width_px = 1000;  // 320-4096.
  int height_px = 640;  // 240-4096.
};

// Round values in [lo, hi]: the multiples of 1, 2 or 5 times a power of ten
// spaced so that about `target_count` fit. {lo} when lo == hi; none when lo >
// hi or either is not finite.
std::vector<double> NiceTicks(double lo, double hi, int target_count);

// A rendered plot and where its data lie in it.
struct PlotImage {
  cv::Mat image;  // 8-bit BGR.
  View axes;      // Data (x, y) to image pixels.
  std::vector<double> x_ticks, y_ticks;
};

// Throws InputError for a size out of range or an unavailable backend.
PlotImage RenderLinePlot(const LinePlot& plot, const LinePlotOptions& options);

// The PNG, written atomically; throws InputError when it cannot be.
void WriteLinePlot(const LinePlot& plot, const LinePlotOptions& options,
                   const std::string& png_path);

}  // namespace rendezvous
