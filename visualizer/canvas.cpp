#include "visualizer/canvas.h"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/atomic_file.h"
#include "common/input_error.h"

namespace rendezvous {

// The fixed-function GL entry points the canvas draws with, looked up in its context.
struct Canvas::GlApi {
  explicit GlApi(const GlContext& context)
      : BindTexture(context.Lookup<decltype(&glBindTexture)>("glBindTexture")),
        BlendFunc(context.Lookup<decltype(&glBlendFunc)>("glBlendFunc")),
        Clear(context.Lookup<decltype(&glClear)>("glClear")),
        ClearColor(context.Lookup<decltype(&glClearColor)>("glClearColor")),
        Color4ub(context.Lookup<decltype(&glColor4ub)>("glColor4ub")),
        DeleteTextures(context.Lookup<decltype(&glDeleteTextures)>("glDeleteTextures")),
        Disable(context.Lookup<decltype(&glDisable)>("glDisable")),
        DisableClientState(context.Lookup<decltype(&glDisableClientState)>("glDisableClientState")),
        DrawArrays(context.Lookup<decltype(&glDrawArrays)>("glDrawArrays")),
        Enable(context.Lookup<decltype(&glEnable)>("glEnable")),
        EnableClientState(context.Lookup<decltype(&glEnableClientState)>("glEnableClientState")),
        GenTextures(context.Lookup<decltype(&glGenTextures)>("glGenTextures")),
        GetIntegerv(context.Lookup<decltype(&glGetIntegerv)>("glGetIntegerv")),
        LoadIdentity(context.Lookup<decltype(&glLoadIdentity)>("glLoadIdentity")),
        MatrixMode(context.Lookup<decltype(&glMatrixMode)>("glMatrixMode")),
        Ortho(context.Lookup<decltype(&glOrtho)>("glOrtho")),
        PixelStorei(context.Lookup<decltype(&glPixelStorei)>("glPixelStorei")),
        TexCoordPointer(context.Lookup<decltype(&glTexCoordPointer)>("glTexCoordPointer")),
        TexImage2D(context.Lookup<decltype(&glTexImage2D)>("glTexImage2D")),
        TexParameteri(context.Lookup<decltype(&glTexParameteri)>("glTexParameteri")),
        VertexPointer(context.Lookup<decltype(&glVertexPointer)>("glVertexPointer")),
        Viewport(context.Lookup<decltype(&glViewport)>("glViewport")) {}

