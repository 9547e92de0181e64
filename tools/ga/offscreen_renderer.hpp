#pragma once
// MuJoCo 2.2.2 rendering without a display: an OpenGL context from EGL on Mesa's surfaceless
// platform (no window, no pbuffer: MuJoCo draws into its own offscreen framebuffer), then
// mjr_makeContext, mjr_setBuffer(mjFB_OFFSCREEN), mjr_render and mjr_readPixels. On a machine
// without a GPU Mesa renders in software (llvmpipe), which is deterministic.
//
// The renderer keeps its own copy of the model, recoloured for pictures (the URDF's boxes and
// the floor are all MuJoCo's default grey): robot geoms orange, feet dark, floor light.
//
// One renderer per thread (its context is current in the thread that made it). Not RT.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

struct mjModel_;
struct mjData_;

namespace poise::ga {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first, 3 bytes a pixel
};

// A free camera: looking at `lookat_m` from `distance_m` away, from the direction `azimuth_deg`
// (MuJoCo's convention: 0 looks along +x, 90 along +y) and `elevation_deg` (negative: from
// above).
struct CameraView {
  double lookat_m[3] = {0.0, 0.0, 0.3};
  double distance_m = 1.2;
  double azimuth_deg = 180.0;
  double elevation_deg = -15.0;
};

class OffscreenRenderer {
 public:
  // Throws std::runtime_error naming the EGL or MuJoCo step that failed.
  OffscreenRenderer(const mjModel_* model, int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // The state `data` (of a model with the same structure as the constructor's) seen by `view`,
  // with `label` (may be empty) in the top left corner.
  RgbImage render(const mjData_* data, const CameraView& view, const std::string& label = "");

  int width() const { return width_; }
  int height() const { return height_; }
  // The OpenGL renderer string, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& gl_renderer() const { return gl_renderer_; }

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
  int width_ = 0, height_ = 0;
  std::string gl_renderer_;
};

}  // namespace poise::ga
