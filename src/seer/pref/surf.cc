#include "seer/pref/surf.h"

#include <algorithm>
#include <cstring>

#include "seer/core/error.h"

namespace seer {

Segment ExtractWindow(const EpisodeStore& store, const Segment& central, int64_t window) {
  SEER_CHECK(store.size() > 0 && window >= 0) << "ExtractWindow: empty store or negative window";
  const uint64_t first_id = store.episode(0).id;
  SEER_CHECK(central.episode_id >= first_id &&
             central.episode_id - first_id < static_cast<uint64_t>(store.size()))
      << "ExtractWindow: the segment's episode left the store";
  const Episode& e = store.episode(static_cast<int>(central.episode_id - first_id));
  const StepLayout& l = store.layout();
  const int64_t W = central.length + 2 * window, ob = l.obs_bytes(), as = l.act_size;
  Segment s;
  s.episode_id = e.id;
  s.start = central.start - window;  // may be negative: the first steps are padding
  s.length = W;
  s.obs.assign(W * ob, 0);
  s.act.assign(W * as, 0.0f);
  s.reward.assign(W, 0.0f);
  s.mask.assign(W, 0.0f);
  for (int64_t k = 0; k < W; ++k) {
    const int64_t t = s.start + k;
    if (t < 0 || t >= e.length) continue;
    std::memcpy(s.obs.data() + k * ob, e.obs.data() + t * ob, ob);
    std::memcpy(s.act.data() + k * as, e.act.data() + t * as, as * sizeof(float));
    s.reward[k] = e.reward[t];
    s.mask[k] = 1.0f;
  }
  return s;
}

std::vector<SegmentPair> DrawUnlabeledPairs(const EpisodeStore& store, int64_t n, int64_t H,
                                            int64_t window, Rng& rng) {
  std::vector<SegmentPair> pairs(n);
  for (auto& p : pairs) p.first = ExtractWindow(store, store.Sample(rng, H), window);
  for (auto& p : pairs) p.second = ExtractWindow(store, store.Sample(rng, H), window);
  return pairs;
}

CropDraw DrawCrop(int64_t H, int64_t window, int64_t crop, Rng& rng) {
  const int64_t W = H + 2 * window;
  CropDraw c;
  c.length = std::clamp<int64_t>(rng.IntInclusive(H - crop, H + crop), 1, W);
  for (int side = 0; side < 2; ++side) c.start[side] = rng.IntInclusive(0, W - c.length);
  return c;
}

int64_t SurfIterations(int64_t reward_update, int64_t labels, int64_t batch) {
  SEER_CHECK(batch > 0) << "SurfIterations: batch must be positive";
  return (reward_update * labels + batch - 1) / batch;
}

}  // namespace seer
