#include "tools/ga/offscreen_renderer.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <mujoco/mujoco.h>

#include <cstring>
#include <stdexcept>

namespace poise::ga {

struct OffscreenRenderer::Gl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  mjModel* model = nullptr;  // the recoloured copy
  mjData* data = nullptr;    // a copy of the state to render (mjv_updateScene takes it mutable)
  mjvScene scene{};
  mjvOption option{};
  mjrContext con{};
  bool scene_made = false, con_made = false;

  ~Gl() {
    if (con_made) mjr_freeContext(&con);
    if (scene_made) mjv_freeScene(&scene);
    if (data) mj_deleteData(data);
    if (model) mj_deleteModel(model);
    if (display != EGL_NO_DISPLAY) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
      eglTerminate(display);
    }
  }
};

namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("offscreen rendering: " + what + " (EGL error 0x" + [] {
    char b[16];
    std::snprintf(b, sizeof b, "%x", eglGetError());
    return std::string(b);
  }() + ")");
}

// Colours for pictures. The sim's model keeps only the URDF's collision boxes (feet, torso):
// the links are drawn as their equivalent-inertia boxes instead (mjVIS_INERTIA), which for
// TigerBot's uniform-box links are the URDF's boxes; the collision geoms are hidden (alpha 0)
// where they would double them, the floor is light and lit.
void recolour(mjModel* m) {
  for (int g = 0; g < m->ngeom; ++g) {
    float* c = m->geom_rgba + 4 * g;
    if (m->geom_type[g] == mjGEOM_PLANE) {
      const float floor[4] = {0.80f, 0.80f, 0.76f, 1.0f};
      std::memcpy(c, floor, sizeof floor);
    } else {
      c[3] = 0.0f;
    }
  }
  for (int s = 0; s < m->nsite; ++s) m->site_rgba[4 * s + 3] = 0.0f;  // push points, IMU
  const float robot[4] = {0.93f, 0.52f, 0.16f, 1.0f};
  std::memcpy(m->vis.rgba.inertia, robot, sizeof robot);
  const float ambient[3] = {0.35f, 0.35f, 0.35f}, diffuse[3] = {0.65f, 0.65f, 0.65f};
  std::memcpy(m->vis.headlight.ambient, ambient, sizeof ambient);
  std::memcpy(m->vis.headlight.diffuse, diffuse, sizeof diffuse);
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(const mjModel_* model, int width, int height)
    : gl_(std::make_unique<Gl>()), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 4096 || height > 4096) {
    throw std::invalid_argument("offscreen rendering: size must be in 1..4096");
  }
  // Mesa's surfaceless platform: no window system, no device file needed.
  const auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) fail("eglGetPlatformDisplayEXT is missing");
  gl_->display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (gl_->display == EGL_NO_DISPLAY) fail("no surfaceless Mesa display");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(gl_->display, &major, &minor)) {
    gl_->display = EGL_NO_DISPLAY;
    fail("eglInitialize");
  }
  // EGL_SURFACE_TYPE defaults to windows, which the surfaceless platform has none of; no
  // surface is ever made from this config, so take what it has (pbuffer).
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                   EGL_PBUFFER_BIT,
                                   EGL_RED_SIZE,
                                   8,
                                   EGL_GREEN_SIZE,
                                   8,
                                   EGL_BLUE_SIZE,
                                   8,
                                   EGL_DEPTH_SIZE,
                                   24,
                                   EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n_configs = 0;
  if (!eglChooseConfig(gl_->display, config_attribs, &config, 1, &n_configs) || n_configs < 1) {
    fail("eglChooseConfig found no OpenGL config");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) fail("eglBindAPI(EGL_OPENGL_API)");
  gl_->context = eglCreateContext(gl_->display, config, EGL_NO_CONTEXT, nullptr);
  if (gl_->context == EGL_NO_CONTEXT) fail("eglCreateContext");
  // No surface at all (EGL_KHR_surfaceless_context): MuJoCo renders into its own framebuffer.
  if (!eglMakeCurrent(gl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, gl_->context)) {
    fail("eglMakeCurrent without a surface");
  }
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  gl_renderer_ = renderer ? renderer : "?";

  gl_->model = mj_copyModel(nullptr, model);
  if (!gl_->model) fail("mj_copyModel");
  recolour(gl_->model);
  gl_->model->vis.global.offwidth = width;
  gl_->model->vis.global.offheight = height;
  gl_->model->vis.quality.offsamples = 4;
  gl_->data = mj_makeData(gl_->model);
  mjv_defaultOption(&gl_->option);
  gl_->option.flags[mjVIS_INERTIA] = 1;
  mjv_defaultScene(&gl_->scene);
  mjv_makeScene(gl_->model, &gl_->scene, 2000);
  gl_->scene_made = true;
  mjr_defaultContext(&gl_->con);
  mjr_makeContext(gl_->model, &gl_->con, mjFONTSCALE_100);
  gl_->con_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &gl_->con);
  if (gl_->con.currentBuffer != mjFB_OFFSCREEN) fail("MuJoCo has no offscreen framebuffer");
}

OffscreenRenderer::~OffscreenRenderer() = default;

RgbImage OffscreenRenderer::render(const mjData_* data, const CameraView& view,
                                   const std::string& label) {
  mj_copyData(gl_->data, gl_->model, data);
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) cam.lookat[i] = view.lookat_m[i];
  cam.distance = view.distance_m;
  cam.azimuth = view.azimuth_deg;
  cam.elevation = view.elevation_deg;
  mjv_updateScene(gl_->model, gl_->data, &gl_->option, nullptr, &cam, mjCAT_ALL, &gl_->scene);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_setBuffer(mjFB_OFFSCREEN, &gl_->con);
  mjr_render(viewport, &gl_->scene, &gl_->con);
  if (!label.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, label.c_str(), nullptr, &gl_->con);
  }
  RgbImage image;
  image.width = width_;
  image.height = height_;
  const auto row = static_cast<std::size_t>(width_) * 3;
  std::vector<std::uint8_t> bottom_up(row * static_cast<std::size_t>(height_));
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &gl_->con);
  image.rgb.resize(bottom_up.size());
  for (int y = 0; y < height_; ++y) {  // OpenGL's first row is the bottom one
    std::memcpy(image.rgb.data() + static_cast<std::size_t>(y) * row,
                bottom_up.data() + static_cast<std::size_t>(height_ - 1 - y) * row, row);
  }
  return image;
}

}  // namespace poise::ga
