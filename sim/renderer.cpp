#include "compliant/sim/renderer.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>

namespace compliant {

namespace {

std::string eglErrorText(const char* what) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%s failed (EGL error 0x%04x)", what, static_cast<unsigned>(eglGetError()));
  return buf;
}

// The surfaceless Mesa platform if the EGL library offers it, else the default display.
EGLDisplay openDisplay() {
  const char* ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (ext && std::strstr(ext, "EGL_MESA_platform_surfaceless")) {
    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display) {
      EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (d != EGL_NO_DISPLAY) return d;
    }
  }
  return eglGetDisplay(EGL_DEFAULT_DISPLAY);
}

// MuJoCo's default error handler exits the process. While the render context is made, errors jump back
// here instead, so the caller gets a RenderError (and can go on without pictures).
thread_local std::jmp_buf* g_mj_error_jump = nullptr;
thread_local char g_mj_error_text[512];

void jumpOnMujocoError(const char* msg) {
  std::snprintf(g_mj_error_text, sizeof(g_mj_error_text), "%s", msg);
  if (g_mj_error_jump) std::longjmp(*g_mj_error_jump, 1);
}

}  // namespace

Renderer::Renderer(const mjModel* model, int width, int height) : model_(model) {
  if (!model_) throw RenderError("Renderer: no model");
  EGLDisplay dpy = openDisplay();
  if (dpy == EGL_NO_DISPLAY) throw RenderError("no EGL display (is libegl-mesa0 installed?)");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) throw RenderError(eglErrorText("eglInitialize"));
  display_ = dpy;
  // EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, which a surfaceless display has none of: ask for pbuffer
  // configs, then for any surface type (0 = no bit required).
  EGLConfig config;
  EGLint n = 0;
  for (const EGLint surface : {EGL_PBUFFER_BIT, 0}) {
    const EGLint attribs[] = {EGL_SURFACE_TYPE, surface, EGL_RED_SIZE,   8,  EGL_GREEN_SIZE,      8,
                              EGL_BLUE_SIZE,    8,       EGL_DEPTH_SIZE, 24, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                              EGL_NONE};
    if (eglChooseConfig(dpy, attribs, &config, 1, &n) && n > 0) break;
    n = 0;
  }
  if (n < 1) {
    eglTerminate(dpy);
    display_ = nullptr;
    throw RenderError("no EGL config with desktop OpenGL and a depth buffer");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    eglTerminate(dpy);
    display_ = nullptr;
    throw RenderError(eglErrorText("eglBindAPI(EGL_OPENGL_API)"));
  }
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, nullptr);
  if (ctx == EGL_NO_CONTEXT) {
    eglTerminate(dpy);
    display_ = nullptr;
    throw RenderError(eglErrorText("eglCreateContext"));
  }
  context_ = ctx;
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    const std::string why = eglErrorText("eglMakeCurrent without a surface");
    eglDestroyContext(dpy, ctx);
    eglTerminate(dpy);
    context_ = display_ = nullptr;
    throw RenderError(why);
  }

  mjv_defaultScene(&scene_);
  mjv_defaultOption(&option_);
  mjv_defaultCamera(&camera_);
  mjr_defaultContext(&context_mjr_);
  mjv_makeScene(model_, &scene_, 2000);
  {
    std::jmp_buf jump;
    void (*previous)(const char*) = mju_user_error;
    g_mj_error_jump = &jump;
    mju_user_error = jumpOnMujocoError;
    const bool failed = setjmp(jump) != 0;
    if (!failed) mjr_makeContext(model_, &context_mjr_, mjFONTSCALE_100);
    mju_user_error = previous;
    g_mj_error_jump = nullptr;
    if (failed) {
      mjv_freeScene(&scene_);
      release();
      throw RenderError(std::string("MuJoCo could not make its OpenGL context: ") + g_mj_error_text);
    }
  }
  mjr_ready_ = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &context_mjr_);
  if (context_mjr_.currentBuffer != mjFB_OFFSCREEN || context_mjr_.offWidth <= 0) {
    release();
    throw RenderError("MuJoCo has no offscreen buffer (visual/global offwidth, offheight in the MJCF)");
  }
  width_ = width > 0 ? std::min(width, context_mjr_.offWidth) : context_mjr_.offWidth;
  height_ = height > 0 ? std::min(height, context_mjr_.offHeight) : context_mjr_.offHeight;
  rgb_.assign(static_cast<std::size_t>(width_) * height_ * 3, 0);
  flipped_ = rgb_;
}

Renderer::~Renderer() { release(); }

void Renderer::release() {
  if (mjr_ready_) {
    makeCurrent();
    mjr_freeContext(&context_mjr_);
    mjv_freeScene(&scene_);
    mjr_ready_ = false;
  }
  if (display_) {
    EGLDisplay dpy = static_cast<EGLDisplay>(display_);
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_) eglDestroyContext(dpy, static_cast<EGLContext>(context_));
    // No eglTerminate: the display is process-wide (a second Renderer re-initialises the same one), and
    // terminating it unloads Mesa's driver, orphaning two small driver allocations that LeakSanitizer
    // then reports (the ASan build's unit tests run with detect_leaks=1).
    eglReleaseThread();  // the per-thread EGL state (bound API, current context record)
    display_ = context_ = nullptr;
  }
}

void Renderer::makeCurrent() {
  eglMakeCurrent(static_cast<EGLDisplay>(display_), EGL_NO_SURFACE, EGL_NO_SURFACE, static_cast<EGLContext>(context_));
}

void Renderer::render(mjData* data, const std::string& camera) {
  if (!data) throw RenderError("Renderer::render: no data");
  makeCurrent();
  if (camera.empty()) {
    mjv_defaultCamera(&camera_);
    camera_.type = mjCAMERA_FREE;
  } else {
    const int id = mj_name2id(model_, mjOBJ_CAMERA, camera.c_str());
    if (id < 0) throw RenderError("MJCF has no camera '" + camera + "'");
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = id;
  }
  mjv_updateScene(model_, data, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_mjr_);
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_mjr_);
  mjr_readPixels(flipped_.data(), nullptr, viewport, &context_mjr_);
  // OpenGL's rows run bottom-up; PNG's top-down.
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::memcpy(rgb_.data() + row * y, flipped_.data() + row * (height_ - 1 - y), row);
  }
}

void Renderer::snapshot(mjData* data, const std::string& path, const std::string& camera) {
  render(data, camera);
  writePng(path, rgb_, width_, height_);
}

void Renderer::writePng(const std::string& path, const std::vector<unsigned char>& rgb, int width, int height) {
  if (rgb.size() != static_cast<std::size_t>(width) * height * 3) throw RenderError("writePng: wrong pixel count");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!file) throw RenderError("cannot write " + path);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw RenderError("libpng: out of memory");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw RenderError("libpng failed writing " + path);
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) {
    png_write_row(png, const_cast<png_bytep>(rgb.data() + static_cast<std::size_t>(width) * 3 * y));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

}  // namespace compliant
