// A conformance suite every registered task must pass (gtest assertions; link seer_env_testing).
//
// It plays random actions drawn from an Rng and checks the Env contract of core/env.h: spaces,
// finite rewards, termination/truncation flags and the episode limit, errors on stepping after
// the end, determinism per seed, State/Restore round trips (including the episode stream),
// rejection of corrupt states without side effects, and Render.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include "seer/core/env.h"

namespace seer::testing {

struct ConformanceOptions {
  int episodes = 10;       // random-play episodes
  uint64_t seed = 12345;   // seeds the episode stream and the action draws
  int restore_steps = 15;  // steps replayed after a Restore
  // Whether another seed must give other random-play trajectories; false for tasks whose
  // episodes barely depend on the seed (CraftEnv: fixed blueprints, only the car order varies).
  bool seed_varies_episodes = true;
};

using EnvFactory = std::function<std::unique_ptr<Env>()>;

// Runs every check below on envs made by `make`.
void RunConformance(const EnvFactory& make, const ConformanceOptions& options = {});
inline void RunConformance(const EnvFactory& make, int episodes) {
  RunConformance(make, ConformanceOptions{.episodes = episodes});
}

// The individual checks.
void CheckRandomPlay(const EnvFactory& make, const ConformanceOptions& options);
void CheckInvalidActions(const EnvFactory& make, const ConformanceOptions& options);
void CheckDeterminism(const EnvFactory& make, const ConformanceOptions& options);
void CheckStateRestore(const EnvFactory& make, const ConformanceOptions& options);
void CheckCorruptState(const EnvFactory& make, const ConformanceOptions& options);
void CheckRender(const EnvFactory& make, const ConformanceOptions& options);

}  // namespace seer::testing
