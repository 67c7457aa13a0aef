#include "seer/train/offline_data.h"

#include <algorithm>
#include <cstring>

#include "seer/core/error.h"
#include "seer/rl/td3bc.h"

namespace seer {

std::vector<double> ViewTrajectoryReturns(const data::TransitionStore& store) {
  std::vector<double> returns;
  double g = 0;
  for (int64_t i = 0; i < store.size; ++i) {
    g += store.reward(i);
    const bool last = i + 1 == store.size;
    const bool gap = !last && store.source_row[i + 1] != store.source_row[i] + 1;
    if (store.done(i) || gap || last) {
      returns.push_back(g);
      g = 0;
    }
  }
  return returns;
}

OfflineTransitions::OfflineTransitions(data::TransitionStore store, const OfflinePreprocessing& prep)
    : store_(std::move(store)) {
  if (store_.size == 0) throw Error("the dataset's qlearning view holds no transition");
  const int64_t n = store_.size, stride = store_.stride();
  float* v = store_.values.data();
  const std::vector<double> returns = ViewTrajectoryReturns(store_);
  trajectories_ = static_cast<int64_t>(returns.size());
  return_min_ = *std::min_element(returns.begin(), returns.end());
  return_max_ = *std::max_element(returns.begin(), returns.end());

  // Rewards: r · scale / (max G − min G) + shift.
  if (prep.normalize_reward) {
    if (!(return_max_ > return_min_)) {
      throw Error("reward normalisation: every trajectory of the dataset has the return " +
                  std::to_string(return_min_) + " (max − min must be positive)");
    }
    reward_factor_ = prep.reward_scale / (return_max_ - return_min_);
    reward_shift_ = prep.reward_shift;
    normalized_ = true;
    for (int64_t i = 0; i < n; ++i) {
      float& r = v[i * stride + store_.reward_offset()];
      r = PreparedReward(r);
    }
  }
  // Actions: clipped inside the open box, where a tanh policy's log-density is finite.
  if (prep.action_clip > 0) {
    const float hi = static_cast<float>(1.0 - prep.action_clip);
    for (int64_t i = 0; i < n; ++i) {
      float* a = v + i * stride + store_.action_offset();
      for (int d = 0; d < store_.act_dim; ++d) a[d] = std::clamp(a[d], -hi, hi);
    }
  }
  // States: the moments of the observations (s of each transition), applied to s and s′.
  if (prep.normalize_states) {
    StateMoments(v, n, store_.obs_dim, stride, prep.state_eps, &state_mean_, &state_denom_);
    for (int64_t i = 0; i < n; ++i) {
      NormalizeState(v + i * stride, store_.obs_dim, state_mean_, state_denom_);
      NormalizeState(v + i * stride + store_.next_observation_offset(), store_.obs_dim,
                     state_mean_, state_denom_);
    }
  }
  // FNV-1a over the prepared floats' bytes, 8 bytes at a time.
  uint64_t h = 1469598103934665603ull;
  const size_t bytes = store_.values.size() * sizeof(float);
  const auto* p = reinterpret_cast<const uint8_t*>(v);
  size_t i = 0;
  for (; i + 8 <= bytes; i += 8) {
    uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * 1099511628211ull;
  }
  for (; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  fingerprint_ = h;
  table_ = torch::from_blob(v, {n, stride}, torch::kFloat32);
}

ReplayBatch OfflineTransitions::Sample(int64_t batch, Rng& rng) const {
  auto rows = torch::empty({batch}, torch::kInt64);
  int64_t* r = rows.data_ptr<int64_t>();
  const auto n = static_cast<uint64_t>(store_.size);
  for (int64_t i = 0; i < batch; ++i) r[i] = static_cast<int64_t>(rng.Below(n));
  return Gather(rows);
}

ReplayBatch OfflineTransitions::Gather(const torch::Tensor& rows) const {
  const auto t = table_.index_select(0, rows);
  const int64_t s = store_.obs_dim, a = store_.act_dim;
  ReplayBatch b;
  b.obs = t.narrow(1, 0, s).contiguous();
  b.action = t.narrow(1, store_.action_offset(), a).contiguous();
  b.reward = t.select(1, store_.reward_offset()).contiguous();
  b.next_obs = t.narrow(1, store_.next_observation_offset(), s).contiguous();
  b.not_done = (1.0f - t.select(1, store_.done_offset())).contiguous();
  b.index = rows;
  return b;
}

}  // namespace seer