  const decltype(&glBindTexture) BindTexture;
  const decltype(&glBlendFunc) BlendFunc;
  const decltype(&glClear) Clear;
  const decltype(&glClearColor) ClearColor;
  const decltype(&glColor4ub) Color4ub;
  const decltype(&glDeleteTextures) DeleteTextures;
  const decltype(&glDisable) Disable;
  const decltype(&glDisableClientState) DisableClientState;
  const decltype(&glDrawArrays) DrawArrays;
  const decltype(&glEnable) Enable;
  const decltype(&glEnableClientState) EnableClientState;
  const decltype(&glGenTextures) GenTextures;
  const decltype(&glGetIntegerv) GetIntegerv;
  const decltype(&glLoadIdentity) LoadIdentity;
  const decltype(&glMatrixMode) MatrixMode;
  const decltype(&glOrtho) Ortho;
  const decltype(&glPixelStorei) PixelStorei;
  const decltype(&glTexCoordPointer) TexCoordPointer;
  const decltype(&glTexImage2D) TexImage2D;
  const decltype(&glTexParameteri) TexParameteri;
  const decltype(&glVertexPointer) VertexPointer;
  const decltype(&glViewport) Viewport;
};

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

int TextThickness(double height_px) {
  return std::max(1, static_cast<int>(std::lround(height_px / 13.0)));
}

double FontScale(double height_px) {
  return cv::getFontScaleFromHeight(kFont, static_cast<int>(std::lround(height_px)),
                                    TextThickness(height_px));
}

void Append(std::vector<float>& vertices, const cv::Point2d& point) {
  vertices.push_back(static_cast<float>(point.x));
  vertices.push_back(static_cast<float>(point.y));
}

// Enough sides that a circle of `radius_px` looks round, supersampled too:
// the chords stray less than a quarter of a drawn pixel.
int CircleSides(double radius_px) {
  const double sides = M_PI * std::sqrt(4.0 * radius_px);
  return std::clamp(static_cast<int>(std::ceil(sides)), 8, 128);
}

// A disc as triangles (so that many can share one draw call).
void AppendDisc(std::vector<float>& triangles, const cv::Point2d& centre, double radius_px) {
  const int sides = CircleSides(radius_px);
  for (int side = 0; side < sides; ++side) {
    const double from = 2.0 * M_PI * side / sides, to = 2.0 * M_PI * (side + 1) / sides;
    Append(triangles, centre);
    Append(triangles, centre + radius_px * cv::Point2d(std::cos(from), std::sin(from)));
    Append(triangles, centre + radius_px * cv::Point2d(std::cos(to), std::sin(to)));
  }
}

// A polyline in pixels as triangles: a rectangle per segment, a bevel at each
// inner point (two triangles that cover the wedge on either side, whichever
// is open) and round caps. Bevels look like round joins at line widths.
void AppendPolyline(std::vector<float>& triangles, const std::vector<cv::Point2d>& points,
                    double width_px) {
  std::vector<cv::Point2d> path;
  for (const cv::Point2d& point : points) {
    if (path.empty() || point != path.back()) path.push_back(point);
  }
  if (path.empty()) return;
  const double half_width = 0.5 * width_px;
  AppendDisc(triangles, path.front(), half_width);
  if (path.size() > 1) AppendDisc(triangles, path.back(), half_width);
  cv::Point2d previous_normal;
  for (size_t index = 1; index < path.size(); ++index) {
    const cv::Point2d from = path[index - 1], to = path[index], along = to - from;
    const cv::Point2d normal =
        cv::Point2d(-along.y, along.x) * (half_width / std::hypot(along.x, along.y));
    const cv::Point2d corners[] = {from + normal, from - normal, to + normal, to - normal};
    for (const int corner : {0, 1, 2, 1, 2, 3}) Append(triangles, corners[corner]);
    if (index > 1) {
      for (const double side : {1.0, -1.0}) {
        Append(triangles, from);
        Append(triangles, from + side * previous_normal);
        Append(triangles, from + side * normal);
      }
    }
    previous_normal = normal;
  }
}

}  // namespace

Colour PaletteColour(int index) {
  static const Colour kPalette[] = {{31, 119, 180},  {255, 127, 14},  {44, 160, 44},
                                    {214, 39, 40},   {148, 103, 189}, {140, 86, 75},
                                    {227, 119, 194}, {188, 189, 34},  {23, 190, 207}};
  const int count = static_cast<int>(std::size(kPalette));
  return kPalette[((index % count) + count) % count];
}

View::View(const WorldRect& world, const cv::Rect2d& pixels)
    : scale_x_(pixels.width / (world.max.x() - world.min.x())),
      offset_x_(pixels.x - scale_x_ * world.min.x()),
      scale_y_(-pixels.height / (world.max.y() - world.min.y())),
      offset_y_(pixels.y - scale_y_ * world.max.y()) {}

Canvas::Canvas(RenderBackend backend, const cv::Size& size, const Colour& background,
               bool supersample)
    : context_(backend, size.width, size.height, supersample),
      gl_(std::make_unique<const GlApi>(context_)) {
  gl_->Viewport(0, 0, context_.framebuffer_width(), context_.framebuffer_height());
  gl_->MatrixMode(GL_PROJECTION);
  gl_->LoadIdentity();
  // Output pixels, y down: supersampling is invisible to everything above.
  gl_->Ortho(0.0, size.width, size.height, 0.0, -1.0, 1.0);
  gl_->MatrixMode(GL_MODELVIEW);
  gl_->LoadIdentity();
  gl_->Disable(GL_DEPTH_TEST);
  gl_->Disable(GL_DITHER);
  gl_->BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl_->EnableClientState(GL_VERTEX_ARRAY);
  gl_->ClearColor(background.r / 255.0f, background.g / 255.0f, background.b / 255.0f, 1.0f);
  gl_->Clear(GL_COLOR_BUFFER_BIT);
}

