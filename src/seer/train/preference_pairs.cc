#include "seer/train/preference_pairs.h"

#include <algorithm>
#include <string>
#include <tuple>
#include <utility>

#include "seer/core/error.h"

namespace seer {

float IplTarget(Label label) {
  switch (label) {
    case Label::kSecond: return 1.0f;
    case Label::kFirst: return 0.0f;
    case Label::kEqual: return 0.5f;
    default: break;
  }
  throw Error("an offline label must be first, second or equal");
}

OfflinePairSampler::OfflinePairSampler(std::vector<data::OfflinePair> pairs, int64_t H, int64_t T)
    : pairs_(std::move(pairs)), H_(H), T_(T) {
  if (pairs_.empty()) throw Error("config key 'labels': no labelled pair to train on");
  if (T_ < 1 || T_ > H_) {
    throw Error("config key 'ipl.feedback_steps': " + std::to_string(T_) +
                " steps per window, but the label file's segments have " + std::to_string(H_) +
                " (choose 1.." + std::to_string(H_) + ")");
  }
}

PreferenceBatch OfflinePairSampler::Sample(const OfflineTransitions& data, int64_t P,
                                           Rng& rng) const {
  std::vector<int64_t> which(P), offsets(P);
  const uint64_t n = pairs_.size(), span = static_cast<uint64_t>(H_ - T_ + 1);
  for (int64_t i = 0; i < P; ++i) {
    which[i] = static_cast<int64_t>(rng.Below(n));
    offsets[i] = static_cast<int64_t>(rng.Below(span));
  }
  return Build(data, which, offsets, T_);
}

PreferenceBatch OfflinePairSampler::All(const OfflineTransitions& data) const {
  std::vector<int64_t> which(pairs_.size()), offsets(pairs_.size(), 0);
  for (size_t i = 0; i < which.size(); ++i) which[i] = static_cast<int64_t>(i);
  return Build(data, which, offsets, H_);
}

PreferenceBatch OfflinePairSampler::Build(const OfflineTransitions& data,
                                          const std::vector<int64_t>& which,
                                          const std::vector<int64_t>& offsets, int64_t T) const {
  // The rows of σ1's windows, then σ2's: one gather, then [2, P, T, ·].
  const int64_t P = static_cast<int64_t>(which.size());
  std::vector<int64_t> rows(2 * P * T);
  std::vector<float> label(P);
  for (int64_t i = 0; i < P; ++i) {
    const data::OfflinePair& p = pairs_[which[i]];
    for (int64_t t = 0; t < T; ++t) {
      rows[i * T + t] = p.start_1 + offsets[i] + t;
      rows[(P + i) * T + t] = p.start_2 + offsets[i] + t;
    }
    label[i] = IplTarget(p.label);
  }
  SEER_CHECK(rows.empty() || (*std::max_element(rows.begin(), rows.end()) < data.size()))
      << "a labelled segment lies past the prepared dataset";
  const auto index = torch::from_blob(rows.data(), {static_cast<int64_t>(rows.size())},
                                      torch::kInt64).clone();
  const ReplayBatch b = data.Gather(index);
  const auto split = [&](const torch::Tensor& x, bool per_step_vector) {
    auto y = per_step_vector ? x.reshape({2, P, T, x.size(-1)}) : x.reshape({2, P, T});
    return std::pair{y[0].contiguous(), y[1].contiguous()};
  };
  PreferenceBatch out;
  std::tie(out.obs1, out.obs2) = split(b.obs, true);
  std::tie(out.act1, out.act2) = split(b.action, true);
  std::tie(out.next_obs1, out.next_obs2) = split(b.next_obs, true);
  std::tie(out.not_done1, out.not_done2) = split(b.not_done, false);
  out.label = torch::from_blob(label.data(), {P}, torch::kFloat32).clone();
  return out;
}

}  // namespace seer
