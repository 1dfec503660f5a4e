#include "visualizer/gl_context.h"

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <cstdio>
#include <initializer_list>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#ifdef RENDEZVOUS_HAVE_EGL
#include <EGL/egl.h>
#include <EGL/eglext.h>
#endif

#include "common/input_error.h"

namespace rendezvous {

// One backend's context. Bind makes it current on the calling thread;
// Release leaves the thread with no context of this backend.
class GlContext::Binding {
 public:
  virtual ~Binding() = default;
  virtual void Bind() = 0;
  virtual void Release() = 0;
  virtual FunctionAddress Lookup(const char* name) = 0;
};

namespace {

// What is current on this thread. Every GL use goes through GlContext, so
// this is the truth; the drivers' own records are not, since OSMesa and EGL
// share Mesa's dispatch table and each only knows its own contexts.
thread_local GlContext::Binding* current_binding = nullptr;

// The backends' libraries are opened on first use, not linked: Mesa's
// OSMesa brings LLVM along, 43 MB of resident memory and most of the
// dynamic linker's start-up work in every process, agents and simulator
// included, that never draws. Each library is opened once and kept.
class SharedLibrary {
 public:
  // The first of `names` that opens; InputError(`backend`: why) if none does.
  SharedLibrary(const char* backend, std::initializer_list<const char*> names) : backend_(backend) {
    std::string errors;
    for (const char* name : names) {
      handle_ = dlopen(name, RTLD_NOW | RTLD_LOCAL);
      if (handle_ != nullptr) return;
      const char* error = dlerror();
      errors += std::string(errors.empty() ? "" : "; ") + (error ? error : name);
    }
    error_ = std::string(backend) + ": cannot load its library (" + errors + ")";
  }
  // The function `name`, as `Function`; throws InputError when the library
  // did not open or lacks it.
  template <typename Function>
  Function Symbol(const char* name) const {
    if (handle_ == nullptr) throw InputError(error_);
    void* address = dlsym(handle_, name);
    if (address == nullptr) throw InputError(std::string(backend_) + ": its library lacks " + name);
    return reinterpret_cast<Function>(address);
  }

 private:
  const char* backend_;
  void* handle_ = nullptr;
  std::string error_;
};

// OSMesa's entry points, looked up once.
struct OsMesaApi {
  explicit OsMesaApi(const SharedLibrary& library)
      : create_context(library.Symbol<decltype(&OSMesaCreateContextAttribs)>("OSMesaCreateContextAttribs")),
        destroy_context(library.Symbol<decltype(&OSMesaDestroyContext)>("OSMesaDestroyContext")),
        make_current(library.Symbol<decltype(&OSMesaMakeCurrent)>("OSMesaMakeCurrent")),
        get_proc_address(library.Symbol<decltype(&OSMesaGetProcAddress)>("OSMesaGetProcAddress")) {}
  decltype(&OSMesaCreateContextAttribs) create_context;
  decltype(&OSMesaDestroyContext) destroy_context;
  decltype(&OSMesaMakeCurrent) make_current;
  decltype(&OSMesaGetProcAddress) get_proc_address;
};

const OsMesaApi& OsMesa() {
  static const SharedLibrary library("OSMesa", {"libOSMesa.so.8", "libOSMesa.so"});
  static const OsMesaApi api(library);  // Throws again at each use while it cannot be made.
  return api;
}

std::string HexText(unsigned value) {
  char text[16];
  std::snprintf(text, sizeof(text), "0x%04x", value);
  return text;
}

// Renders into a framebuffer object like EGL, so its own client buffer is a
// single pixel: OSMesa copies that buffer whole at every flush.
class OsMesaBinding : public GlContext::Binding {
 public:
  OsMesaBinding() {
    const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
    context_ = OsMesa().create_context(attributes, nullptr);
    if (context_ == nullptr) {
      throw InputError("OSMesa: cannot create a compatibility-profile context");
    }
  }
  ~OsMesaBinding() override { OsMesa().destroy_context(context_); }  // Frees the framebuffer too.