Canvas::~Canvas() = default;

void Canvas::Draw(unsigned mode, const std::vector<float>& vertices, const Colour& colour) {
  if (vertices.empty()) return;
  context_.MakeCurrent();
  // Blending only where it shows: it makes llvmpipe read every covered pixel.
  if (colour.a < 255) gl_->Enable(GL_BLEND);
  gl_->Color4ub(colour.r, colour.g, colour.b, colour.a);
  gl_->VertexPointer(2, GL_FLOAT, 0, vertices.data());
  gl_->DrawArrays(mode, 0, static_cast<GLsizei>(vertices.size() / 2));
  gl_->Disable(GL_BLEND);
}

void Canvas::DrawImage(const cv::Mat& image, const WorldRect& where) {
  CV_Assert(image.type() == CV_8UC1 || image.type() == CV_8UC3);
  const bool grey = image.type() == CV_8UC1;
  context_.MakeCurrent();
  GLint max_size = 0;
  gl_->GetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (image.cols > max_size || image.rows > max_size) {
    throw InputError("image of " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                     " pixels exceeds the GL texture limit of " + std::to_string(max_size));
  }
  const cv::Mat texels = image.isContinuous() ? image : image.clone();
  GLuint texture = 0;
  gl_->GenTextures(1, &texture);
  gl_->BindTexture(GL_TEXTURE_2D, texture);
  gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl_->PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl_->TexImage2D(GL_TEXTURE_2D, 0, grey ? GL_LUMINANCE8 : GL_RGB8, texels.cols, texels.rows, 0,
                  grey ? GL_LUMINANCE : GL_BGR, GL_UNSIGNED_BYTE, texels.data);
  // Texture row 0 (t = 0) at the top of the rectangle as drawn.
  const cv::Point2d a = view_.PixelOf(where.min), b = view_.PixelOf(where.max);
  const double left = std::min(a.x, b.x), right = std::max(a.x, b.x);
  const double top = std::min(a.y, b.y), bottom = std::max(a.y, b.y);
  const float corners[] = {static_cast<float>(left),  static_cast<float>(top),
                           static_cast<float>(right), static_cast<float>(top),
                           static_cast<float>(left),  static_cast<float>(bottom),
                           static_cast<float>(right), static_cast<float>(bottom)};
  const float texture_corners[] = {0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 1.0f, 1.0f, 1.0f};
  gl_->Enable(GL_TEXTURE_2D);
  gl_->EnableClientState(GL_TEXTURE_COORD_ARRAY);
  gl_->Color4ub(255, 255, 255, 255);  // The default GL_MODULATE then shows the texels as they are.
  gl_->VertexPointer(2, GL_FLOAT, 0, corners);
  gl_->TexCoordPointer(2, GL_FLOAT, 0, texture_corners);
  gl_->DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  gl_->DisableClientState(GL_TEXTURE_COORD_ARRAY);
  gl_->Disable(GL_TEXTURE_2D);
  gl_->DeleteTextures(1, &texture);
}

void Canvas::FillRect(const WorldRect& rect, const Colour& colour) {
  FillTriangleStrip(
      {rect.min, {rect.max.x(), rect.min.y()}, {rect.min.x(), rect.max.y()}, rect.max}, colour);
}

void Canvas::FillTriangleStrip(const std::vector<Point2>& points, const Colour& colour) {
  std::vector<float> vertices;
  for (const Point2& point : points) Append(vertices, view_.PixelOf(point));
  Draw(GL_TRIANGLE_STRIP, vertices, colour);
}

