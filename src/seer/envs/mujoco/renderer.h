// Offscreen rendering of a MuJoCo scene to RGB with OSMesa (software GL, no display needed).
//
// Each renderer owns its OSMesa context, MuJoCo scene and render context; Render makes the
// context current on the calling thread, so one renderer must not be used by two threads at
// once. The offscreen buffer grows when a larger image than before is asked for.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>

#include "seer/core/image.h"

namespace seer {

// Visual group of the robot's geoms in the project's models (the floor is in group 0).
inline constexpr int kRobotGeomGroup = 1;

struct RenderRequest {
  int width = 0;
  int height = 0;
  int camera = -1;         // model camera id; -1 for MuJoCo's free camera
  bool show_robot = true;  // false hides geom group kRobotGeomGroup (tests: the background)
};

class MjRenderer {
 public:
  // `model` must outlive the renderer; its visual offscreen size may be raised.
  explicit MjRenderer(mjModel* model);
  ~MjRenderer();
  MjRenderer(const MjRenderer&) = delete;
  MjRenderer& operator=(const MjRenderer&) = delete;

  // Renders the state in `data` (positions must be current, e.g. after mj_step1 or mj_forward).
  Image Render(const mjData* data, const RenderRequest& request);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seer
