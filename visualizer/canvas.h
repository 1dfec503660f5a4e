// A small 2-D drawing API over an offscreen GL context, for figures. Positions
// are world coordinates (metres, or a plot's units) that a View maps to
// pixels; sizes (line widths, radii) are output pixels, so symbols look the
// same at any zoom. By default the canvas supersamples (see GlContext) to
// antialias. Text is drawn onto the read-back image with OpenCV (GL has no fonts).
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "visualizer/gl_context.h"

namespace rendezvous {

// 8-bit colour with opacity (a = 255: opaque).
struct Colour {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  std::uint8_t a = 255;
};

// Distinct colours for robots and plot series, cycling (Tableau 10 without its grey).
Colour PaletteColour(int index);

// An axis-aligned rectangle in world units.
struct WorldRect {
  Point2 min = Point2::Zero();
  Point2 max = Point2::Zero();
};

// An axis-aligned map from world coordinates to image pixels: x right, y
// down, pixel (i, j) covering [i, i + 1) x [j, j + 1). The axes may scale differently.
class View {
 public:
  View() = default;  // World units are pixels, y down.
  // Maps `world` onto `pixels` with world y up: world.max.y() lands on the top edge.
  View(const WorldRect& world, const cv::Rect2d& pixels);

  cv::Point2d PixelOf(const Point2& world) const {
    return {scale_x_ * world.x() + offset_x_, scale_y_ * world.y() + offset_y_};
  }

 private:
  double scale_x_ = 1.0;
  double offset_x_ = 0.0;
  double scale_y_ = 1.0;
  double offset_y_ = 0.0;
};

enum class TextAlign { kLeft, kCenter, kRight };

// Owns its GL context; neither copyable nor movable. Shapes are drawn in call
// order, later over earlier, blended by their opacity; text goes over all.
class Canvas {
 public:
  // An image of `size` filled with `background` (its opacity is ignored).
  // Throws InputError when the backend is unavailable or cannot render that large.
  Canvas(RenderBackend backend, const cv::Size& size, const Colour& background,
         bool supersample = true);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  RenderBackend backend() const { return context_.backend(); }
  cv::Size size() const { return {context_.width(), context_.height()}; }
  // Maps the positions of what is drawn next (initially the identity).
  void SetView(const View& view) { view_ = view; }

  // `image` (8-bit grey or BGR, row 0 at the top) stretched over `where`, each
  // of its pixels a sharp rectangle. Throws InputError beyond the GL texture size limit.
  void DrawImage(const cv::Mat& image, const WorldRect& where);
  void FillRect(const WorldRect& rect, const Colour& colour);
  // Triangles (0, 1, 2), (1, 2, 3), ...: e.g. a band between two curves, points
  // alternating between them.
  void FillTriangleStrip(const std::vector<Point2>& points, const Colour& colour);
  // Round caps, bevelled joins; one point draws a dot. Translucent colours
  // darken where the line overlaps itself.
  void DrawPolyline(const std::vector<Point2>& points, double width_px, const Colour& colour);
  void FillCircle(const Point2& centre, double radius_px, const Colour& colour);
  // A ring `width_px` wide whose middle is `radius_px` from the centre.
  void StrokeCircle(const Point2& centre, double radius_px, double width_px, const Colour& colour);
  // An X whose arms reach `half_size_px` along each axis from the centre.
  void DrawCross(const Point2& centre, double half_size_px, double width_px, const Colour& colour);
  // Text with capitals `height_px` tall (descenders reach 0.45 of that below)
  // whose capitals' vertical middle is at `anchor`, which is its left end,
  // middle or right end per `align`. Drawn by Finish, over all shapes.
  void DrawText(const Point2& anchor, const std::string& text, double height_px,
                const Colour& colour, TextAlign align = TextAlign::kLeft);
  // How wide DrawText draws `text`, in pixels.
  static double TextWidth(const std::string& text, double height_px);

  // The picture so far, text on top; 8-bit BGR.
  cv::Mat Finish() const;

 private:
  struct GlApi;
  struct Text {
    cv::Point2d anchor;  // Pixels.
    std::string text;
    double height_px;
    Colour colour;
    TextAlign align;
  };

  // Draws `vertices` (x, y pairs in output pixels) as GL primitives `mode`.
  void Draw(unsigned mode, const std::vector<float>& vertices, const Colour& colour);

  GlContext context_;
  const std::unique_ptr<const GlApi> gl_;
  View view_;
  std::vector<Text> texts_;
};

// Writes `image` as a PNG, atomically; throws InputError when it cannot.
void WritePngAtomically(const cv::Mat& image, const std::string& png_path);

}  // namespace rendezvous
