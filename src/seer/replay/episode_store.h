// Episode store: the last `capacity` complete episodes (B-Pref keeps 100), the pool that
// preference queries are drawn from.
//
// Each episode keeps, per step t, the observation s_t (as the env's bytes: uint8 codes for images,
// float32 otherwise), the action a_t, the true reward r_t, and optionally each reward-model
// member's r̂_m(s_t, a_t) (so query selection reuses the predictions computed when relabeling
// instead of recomputing them). It also keeps the env state at the episode's start, from which
// any segment can be replayed exactly (clips for human labellers).
//
// Segments have a fixed length H. An episode shorter than H (a Sokoban room solved in 7 steps)
// gives one segment from its start, padded after its end; the mask marks the real steps, and
// masked steps count for nothing in the teacher's returns or in the model's segment sums.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <vector>

#include "seer/core/env.h"
#include "seer/core/rng.h"

namespace seer {

// Shapes shared by every stored step.
struct StepLayout {
  int64_t obs_size = 0;       // elements per observation
  DType obs_dtype = DType::kFloat32;
  int64_t act_size = 0;       // floats per action (1 for a discrete action: its index)
  int64_t num_actions = 0;    // > 0: discrete with this many actions; 0: continuous
  int64_t obs_bytes() const { return obs_size * (obs_dtype == DType::kUint8 ? 1 : 4); }
  static StepLayout FromSpec(const EnvSpec& spec);
};

struct Episode {
  uint64_t id = 0;             // unique, increasing
  uint64_t episode_seed = 0;
  EnvState start_state;        // env State() right after its Reset
  int64_t length = 0;
  std::vector<uint8_t> obs;    // length × obs_bytes
  std::vector<float> act;      // length × act_size
  std::vector<float> reward;   // length true rewards
  std::vector<float> r_hat;    // length × members predictions (empty until predicted)
};

// A segment: H steps of one episode (padded after the end with mask 0).
struct Segment {
  uint64_t episode_id = 0;
  int64_t start = 0;
  int64_t length = 0;              // H
  std::vector<uint8_t> obs;        // H × obs_bytes (zeros where masked)
  std::vector<float> act;          // H × act_size
  std::vector<float> reward;       // H true rewards (0 where masked)
  std::vector<float> mask;         // H: 1 real step, 0 padding
  double TrueReturn() const;       // sum of real rewards
  int64_t valid_steps() const;
};

struct SegmentPair {
  Segment first, second;
};

class EpisodeStore {
 public:
  EpisodeStore(StepLayout layout, int capacity = 100);

  // Building the current episode, step by step.
  void BeginEpisode(uint64_t episode_seed, EnvState start_state);
  void AddStep(const ObsView& obs, const Action& action, double reward);
  // Moves the current episode into the store (dropping the oldest beyond capacity).
  void EndEpisode();
  // Drops a partial current episode (complete episodes only are stored, as in B-Pref).
  void AbandonEpisode() { current_.reset(); }

  int size() const { return static_cast<int>(episodes_.size()); }
  const Episode& episode(int i) const { return episodes_[i]; }
  Episode& mutable_episode(int i) { return episodes_[i]; }
  const StepLayout& layout() const { return layout_; }
  int64_t total_steps() const;
  // Mean true return of the newest `n` episodes (0 when empty).
  double MeanRecentReturn(int n) const;

  // A segment of length H starting at `start` of episode i.
  Segment Extract(int episode_index, int64_t start, int64_t H) const;
  // A uniformly drawn episode (with replacement) and a uniform start in [0, max(0, T − H)].
  Segment Sample(Rng& rng, int64_t H, int* episode_index = nullptr, int64_t* start = nullptr) const;

  // Serialization for checkpoints.
  std::vector<uint8_t> Save() const;
  void Load(std::span<const uint8_t> data);

 private:
  StepLayout layout_;
  int capacity_;
  uint64_t next_id_ = 0;
  std::deque<Episode> episodes_;
  std::optional<Episode> current_;
};

}  // namespace seer
