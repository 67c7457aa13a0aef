#include "seer/envs/debug/pointmass.h"

#include <algorithm>
#include <cmath>

#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/core/rng.h"

namespace seer {

namespace {
constexpr float kGoal = 0.5f;
constexpr int kSteps = 20;
}  // namespace

PointMassEnv::PointMassEnv()
    : spec_{"debug-pointmass", Box(-1.0f, 1.0f, {1}), Box(-1.0f, 1.0f, {1}), kSteps} {}

TimeStep PointMassEnv::View(double reward) const {
  TimeStep ts;
  ts.observation = ObsView{DType::kFloat32, &x_, nullptr, 1};
  ts.reward = reward;
  ts.truncated = done_;
  ts.info.success = done_ && std::fabs(x_ - kGoal) < 0.1f;
  return ts;
}

TimeStep PointMassEnv::DoReset(uint64_t episode_seed) {
  Rng rng(episode_seed);
  x_ = static_cast<float>(rng.Uniform(-1.0, 1.0));
  steps_ = 0;
  done_ = false;
  return View(0.0);
}

TimeStep PointMassEnv::Step(const Action& action) {
  if (done_) throw Error("debug-pointmass: Step after the episode ended; call Reset");
  if (action.values.size() != 1 || !std::isfinite(action.values[0])) {
    throw Error("debug-pointmass: the action must be one finite value");
  }
  const float a = std::clamp(action.values[0], -1.0f, 1.0f);
  x_ = std::clamp(x_ + 0.1f * a, -1.0f, 1.0f);
  done_ = ++steps_ >= kSteps;
  return View(-std::fabs(x_ - kGoal));
}

Image PointMassEnv::Render(int width, int height) const {
  Image img(width, height);
  const int px = static_cast<int>((x_ + 1.0f) / 2.0f * (width - 1));
  const int gx = static_cast<int>((kGoal + 1.0f) / 2.0f * (width - 1));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      uint8_t* p = img.pixel(x, y);
      const bool agent = std::abs(x - px) <= std::max(1, width / 40);
      p[0] = agent ? 220 : 230;
      p[1] = x == gx ? 160 : agent ? 60 : 230;
      p[2] = agent ? 60 : 230;
    }
  }
  return img;
}

std::vector<uint8_t> PointMassEnv::DoState() const {
  ByteWriter w;
  w.Put(x_);
  w.Put(steps_);
  w.Put<uint8_t>(done_);
  return w.Take();
}

TimeStep PointMassEnv::DoRestore(std::span<const uint8_t> data) {
  ByteReader r(data, "debug-pointmass state");
  const float x = r.Get<float>();
  const int steps = r.Get<int>();
  const bool done = r.Get<uint8_t>() != 0;
  r.ExpectEnd();
  if (!(x >= -1.0f && x <= 1.0f) || steps < 0 || steps > kSteps) {
    throw Error("debug-pointmass state: values out of range");
  }
  x_ = x;
  steps_ = steps;
  done_ = done;
  return View(0.0);
}

}  // namespace seer
