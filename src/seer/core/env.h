// The environment interface (DESIGN §3).
//
// An Env owns its observation buffer: the TimeStep returned by Reset/Step views it and stays
// valid until the next Reset/Step/Restore. Stepping allocates nothing.
//
// Episodes and seeds. Each env owns an Rng (its "episode stream"). Seed(s) reseeds it, Reset()
// draws the next episode seed from it and starts that episode, ResetToEpisode(e) starts episode
// seed e exactly (the same e always gives the same initial state: for Sokoban, the same room).
// Training episode seeds have the top bit clear; evaluation uses EvalEpisodeSeed(i), which has
// the top bit set, so evaluation episodes are never among the training episodes by construction.
//
// State()/Restore() capture everything the next step depends on, including the episode stream, so
// a stored segment can be replayed (clips for human labellers) and a run resumed mid-episode.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "seer/core/image.h"
#include "seer/core/rng.h"
#include "seer/core/spaces.h"

namespace seer {

// A view of one observation: float32 values or uint8 codes (see Box::Decode).
struct ObsView {
  DType dtype = DType::kFloat32;
  const float* f32 = nullptr;
  const uint8_t* u8 = nullptr;
  int64_t size = 0;

  // Decoded value of element i.
  float At(const Box& space, int64_t i) const {
    return dtype == DType::kFloat32 ? f32[i] : space.Decode(i, u8[i]);
  }
  // Decodes all elements into out (out.size() == size).
  void DecodeTo(const Box& space, std::span<float> out) const;
  std::span<const uint8_t> bytes() const {
    return dtype == DType::kFloat32
               ? std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(f32), size * 4)
               : std::span<const uint8_t>(u8, size);
  }
};

struct StepInfo {
  bool success = false;     // the task's success flag (Sokoban: all boxes on targets)
  std::string_view reason;  // why the episode ended early, when it did for a reason other than
                            // success (e.g. a physics warning); empty otherwise
  bool predicate = false;   // the state meets the task's behaviour predicate (EnvSpec::predicate,
                            // e.g. dmc-cheetah-hind-legs: on its hind legs); false without one
};

struct TimeStep {
  ObsView observation;
  double reward = 0.0;      // the true reward; PbRL learners never see it except via a teacher
  bool terminated = false;  // the MDP ended (no bootstrapping past this step)
  bool truncated = false;   // cut by a time limit (bootstrapping continues)
  StepInfo info;
  bool done() const { return terminated || truncated; }
};

// An action: an index for Discrete spaces, values for Box spaces.
struct Action {
  int64_t index = -1;
  std::span<const float> values;
  static Action Discrete(int64_t a) { return Action{a, {}}; }
  static Action Continuous(std::span<const float> v) { return Action{-1, v}; }
};

struct EnvSpec {
  std::string name;
  Box observation;
  Space action;
  int max_episode_steps = 0;
  // Name of the task's per-step behaviour predicate (StepInfo::predicate), measured by the
  // evaluation as the fraction of steps where it holds ("on_hind_legs"); empty: none.
  std::string predicate;
};

// Opaque serialized env state.
using EnvState = std::vector<uint8_t>;

inline constexpr uint64_t kEvalSeedBit = 1ULL << 63;
// The i-th held-out evaluation episode seed.
inline constexpr uint64_t EvalEpisodeSeed(uint64_t i) { return kEvalSeedBit | i; }

class Env {
 public:
  virtual ~Env() = default;

  virtual const EnvSpec& spec() const = 0;

  // Reseeds the episode stream.
  void Seed(uint64_t seed) { episode_rng_.Seed(seed); }
  // Reseeds the episode stream with `seed` and starts the first episode.
  TimeStep Reset(uint64_t seed) {
    Seed(seed);
    return Reset();
  }
  // Starts the next episode of the stream (a training episode seed, top bit clear).
  TimeStep Reset() { return ResetToEpisode(episode_rng_.Next() & ~kEvalSeedBit); }
  // Starts episode seed `episode_seed` exactly.
  TimeStep ResetToEpisode(uint64_t episode_seed) {
    episode_seed_ = episode_seed;
    return DoReset(episode_seed);
  }
  virtual TimeStep Step(const Action& action) = 0;

  // The current frame as RGB at the given size.
  virtual Image Render(int width, int height) const = 0;

  // Everything the next step depends on, serialized; includes the episode stream.
  EnvState State() const;
  // Restores a State(); returns the TimeStep of that moment (reward 0, flags as they were).
  TimeStep Restore(const EnvState& state);

  uint64_t episode_seed() const { return episode_seed_; }

 protected:
  // Starts the episode determined by episode_seed alone.
  virtual TimeStep DoReset(uint64_t episode_seed) = 0;
  // Env-specific part of State()/Restore().
  virtual std::vector<uint8_t> DoState() const = 0;
  virtual TimeStep DoRestore(std::span<const uint8_t> state) = 0;

 private:
  Rng episode_rng_{0};
  uint64_t episode_seed_ = 0;
};

}  // namespace seer
