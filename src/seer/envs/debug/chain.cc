#include "seer/envs/debug/chain.h"

#include <algorithm>

#include "seer/core/bytes.h"
#include "seer/core/error.h"

namespace seer {

ChainEnv::ChainEnv(int n)
    : n_(n),
      spec_{"debug-chain-" + std::to_string(n), Box(0.0f, 1.0f, {n}), Discrete(2), 2 * n},
      obs_(n, 0.0f) {
  SEER_CHECK(n >= 2) << "chain needs at least two states";
}

TimeStep ChainEnv::View(double reward) const {
  TimeStep ts;
  ts.observation = ObsView{DType::kFloat32, obs_.data(), nullptr, n_};
  ts.reward = reward;
  ts.terminated = false;
  ts.truncated = truncated_;
  ts.info.success = success_;
  return ts;
}

TimeStep ChainEnv::DoReset(uint64_t episode_seed) {
  // The start: uniform in {0, …, n/2 − 1}, from the episode seed alone.
  Rng rng(episode_seed);
  state_ = static_cast<int>(rng.Below(n_ / 2));
  steps_ = 0;
  done_ = success_ = truncated_ = false;
  std::fill(obs_.begin(), obs_.end(), 0.0f);
  obs_[state_] = 1.0f;
  return View(0.0);
}

TimeStep ChainEnv::Step(const Action& action) {
  if (done_) throw Error(spec_.name + ": Step after the episode ended; call Reset");
  if (action.index < 0 || action.index > 1) {
    throw Error(spec_.name + ": action " + std::to_string(action.index) + " is not in [0, 1]");
  }
  obs_[state_] = 0.0f;
  state_ = std::clamp(state_ + (action.index == 1 ? 1 : -1), 0, n_ - 1);
  obs_[state_] = 1.0f;
  ++steps_;
  const double reward = state_ == n_ - 1 ? 1.0 : 0.0;
  if (steps_ >= spec_.max_episode_steps) {
    done_ = truncated_ = true;
    success_ = state_ == n_ - 1;
  }
  return View(reward);
}

Image ChainEnv::Render(int width, int height) const {
  // One cell per state, the agent's cell lit.
  Image img(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int cell = x * n_ / width;
      uint8_t* p = img.pixel(x, y);
      const bool agent = cell == state_, goal = cell == n_ - 1;
      p[0] = agent ? 220 : goal ? 60 : 200;
      p[1] = agent ? 60 : goal ? 180 : 200;
      p[2] = agent ? 60 : goal ? 60 : 200;
    }
  }
  return img;
}

std::vector<uint8_t> ChainEnv::DoState() const {
  ByteWriter w;
  w.Put(state_);
  w.Put(steps_);
  w.Put<uint8_t>(done_);
  w.Put<uint8_t>(success_);
  w.Put<uint8_t>(truncated_);
  return w.Take();
}

TimeStep ChainEnv::DoRestore(std::span<const uint8_t> data) {
  ByteReader r(data, spec_.name + " state");
  const int state = r.Get<int>(), steps = r.Get<int>();
  const bool done = r.Get<uint8_t>(), success = r.Get<uint8_t>(), truncated = r.Get<uint8_t>();
  r.ExpectEnd();
  if (state < 0 || state >= n_ || steps < 0 || steps > spec_.max_episode_steps) {
    throw Error(spec_.name + " state: values out of range");
  }
  state_ = state;
  steps_ = steps;
  done_ = done;
  success_ = success;
  truncated_ = truncated;
  std::fill(obs_.begin(), obs_.end(), 0.0f);
  obs_[state_] = 1.0f;
  return View(0.0);
}

}  // namespace seer
