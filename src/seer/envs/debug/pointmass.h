// A 1-D point mass for tests and smoke runs of every continuous method (`debug-pointmass`).
//
// Observation x ∈ [−1, 1]; action a ∈ [−1, 1]; x ← clip(x + 0.1 a, −1, 1); reward −|x − 0.5| after
// each step; 20 steps, then truncation (never terminal); success when the episode ends within
// 0.1 of the goal 0.5. The start is uniform in [−1, 1], drawn from the episode seed.
#pragma once

#include <vector>

#include "seer/core/env.h"

namespace seer {

class PointMassEnv : public Env {
 public:
  PointMassEnv();
  const EnvSpec& spec() const override { return spec_; }
  TimeStep Step(const Action& action) override;
  Image Render(int width, int height) const override;

 protected:
  TimeStep DoReset(uint64_t episode_seed) override;
  std::vector<uint8_t> DoState() const override;
  TimeStep DoRestore(std::span<const uint8_t> state) override;

 private:
  TimeStep View(double reward) const;
  EnvSpec spec_;
  float x_ = 0;
  int steps_ = 0;
  bool done_ = false;
};

}  // namespace seer
