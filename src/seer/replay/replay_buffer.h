// Replay buffer on preallocated tensors (DESIGN §4): observations kept as the env's bytes (uint8
// images stay uint8, 4× smaller than floats) and decoded per sampled batch; minibatches gathered
// with index_select; indices drawn from the run's seer::Rng. The reward column holds what the
// agent learns from (r̂ for preference methods, relabeled in batches after every reward update;
// the true reward otherwise); the true reward is kept beside it for diagnostics.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "seer/core/env.h"
#include "seer/core/rng.h"
#include "seer/replay/episode_store.h"

namespace seer {

struct ReplayBatch {
  torch::Tensor obs;        // [B, obs...] float
  torch::Tensor action;     // [B] int64 (discrete) or [B, act] float
  torch::Tensor reward;     // [B] float (r̂ or true reward)
  torch::Tensor next_obs;   // [B, obs...] float
  torch::Tensor not_done;   // [B] float: 0 after a terminal step (truncation is not terminal)
  torch::Tensor index;      // [B] int64 rows in the buffer
};

// Decodes observation byte rows [n, obs_bytes] to floats [n, obs_size] (uint8: byte / 255).
torch::Tensor DecodeObservations(const torch::Tensor& rows, const StepLayout& layout);

class ReplayBuffer {
 public:
  ReplayBuffer(const StepLayout& layout, int64_t capacity);

  // Appends one transition (s, a, r, s′, terminated); the oldest leaves when full.
  void Add(const uint8_t* obs, const Action& action, float reward, float true_reward,
           const uint8_t* next_obs, bool terminated);
  int64_t size() const { return size_; }
  int64_t capacity() const { return capacity_; }
  // Row of the newest transition (after Add), and of the one that leaves next when full.
  int64_t newest() const { return (next_ + capacity_ - 1) % capacity_; }

  ReplayBatch Sample(int64_t batch, Rng& rng) const;
  // `batch` rows drawn uniformly (the draws Sample makes), and a batch of given rows.
  torch::Tensor SampleRows(int64_t batch, Rng& rng) const;
  ReplayBatch Gather(const torch::Tensor& rows) const;

  // Rows whose reward is computed late (r̂ of new transitions, in blocks; issue 17). A pending row
  // holds reward 0 until ResolvePending writes it; pending rows are always the newest ones.
  // AddPending is Add with the reward left pending; Add itself refuses while rows are pending.
  void AddPending(const uint8_t* obs, const Action& action, float true_reward,
                  const uint8_t* next_obs, bool terminated);
  int64_t pending() const { return pending_; }
  // Whether any of `rows` is pending.
  bool AnyPending(const torch::Tensor& rows) const;
  // fn(first_row, obs_bytes, actions, n, out) over the pending rows (contiguous runs of rows,
  // oldest first), which then hold their rewards; returns those rows in the order they were
  // added.
  using RowsFn = std::function<void(int64_t, const uint8_t*, const float*, int64_t, float*)>;
  std::vector<int64_t> ResolvePending(const RowsFn& fn);

  // Replaces the reward column: fn(first_row, obs_bytes, actions, n, out) over the stored rows,
  // in chunks. No row may be pending (resolve them first: their owner accounts for them).
  void Relabel(const RowsFn& fn, int64_t chunk = 65536);

  // Raw stored observation rows (bytes) — kNN entropy and the graph read them.
  const torch::Tensor& obs_rows() const { return obs_; }
  const torch::Tensor& next_obs_rows() const { return next_obs_; }
  const torch::Tensor& actions() const { return act_; }
  const torch::Tensor& rewards() const { return reward_; }
  const StepLayout& layout() const { return layout_; }

  std::vector<uint8_t> Save() const;  // refuses while rows are pending
  void Load(std::span<const uint8_t> data);

 private:
  void Append(const uint8_t* obs, const Action& action, float reward, float true_reward,
              const uint8_t* next_obs, bool terminated);

  StepLayout layout_;
  int64_t capacity_;
  int64_t size_ = 0, next_ = 0;
  int64_t pending_ = 0;  // the newest rows whose reward is not written yet
  torch::Tensor obs_, next_obs_;  // [cap, obs_bytes] uint8
  torch::Tensor act_;             // [cap, act_size] float
  torch::Tensor reward_, true_reward_, not_done_;  // [cap] float
};

}  // namespace seer
