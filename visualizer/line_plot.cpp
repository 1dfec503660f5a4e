#include "visualizer/line_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>

#include "common/input_error.h"

namespace rendezvous {
namespace {

constexpr Colour kBackground{255, 255, 255};
constexpr Colour kInk{40, 40, 40};
constexpr Colour kGrid{225, 225, 225};
constexpr std::uint8_t kBandOpacity = 56;

// 1, 2 or 5 times a power of ten, nearest to `span` / `target_count`.
double NiceStep(double span, int target_count) {
  const double raw = span / std::max(1, target_count);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / power;
  return power * (fraction < 1.5 ? 1.0 : fraction < 3.0 ? 2.0 : fraction < 7.0 ? 5.0 : 10.0);
}

std::vector<double> MultiplesIn(double lo, double hi, double step) {
  constexpr double kSlack = 1e-9;  // Of a step: lo and hi themselves count despite rounding.
  std::vector<double> ticks;
  const long long first = std::llround(std::ceil(lo / step - kSlack));
  const long long last = std::llround(std::floor(hi / step + kSlack));
  for (long long k = first; k <= last; ++k) ticks.push_back(k * step);  // Exact zero, no "-0".
  return ticks;
}

// An axis: the data range widened to multiples of a round step.
struct Axis {
  // `whole` keeps the step at 1 or more (counts: no tick at 2.5 robots).
  Axis(double data_lo, double data_hi, int target_count, bool whole = false) {
    if (!(data_lo <= data_hi)) {  // No data.
      data_lo = 0.0;
      data_hi = 1.0;
    }
    if (data_lo == data_hi) {
      const double pad = data_lo == 0.0 ? 1.0 : 0.1 * std::abs(data_lo);
      data_lo -= pad;
      data_hi += pad;
    }
    step = NiceStep(data_hi - data_lo, target_count);
    if (whole) step = std::max(step, 1.0);
    lo = std::floor(data_lo / step + 1e-9) * step;  // Slack as in MultiplesIn.
    hi = std::ceil(data_hi / step - 1e-9) * step;
    ticks = MultiplesIn(lo, hi, step);
  }
  std::string Label(double value) const {
    const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    char text[32];
    std::snprintf(text, sizeof(text), "%.*f", decimals, value);
    return text;
  }

  double lo = 0.0;
  double hi = 1.0;
  double step = 1.0;
  std::vector<double> ticks;
};

bool Drawable(const PlotPoint& point) {
  return std::isfinite(point.x) && std::isfinite(point.mean);
}

// The drawable points of `series`, by increasing x.
std::vector<PlotPoint> SortedPoints(const PlotSeries& series) {
  std::vector<PlotPoint> points;
  std::copy_if(series.points.begin(), series.points.end(), std::back_inserter(points), Drawable);
  std::stable_sort(points.begin(), points.end(),
                   [](const PlotPoint& a, const PlotPoint& b) { return a.x < b.x; });
  return points;
}

std::string SeriesLabel(const LinePlot& plot, size_t index) {
  return plot.series[index].label.empty() ? "series " + std::to_string(index)
                                          : plot.series[index].label;
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) return {};
  if (lo == hi) return {lo};
  return MultiplesIn(lo, hi, NiceStep(hi - lo, target_count));
}

PlotImage RenderLinePlot(const LinePlot& plot, const LinePlotOptions& options) {
  if (options.width_px < 320 || options.width_px > 4096 || options.height_px < 240 ||
      options.height_px > 4096) {
    throw InputError("plot size " + std::to_string(options.width_px) + "x" +
                     std::to_string(options.height_px) + " px: expected 320-4096 x 240-4096");
  }
  const double unit = options.width_px / 1000.0;
  const auto scaled = [unit](double pixels_at_1000, double at_least) {
    return std::max(at_least, pixels_at_1000 * unit);
  };
  const double margin = scaled(20.0, 8.0), gap = scaled(10.0, 4.0);
  // Text heights are of capitals; a line of text takes 1.6 of that (descenders).
  const double title_height = scaled(22.0, 10.0), label_height = scaled(17.0, 8.0);
  const double tick_height = scaled(14.0, 7.0), tick_length = scaled(6.0, 3.0);
  const double line_width = scaled(2.5, 1.5), marker_radius = scaled(5.0, 2.5);
  const double legend_symbol_width = scaled(36.0, 16.0);

  std::vector<std::vector<PlotPoint>> points;
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const PlotSeries& series : plot.series) {
    points.push_back(SortedPoints(series));
    for (const PlotPoint& point : points.back()) {
      const double spread = std::isfinite(point.stddev) ? std::abs(point.stddev) : 0.0;
      x_lo = std::min(x_lo, point.x);
      x_hi = std::max(x_hi, point.x);
      y_lo = std::min(y_lo, std::max(plot.y_min, point.mean - spread));
      y_hi = std::max(y_hi, point.mean + spread);
    }
  }