  void Bind() override {
    if (!OsMesa().make_current(context_, pixel_, GL_UNSIGNED_BYTE, 1, 1)) {
      throw InputError("OSMesa: cannot make the context current");
    }
  }
  void Release() override { OsMesa().make_current(nullptr, nullptr, 0, 0, 0); }
  GlContext::FunctionAddress Lookup(const char* name) override {
    return OsMesa().get_proc_address(name);
  }

 private:
  unsigned char pixel_[4] = {};
  OSMesaContext context_ = nullptr;
};

#ifdef RENDEZVOUS_HAVE_EGL

// EGL's entry points, looked up once.
struct EglApi {
  explicit EglApi(const SharedLibrary& library)
      : get_proc_address(library.Symbol<decltype(&eglGetProcAddress)>("eglGetProcAddress")),
        initialize(library.Symbol<decltype(&eglInitialize)>("eglInitialize")),
        terminate(library.Symbol<decltype(&eglTerminate)>("eglTerminate")),
        query_string(library.Symbol<decltype(&eglQueryString)>("eglQueryString")),
        get_error(library.Symbol<decltype(&eglGetError)>("eglGetError")),
        bind_api(library.Symbol<decltype(&eglBindAPI)>("eglBindAPI")),
        choose_config(library.Symbol<decltype(&eglChooseConfig)>("eglChooseConfig")),
        create_context(library.Symbol<decltype(&eglCreateContext)>("eglCreateContext")),
        destroy_context(library.Symbol<decltype(&eglDestroyContext)>("eglDestroyContext")),
        make_current(library.Symbol<decltype(&eglMakeCurrent)>("eglMakeCurrent")) {}
  decltype(&eglGetProcAddress) get_proc_address;
  decltype(&eglInitialize) initialize;
  decltype(&eglTerminate) terminate;
  decltype(&eglQueryString) query_string;
  decltype(&eglGetError) get_error;
  decltype(&eglBindAPI) bind_api;
  decltype(&eglChooseConfig) choose_config;
  decltype(&eglCreateContext) create_context;
  decltype(&eglDestroyContext) destroy_context;
  decltype(&eglMakeCurrent) make_current;
};

const EglApi& Egl() {
  static const SharedLibrary library("EGL", {"libEGL.so.1", "libEGL.so"});
  static const EglApi api(library);
  return api;
}

bool HasToken(const char* list, const std::string& token) {
  std::istringstream words(list == nullptr ? "" : list);
  for (std::string word; words >> word;) {
    if (word == token) return true;
  }
  return false;
}

// A display that can give us a desktop-GL context without a surface, or why
// there is none.
struct EglDisplayChoice {
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string error;
};

EglDisplayChoice ChooseEglDisplay() {
  const auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      Egl().get_proc_address("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) {
    return {EGL_NO_DISPLAY, "EGL: no display/device (EGL_EXT_platform_base missing)"};
  }
  // Devices first (a GPU, or Mesa's software device), then Mesa's surfaceless platform.
  std::vector<EGLDisplay> candidates;
  const auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(Egl().get_proc_address("eglQueryDevicesEXT"));
  EGLDeviceEXT devices[16];
  EGLint device_count = 0;
  if (query_devices != nullptr && query_devices(16, devices, &device_count)) {
    for (EGLint index = 0; index < device_count; ++index) {
      candidates.push_back(get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[index], nullptr));
    }
  }
  candidates.push_back(
      get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr));
  bool initialized_any = false;
  for (const EGLDisplay display : candidates) {
    EGLint major = 0, minor = 0;
    if (display == EGL_NO_DISPLAY || !Egl().initialize(display, &major, &minor)) continue;
    initialized_any = true;
    if (HasToken(Egl().query_string(display, EGL_CLIENT_APIS), "OpenGL") &&
        HasToken(Egl().query_string(display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
      return {display, ""};
    }
    Egl().terminate(display);
  }
  return {EGL_NO_DISPLAY, initialized_any
                              ? "EGL: no display offers desktop OpenGL without a surface"
                              : "EGL: no display/device (eglInitialize failed)"};
}

// Chosen once and never terminated: eglTerminate would invalidate every
// context on the display, and initializing loads the driver again.
const EglDisplayChoice& ProcessEglDisplay() {
  static const EglDisplayChoice choice = ChooseEglDisplay();
  return choice;
}

std::string EglErrorText() { return HexText(Egl().get_error()); }

// A context without a surface (EGL_KHR_surfaceless_context).
class EglBinding : public GlContext::Binding {
 public:
  EglBinding() : display_(ProcessEglDisplay().display) {
    if (display_ == EGL_NO_DISPLAY) throw InputError(ProcessEglDisplay().error);
    if (!Egl().bind_api(EGL_OPENGL_API)) {
      throw InputError("EGL: desktop OpenGL unavailable (eglBindAPI failed, " + EglErrorText() +
                       ")");
    }
    const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                        EGL_DONT_CARE, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint config_count = 0;
    if (!Egl().choose_config(display_, config_attributes, &config, 1, &config_count) ||
        config_count == 0) {
      throw InputError("EGL: no config for desktop OpenGL (eglChooseConfig, " + EglErrorText() +
                       ")");
    }
    context_ = Egl().create_context(display_, config, EGL_NO_CONTEXT, nullptr);
    if (context_ == EGL_NO_CONTEXT) {
      throw InputError("EGL: cannot create an OpenGL context (eglCreateContext, " + EglErrorText() +
                       ")");
    }
  }
  ~EglBinding() override { Egl().destroy_context(display_, context_); }  // Frees the framebuffer too.

  void Bind() override {
    if (!Egl().make_current(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      throw InputError("EGL: cannot make a surfaceless context current (" + EglErrorText() + ")");
    }
  }
  void Release() override {
    Egl().make_current(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  GlContext::FunctionAddress Lookup(const char* name) override { return Egl().get_proc_address(name); }

 private:
  const EGLDisplay display_;
  EGLContext context_ = EGL_NO_CONTEXT;
};

#endif  // RENDEZVOUS_HAVE_EGL

std::unique_ptr<GlContext::Binding> MakeBinding(RenderBackend backend) {
  if (backend == RenderBackend::kOsMesa) return std::make_unique<OsMesaBinding>();
#ifdef RENDEZVOUS_HAVE_EGL
  return std::make_unique<EglBinding>();
#else
  throw InputError("EGL: not built in (libEGL was not found at build time)");
#endif
}

// As error messages name the backends.
std::string BackendTitle(RenderBackend backend) {
  return backend == RenderBackend::kOsMesa ? "OSMesa" : "EGL";
}

}  // namespace

RenderBackend RenderBackendFromName(const std::string& name) {
  if (name == "auto") return RenderBackend::kAuto;
  if (name == "osmesa") return RenderBackend::kOsMesa;
  if (name == "egl") return RenderBackend::kEgl;
  throw InputError("render backend '" + name + "': expected auto, osmesa or egl");
}

std::string RenderBackendName(RenderBackend backend) {
  switch (backend) {
    case RenderBackend::kAuto:
      return "auto";
    case RenderBackend::kOsMesa:
      return "osmesa";
    case RenderBackend::kEgl:
      return "egl";
  }
  return "";
}

GlContext::GlContext(RenderBackend backend, int width, int height, bool supersample)
    : width_(width), height_(height), supersample_(supersample) {
  if (width <= 0 || height <= 0) {
    throw InputError("OpenGL: framebuffer size " + std::to_string(width) + "x" +
                     std::to_string(height) + " is not positive");
  }
  if (backend != RenderBackend::kAuto) {
    Open(backend);
    return;
  }
  try {
    Open(RenderBackend::kOsMesa);
  } catch (const InputError& osmesa_error) {
    try {
      Open(RenderBackend::kEgl);
    } catch (const InputError& egl_error) {
      throw InputError(std::string("no OpenGL backend: ") + osmesa_error.what() + "; " +
                       egl_error.what());
    }
  }
}

GlContext::~GlContext() { Close(); }

void GlContext::Open(RenderBackend backend) {
  binding_ = MakeBinding(backend);
  backend_ = backend;
  try {
    MakeCurrent();
    if (supersample_) reduced_framebuffer_ = CreateFramebuffer(width_, height_);
    drawn_framebuffer_ = CreateFramebuffer(framebuffer_width(), framebuffer_height());
  } catch (const InputError&) {
    Close();
    throw;
  }
}

void GlContext::Close() {
  if (binding_ != nullptr && current_binding == binding_.get()) {
    binding_->Release();
    current_binding = nullptr;
  }
  binding_.reset();
}

unsigned GlContext::CreateFramebuffer(int width, int height) const {
  const auto gen_renderbuffers = Lookup<PFNGLGENRENDERBUFFERSPROC>("glGenRenderbuffers");
  const auto bind_renderbuffer = Lookup<PFNGLBINDRENDERBUFFERPROC>("glBindRenderbuffer");
  const auto renderbuffer_storage = Lookup<PFNGLRENDERBUFFERSTORAGEPROC>("glRenderbufferStorage");
  const auto gen_framebuffers = Lookup<PFNGLGENFRAMEBUFFERSPROC>("glGenFramebuffers");
  const auto bind_framebuffer = Lookup<PFNGLBINDFRAMEBUFFERPROC>("glBindFramebuffer");
  const auto framebuffer_renderbuffer =
      Lookup<PFNGLFRAMEBUFFERRENDERBUFFERPROC>("glFramebufferRenderbuffer");
  const auto check_framebuffer_status =
      Lookup<PFNGLCHECKFRAMEBUFFERSTATUSPROC>("glCheckFramebufferStatus");
  GLuint renderbuffer = 0, framebuffer = 0;  // Freed with the context.
  gen_renderbuffers(1, &renderbuffer);
  bind_renderbuffer(GL_RENDERBUFFER, renderbuffer);
  renderbuffer_storage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  gen_framebuffers(1, &framebuffer);
  bind_framebuffer(GL_FRAMEBUFFER, framebuffer);
  framebuffer_renderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, renderbuffer);
  const GLenum status = check_framebuffer_status(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw InputError(BackendTitle(backend_) + ": cannot make a " + std::to_string(width) + "x" +
                     std::to_string(height) + " framebuffer (status " + HexText(status) + ")");
  }
  return framebuffer;
}

void GlContext::MakeCurrent() const {
  if (current_binding == binding_.get()) return;
  if (current_binding != nullptr) current_binding->Release();
  current_binding = nullptr;
  binding_->Bind();
  current_binding = binding_.get();
}

GlContext::FunctionAddress GlContext::LookupAddress(const char* name) const {
  const FunctionAddress address = binding_->Lookup(name);
  if (address == nullptr) {
    throw InputError(BackendTitle(backend_) + ": no GL function " + name);
  }
  return address;
}

std::string GlContext::renderer() const {
  MakeCurrent();
  const auto get_string = Lookup<decltype(&glGetString)>("glGetString");
  const GLubyte* text = get_string(GL_RENDERER);
  return text == nullptr ? "" : reinterpret_cast<const char*>(text);
}

cv::Mat GlContext::ReadPixels() const {
  MakeCurrent();
  const auto pixel_store = Lookup<decltype(&glPixelStorei)>("glPixelStorei");
  const auto read_pixels = Lookup<decltype(&glReadPixels)>("glReadPixels");
  const auto bind_framebuffer = Lookup<PFNGLBINDFRAMEBUFFERPROC>("glBindFramebuffer");
  if (supersample_) {
    // Each output pixel's centre lies between four drawn pixels: linear
    // filtering averages exactly those.
    const auto blit_framebuffer = Lookup<PFNGLBLITFRAMEBUFFERPROC>("glBlitFramebuffer");
    bind_framebuffer(GL_DRAW_FRAMEBUFFER, reduced_framebuffer_);
    blit_framebuffer(0, 0, framebuffer_width(), framebuffer_height(), 0, 0, width_, height_,
                     GL_COLOR_BUFFER_BIT, GL_LINEAR);
    bind_framebuffer(GL_READ_FRAMEBUFFER, reduced_framebuffer_);
  }
  // RGBA is the framebuffers' own layout: Mesa copies it instead of converting pixel by pixel.
  cv::Mat rgba(height_, width_, CV_8UC4), image;
  pixel_store(GL_PACK_ALIGNMENT, 4);
  read_pixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  bind_framebuffer(GL_FRAMEBUFFER, drawn_framebuffer_);
  cv::flip(rgba, rgba, 0);  // GL's first row is the bottom.
  cv::cvtColor(rgba, image, cv::COLOR_RGBA2BGR);
  return image;
}

}  // namespace rendezvous
