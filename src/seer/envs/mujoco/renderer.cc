#include "seer/envs/mujoco/renderer.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "seer/core/error.h"
#include "seer/envs/mujoco/physics.h"

namespace seer {
namespace {

// MuJoCo draws into its own offscreen framebuffer; the OSMesa buffer only anchors the context.
constexpr int kAnchorSize = 16;
constexpr int kDepthBits = 24;
constexpr int kStencilBits = 8;
constexpr int kMaxSceneGeoms = 2000;

}  // namespace

struct MjRenderer::Impl {
  mjModel* model = nullptr;
  OSMesaContext gl = nullptr;
  std::vector<uint8_t> anchor;  // RGBA kAnchorSize^2
  mjvScene scene;
  mjvOption option;
  mjvPerturb perturb;
  mjrContext context;
  bool context_made = false;
  std::vector<uint8_t> pixels;  // bottom-up rows from mjr_readPixels

  void MakeCurrent() {
    if (!OSMesaMakeCurrent(gl, anchor.data(), GL_UNSIGNED_BYTE, kAnchorSize, kAnchorSize)) {
      throw Error("OSMesa: cannot make the rendering context current");
    }
  }

  // (Re)creates MuJoCo's render context with an offscreen buffer of at least width x height.
  void EnsureContext(int width, int height) {
    if (context_made && width <= context.offWidth && height <= context.offHeight) return;
    if (context_made) mjr_freeContext(&context);
    model->vis.global.offwidth = std::max(model->vis.global.offwidth, width);
    model->vis.global.offheight = std::max(model->vis.global.offheight, height);
    mjr_defaultContext(&context);
    mjr_makeContext(model, &context, mjFONTSCALE_100);
    context_made = true;
    if (context.offWidth < width || context.offHeight < height) {
      throw Error("MuJoCo render context: offscreen buffer " + std::to_string(context.offWidth) +
                  "x" + std::to_string(context.offHeight) + " is smaller than the requested " +
                  std::to_string(width) + "x" + std::to_string(height));
    }
  }
};

MjRenderer::MjRenderer(mjModel* model) : impl_(std::make_unique<Impl>()) {
  InstallMujocoHandlers();
  impl_->model = model;
  impl_->gl = OSMesaCreateContextExt(OSMESA_RGBA, kDepthBits, kStencilBits, 0, nullptr);
  if (impl_->gl == nullptr) throw Error("OSMesa: cannot create an offscreen GL context");
  impl_->anchor.assign(static_cast<size_t>(kAnchorSize) * kAnchorSize * 4, 0);
  impl_->MakeCurrent();
  mjv_defaultScene(&impl_->scene);
  mjv_defaultOption(&impl_->option);
  mjv_defaultPerturb(&impl_->perturb);
  mjv_makeScene(model, &impl_->scene, kMaxSceneGeoms);
  impl_->EnsureContext(1, 1);
}

MjRenderer::~MjRenderer() {
  // GL objects are freed with the context current.
  if (OSMesaMakeCurrent(impl_->gl, impl_->anchor.data(), GL_UNSIGNED_BYTE, kAnchorSize,
                        kAnchorSize)) {
    if (impl_->context_made) mjr_freeContext(&impl_->context);
  }
  mjv_freeScene(&impl_->scene);
  OSMesaDestroyContext(impl_->gl);
}

Image MjRenderer::Render(const mjData* data, const RenderRequest& request) {
  const int w = request.width, h = request.height;
  if (w < 1 || h < 1) {
    throw Error("Render needs a positive size, got " + std::to_string(w) + "x" + std::to_string(h));
  }
  Impl& r = *impl_;
  if (request.camera < -1 || request.camera >= r.model->ncam) {
    throw Error("Render: camera id " + std::to_string(request.camera) + " does not exist");
  }
  r.MakeCurrent();
  r.EnsureContext(w, h);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);

  // A model camera, or MuJoCo's default free camera looking at the model.
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  if (request.camera >= 0) {
    camera.type = mjCAMERA_FIXED;
    camera.fixedcamid = request.camera;
  }
  r.option.geomgroup[kRobotGeomGroup] = request.show_robot ? 1 : 0;
  // mjv_updateScene only reads the physics state; its signature is not const-correct.
  mjv_updateScene(r.model, const_cast<mjData*>(data), &r.option, &r.perturb, &camera, mjCAT_ALL,
                  &r.scene);
  const mjrRect viewport{0, 0, w, h};
  mjr_render(viewport, &r.scene, &r.context);
  r.pixels.resize(static_cast<size_t>(w) * h * 3);
  mjr_readPixels(r.pixels.data(), nullptr, viewport, &r.context);

  // GL rows run bottom-up; images top-down.
  Image image(w, h);
  const size_t row = static_cast<size_t>(w) * 3;
  for (int y = 0; y < h; ++y) {
    std::memcpy(image.rgb.data() + y * row, r.pixels.data() + (h - 1 - y) * row, row);
  }
  return image;
}

}  // namespace seer
