// An offscreen OpenGL context (compatibility profile) rendering into a
// fixed-size RGBA framebuffer object, for figures without a display. Two
// backends: OSMesa (Mesa's software rasterizer; always there) and EGL (a
// device or surfaceless display: a GPU where one is present, else Mesa's
// software device). No GL header leaks out of here: GL functions are looked
// up through the backend, because OSMesa and libGL both export gl* symbols and
// a direct call would reach whichever the linker saw first, not the context
// that is current.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace rendezvous {

// kAuto takes OSMesa and falls back to EGL.
enum class RenderBackend { kAuto, kOsMesa, kEgl };

// "auto", "osmesa" or "egl"; throws InputError naming the value otherwise.
RenderBackend RenderBackendFromName(const std::string& name);
std::string RenderBackendName(RenderBackend backend);

// Owns a context and its framebuffers; neither copyable nor movable. Use it
// from the thread that created it. Any number may exist at once: each drawing
// call goes through MakeCurrent, which switches the calling thread over.
class GlContext {
 public:
  // Reads back width x height pixels. With `supersample`, drawing goes to a
  // framebuffer twice as wide and high that ReadPixels averages down in 2 x 2
  // blocks (on the GPU, by a linear blit): antialiasing without multisampling,
  // which OSMesa lacks. Throws InputError naming the backend and why it is
  // unavailable, e.g. "EGL: no display/device (eglInitialize failed)".
  GlContext(RenderBackend backend, int width, int height, bool supersample = false);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  RenderBackend backend() const { return backend_; }  // kOsMesa or kEgl, never kAuto.
  int width() const { return width_; }                // Of the image ReadPixels returns.
  int height() const { return height_; }
  // Of the framebuffer drawn into.
  int framebuffer_width() const { return supersample_ ? 2 * width_ : width_; }
  int framebuffer_height() const { return supersample_ ? 2 * height_ : height_; }
  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer() const;

  // Binds this context to the calling thread; cheap when it already is.
  void MakeCurrent() const;
  // A GL entry point of this context, cast to `Function` (a pointer type).
  // Throws InputError when the driver lacks it.
  template <typename Function>
  Function Lookup(const char* name) const {
    return reinterpret_cast<Function>(LookupAddress(name));
  }
  // The picture as an 8-bit BGR image, top row first, width() x height().
  cv::Mat ReadPixels() const;

  // The backend's state: OSMesa's or EGL's (gl_context.cpp).
  class Binding;
  using FunctionAddress = void (*)();

 private:
  // Creates and binds `backend`'s context and framebuffers; throws InputError
  // and keeps none on failure.
  void Open(RenderBackend backend);
  // Releases the context if current and destroys it with its framebuffers.
  void Close();
  // An RGBA framebuffer object, bound; throws InputError.
  unsigned CreateFramebuffer(int width, int height) const;
  FunctionAddress LookupAddress(const char* name) const;

  RenderBackend backend_ = RenderBackend::kAuto;
  const int width_;
  const int height_;
  const bool supersample_;
  std::unique_ptr<Binding> binding_;
  unsigned drawn_framebuffer_ = 0;    // Framebuffer objects of the context: drawn into...
  unsigned reduced_framebuffer_ = 0;  // ...and averaged down into (supersampling only).
};

}  // namespace rendezvous