void Canvas::DrawPolyline(const std::vector<Point2>& points, double width_px,
                          const Colour& colour) {
  std::vector<cv::Point2d> pixels;
  for (const Point2& point : points) pixels.push_back(view_.PixelOf(point));
  std::vector<float> triangles;
  AppendPolyline(triangles, pixels, width_px);
  Draw(GL_TRIANGLES, triangles, colour);
}

void Canvas::FillCircle(const Point2& centre, double radius_px, const Colour& colour) {
  std::vector<float> triangles;
  AppendDisc(triangles, view_.PixelOf(centre), radius_px);
  Draw(GL_TRIANGLES, triangles, colour);
}

void Canvas::StrokeCircle(const Point2& centre, double radius_px, double width_px,
                          const Colour& colour) {
  const cv::Point2d middle = view_.PixelOf(centre);
  const double inner = std::max(0.0, radius_px - 0.5 * width_px),
               outer = radius_px + 0.5 * width_px;
  const int sides = CircleSides(outer);
  std::vector<float> strip;
  for (int side = 0; side <= sides; ++side) {
    const double angle = 2.0 * M_PI * side / sides;
    const cv::Point2d direction(std::cos(angle), std::sin(angle));
    Append(strip, middle + inner * direction);
    Append(strip, middle + outer * direction);
  }
  Draw(GL_TRIANGLE_STRIP, strip, colour);
}

void Canvas::DrawCross(const Point2& centre, double half_size_px, double width_px,
                       const Colour& colour) {
  const cv::Point2d middle = view_.PixelOf(centre);
  const double arm = half_size_px - 0.5 * width_px;  // The round caps add half the width.
  std::vector<float> triangles;
  AppendPolyline(triangles, {middle + cv::Point2d(-arm, -arm), middle + cv::Point2d(arm, arm)},
                 width_px);
  AppendPolyline(triangles, {middle + cv::Point2d(-arm, arm), middle + cv::Point2d(arm, -arm)},
                 width_px);
  Draw(GL_TRIANGLES, triangles, colour);
}

void Canvas::DrawText(const Point2& anchor, const std::string& text, double height_px,
                      const Colour& colour, TextAlign align) {
  const cv::Point2d pixel = view_.PixelOf(anchor);
  texts_.push_back({pixel, text, height_px, colour, align});
}

double Canvas::TextWidth(const std::string& text, double height_px) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, FontScale(height_px), TextThickness(height_px), &baseline)
      .width;
}

cv::Mat Canvas::Finish() const {
  cv::Mat image = context_.ReadPixels();
  for (const Text& text : texts_) {
    const double scale = FontScale(text.height_px);
    const int thickness = TextThickness(text.height_px);
    int baseline = 0;
    const cv::Size extent = cv::getTextSize(text.text, kFont, scale, thickness, &baseline);
    const double shift = text.align == TextAlign::kLeft     ? 0.0
                         : text.align == TextAlign::kCenter ? 0.5 * extent.width
                                                            : extent.width;
    // putText's origin is the baseline's left end; the capitals span `extent.height` above it.
    const cv::Point origin(static_cast<int>(std::lround(text.anchor.x - shift)),
                           static_cast<int>(std::lround(text.anchor.y + 0.5 * extent.height)));
    cv::putText(image, text.text, origin, kFont, scale,
                cv::Scalar(text.colour.b, text.colour.g, text.colour.r), thickness, cv::LINE_AA);
  }
  return image;
}

void WritePngAtomically(const cv::Mat& image, const std::string& png_path) {
  WriteAtomically(png_path, [&image](const std::string& temporary) {
    try {
      return cv::imwrite(temporary, image, {cv::IMWRITE_PNG_COMPRESSION, 3});
    } catch (const cv::Exception&) {
      return false;  // E.g. no encoder for the extension.
    }
  });
}

}  // namespace rendezvous
