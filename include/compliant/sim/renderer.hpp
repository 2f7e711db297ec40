// Renderer: headless PNG snapshots of a MuJoCo scene (non-real-time, never in the control loop).
//
// An EGL context without a window or surface (Mesa's surfaceless platform, EGL_PLATFORM_SURFACELESS_MESA,
// falling back to the default display), MuJoCo 2.2's mjv_/mjr_ API drawing into its offscreen framebuffer,
// mjr_readPixels, libpng. It knows nothing of scenarios or runners: give it an mjModel, then an mjData per
// frame and the name of an MJCF camera ("overview", "insertion" in models/frank.xml).
//
//     Renderer r(plant.model());                        // throws RenderError if there is no EGL / GL
//     r.snapshot(plant.data(), "out/start_overview.png", "overview");
//
// One Renderer per thread: the EGL context is made current on the constructing thread and on each
// snapshot(). With llvmpipe (no GPU) a 1280 × 960 frame takes ~0.2 s.
#pragma once

#include "compliant/core/error.hpp"

#include <mujoco/mujoco.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace compliant {

class RenderError : public Error {
 public:
  using Error::Error;
};

class Renderer {
 public:
  // Non-real-time. width/height [px]: 0 = the MJCF's <visual><global offwidth/offheight>; larger values
  // are clamped to it (MuJoCo's offscreen buffer is sized from the model). Throws RenderError saying what
  // failed (no EGL display, no OpenGL context, MuJoCo's context creation).
  explicit Renderer(const mjModel* model, int width = 0, int height = 0);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws `data` (positions must be current: mj_forward or a step) from the MJCF camera `camera` (empty:
  // MuJoCo's default free camera) into pixels(). Throws RenderError for an unknown camera.
  void render(mjData* data, const std::string& camera);
  // render() and write an 8-bit RGB PNG at `path`. Throws RenderError if the file cannot be written.
  void snapshot(mjData* data, const std::string& path, const std::string& camera);

  int width() const { return width_; }
  int height() const { return height_; }
  // The last frame: RGB, width × height × 3 bytes, top row first.
  const std::vector<unsigned char>& pixels() const { return rgb_; }

  // Writes RGB pixels (top row first) as a PNG. Throws RenderError.
  static void writePng(const std::string& path, const std::vector<unsigned char>& rgb, int width, int height);

 private:
  void makeCurrent();
  void release();

  const mjModel* model_;
  int width_ = 0, height_ = 0;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  bool mjr_ready_ = false;
  mjvScene scene_;
  mjvOption option_;
  mjvCamera camera_;
  mjrContext context_mjr_;
  std::vector<unsigned char> rgb_, flipped_;
};

}  // namespace compliant
