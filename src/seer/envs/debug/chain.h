// A tiny chain task for tests and smoke runs of every discrete method (`debug-chain-8`).
//
// States 0..n−1, one-hot observations, actions 0 = left, 1 = right (moves stop at the ends); an
// episode starts in a state drawn uniformly from {0, …, n/2 − 1} by its episode seed. Each step
// that lands on state n−1 earns +1, every other step 0. The episode never terminates: it is
// truncated after 2n steps, with success when it ends on state n−1. Going right and staying is
// optimal. (No termination on purpose: with a terminal goal, any negative reward would also
// lead there, and a shuffled-label negative control could not fail.)
#pragma once

#include <vector>

#include "seer/core/env.h"
#include "seer/core/rng.h"

namespace seer {

class ChainEnv : public Env {
 public:
  explicit ChainEnv(int n = 8);
  const EnvSpec& spec() const override { return spec_; }
  TimeStep Step(const Action& action) override;
  Image Render(int width, int height) const override;

 protected:
  TimeStep DoReset(uint64_t episode_seed) override;
  std::vector<uint8_t> DoState() const override;
  TimeStep DoRestore(std::span<const uint8_t> state) override;

 private:
  TimeStep View(double reward) const;
  int n_;
  EnvSpec spec_;
  int state_ = 0, steps_ = 0;
  bool done_ = false, success_ = false, truncated_ = false;
  std::vector<float> obs_;
};

}  // namespace seer