  // Layout: title on top, the y label above the axis, tick labels and the x
  // label below, the legend right of the plot area.
  double legend_width = 0.0;
  for (size_t index = 0; index < plot.series.size(); ++index) {
    legend_width =
        std::max(legend_width, legend_symbol_width + gap +
                                   Canvas::TextWidth(SeriesLabel(plot, index), label_height));
  }
  const double top = margin + 1.6 * title_height + gap + 1.6 * label_height + gap;
  const double bottom =
      options.height_px - margin - 1.6 * label_height - gap - 1.6 * tick_height - tick_length;
  const Axis y_axis(y_lo, y_hi, std::max(2, static_cast<int>((bottom - top) / scaled(80.0, 40.0))));
  double tick_label_width = 0.0;
  for (const double tick : y_axis.ticks) {
    tick_label_width =
        std::max(tick_label_width, Canvas::TextWidth(y_axis.Label(tick), tick_height));
  }
  const double left = margin + tick_label_width + tick_length + gap;
  const double right =
      options.width_px - margin - (legend_width > 0.0 ? legend_width + 2.0 * gap : 0.0);
  if (right - left < 40.0 || bottom - top < 40.0) {
    throw InputError("plot size " + std::to_string(options.width_px) + "x" +
                     std::to_string(options.height_px) + " px leaves no room for the axes");
  }
  const Axis x_axis(x_lo, x_hi, std::max(2, static_cast<int>((right - left) / scaled(110.0, 60.0))),
                    plot.whole_x);
  const View axes(WorldRect{{x_axis.lo, y_axis.lo}, {x_axis.hi, y_axis.hi}},
                  cv::Rect2d(left, top, right - left, bottom - top));

  Canvas canvas(options.backend, {options.width_px, options.height_px}, kBackground);
  canvas.SetView(axes);
  for (const double tick : x_axis.ticks) {
    canvas.DrawPolyline({{tick, y_axis.lo}, {tick, y_axis.hi}}, 1.0, kGrid);
  }
  for (const double tick : y_axis.ticks) {
    canvas.DrawPolyline({{x_axis.lo, tick}, {x_axis.hi, tick}}, 1.0, kGrid);
  }
  for (size_t index = 0; index < points.size(); ++index) {
    Colour band = PaletteColour(static_cast<int>(index));
    band.a = kBandOpacity;
    std::vector<Point2> strip;  // Lower and upper edge, alternating.
    for (const PlotPoint& point : points[index]) {
      if (!std::isfinite(point.stddev)) {
        canvas.FillTriangleStrip(strip, band);
        strip.clear();
        continue;
      }
      strip.emplace_back(point.x, std::max(plot.y_min, point.mean - std::abs(point.stddev)));
      strip.emplace_back(point.x, point.mean + std::abs(point.stddev));
    }
    canvas.FillTriangleStrip(strip, band);
  }
  for (size_t index = 0; index < points.size(); ++index) {
    const Colour colour = PaletteColour(static_cast<int>(index));
    std::vector<Point2> means;
    for (const PlotPoint& point : points[index]) means.emplace_back(point.x, point.mean);
    if (means.size() > 1) canvas.DrawPolyline(means, line_width, colour);
    for (const Point2& mean : means) canvas.FillCircle(mean, marker_radius, colour);
  }

  canvas.SetView(View());
  canvas.DrawPolyline({{left, top}, {left, bottom}, {right, bottom}}, 1.5, kInk);
  for (const double tick : x_axis.ticks) {
    const double x = axes.PixelOf({tick, y_axis.lo}).x;
    canvas.DrawPolyline({{x, bottom}, {x, bottom + tick_length}}, 1.5, kInk);
    canvas.DrawText({x, bottom + tick_length + 0.5 * gap + 0.5 * tick_height}, x_axis.Label(tick),
                    tick_height, kInk, TextAlign::kCenter);
  }
  for (const double tick : y_axis.ticks) {
    const double y = axes.PixelOf({x_axis.lo, tick}).y;
    canvas.DrawPolyline({{left - tick_length, y}, {left, y}}, 1.5, kInk);
    canvas.DrawText({left - tick_length - gap, y}, y_axis.Label(tick), tick_height, kInk,
                    TextAlign::kRight);
  }
  canvas.DrawText({0.5 * (left + right), margin + 0.5 * title_height}, plot.title, title_height,
                  kInk, TextAlign::kCenter);
  canvas.DrawText({left, top - gap - label_height}, plot.y_label, label_height, kInk);
  canvas.DrawText({0.5 * (left + right), options.height_px - margin - 1.1 * label_height},
                  plot.x_label, label_height, kInk, TextAlign::kCenter);
  for (size_t index = 0; index < plot.series.size(); ++index) {
    const Colour colour = PaletteColour(static_cast<int>(index));
    const Point2 start(right + 2.0 * gap, top + (index + 0.5) * 1.8 * label_height);
    canvas.DrawPolyline({start, start + Point2(legend_symbol_width, 0.0)}, line_width, colour);
    canvas.FillCircle(start + Point2(0.5 * legend_symbol_width, 0.0), marker_radius, colour);
    canvas.DrawText(start + Point2(legend_symbol_width + gap, 0.0), SeriesLabel(plot, index),
                    label_height, kInk);
  }
  return {canvas.Finish(), axes, x_axis.ticks, y_axis.ticks};
}

void WriteLinePlot(const LinePlot& plot, const LinePlotOptions& options,
                   const std::string& png_path) {
  WritePngAtomically(RenderLinePlot(plot, options).image, png_path);
}

}  // namespace rendezvous
