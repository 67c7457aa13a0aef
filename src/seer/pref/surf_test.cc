// Tests for pref/surf and pref/surf_loss: pseudo-label selection at the threshold, the crop and
// the stored windows on hand-made segments, and SURF's training reducing to PEBBLE's.
#include "seer/pref/surf.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <cstring>

#include "seer/pref/reward_model.h"
#include "seer/pref/surf_loss.h"

namespace seer {
namespace {

TEST(SurfPseudoLabels, ConfidenceThreshold) {
  // P(σ1) = σ(d) for logits (d, 0): σ(5) = 0.99331, σ(4) = 0.98201, σ(0) = 0.5.
  const auto logits = torch::tensor({5.0f, 0.0f, 4.0f, 0.0f, 0.0f, 5.0f, 0.0f, 0.0f}).view({4, 2});
  const auto p = SelectPseudoLabels(logits, 0.99);
  EXPECT_EQ(p.labels[0].item<int64_t>(), 0);
  EXPECT_EQ(p.labels[2].item<int64_t>(), 1);  // σ2 preferred
  EXPECT_EQ(p.mask[0].item<float>(), 1.0f);   // 0.9933 ≥ 0.99
  EXPECT_EQ(p.mask[1].item<float>(), 0.0f);   // 0.9820 < 0.99
  EXPECT_EQ(p.mask[2].item<float>(), 1.0f);
  EXPECT_EQ(p.mask[3].item<float>(), 0.0f);   // 0.5
  // Exactly at the threshold counts (≥): P = 0.5 at τ = 0.5.
  EXPECT_EQ(SelectPseudoLabels(logits, 0.5).mask[3].item<float>(), 1.0f);
  // Above σ(5) = 0.99331 no pair is confident enough.
  EXPECT_EQ(SelectPseudoLabels(logits, 0.9934).mask.sum().item<float>(), 0.0f);
  // No gradient reaches the pseudo-labels.
  const auto x = logits.clone().requires_grad_(true);
  EXPECT_FALSE(SelectPseudoLabels(x, 0.99).mask.requires_grad());
}

TEST(SurfPseudoLabels, UnlabeledLossHandComputed) {
  // Pair 0 accepted with label 0: CE = log(1 + e^-5) = 0.0067153; pair 1 rejected. Mean over the
  // batch of 2, times λ_u = 2.
  const auto logits = torch::tensor({5.0f, 0.0f, 4.0f, 0.0f}).view({2, 2});
  const auto p = SelectPseudoLabels(logits, 0.99);
  EXPECT_NEAR(UnlabeledLoss(logits, p, 2.0).item<double>(), 2.0 * std::log1p(std::exp(-5.0)) / 2,
              1e-6);
  // Cropped logits may disagree with the pseudo-label: (0, 3) against label 0.
  const auto cropped = torch::tensor({0.0f, 3.0f, 1.0f, 1.0f}).view({2, 2});
  EXPECT_NEAR(UnlabeledLoss(cropped, p, 1.0).item<double>(), std::log1p(std::exp(3.0)) / 2, 1e-5);
}

TEST(SurfCrop, MaskOnHandMadeCrops) {
  CropDraw a;
  a.length = 3;
  a.start[0] = 0;
  a.start[1] = 4;
  const auto m = CropMask({a}, 7);
  const std::vector<float> first = {1, 1, 1, 0, 0, 0, 0}, second = {0, 0, 0, 0, 1, 1, 1};
  for (int k = 0; k < 7; ++k) {
    EXPECT_EQ(m[0][0][k].item<float>(), first[k]) << k;
    EXPECT_EQ(m[0][1][k].item<float>(), second[k]) << k;
  }
  // Masked sums over the crop of hand-made per-step rewards r_k = k.
  const auto r = torch::arange(7, torch::kFloat32).view({1, 1, 7}).expand({1, 2, 7});
  const auto sums = (r * m).sum(2);
  EXPECT_EQ(sums[0][0].item<float>(), 0 + 1 + 2);
  EXPECT_EQ(sums[0][1].item<float>(), 4 + 5 + 6);
}

TEST(SurfCrop, LengthSharedStartsInsideTheWindow) {
  Rng rng(3);
  int64_t lo = 1000, hi = 0, max_start = 0;
  bool starts_differ = false;
  for (int i = 0; i < 5000; ++i) {
    const CropDraw c = DrawCrop(50, 5, 5, rng);
    lo = std::min(lo, c.length);
    hi = std::max(hi, c.length);
    for (int s = 0; s < 2; ++s) {
      ASSERT_GE(c.start[s], 0);
      ASSERT_LE(c.start[s] + c.length, 60);
      max_start = std::max(max_start, c.start[s]);
    }
    starts_differ |= c.start[0] != c.start[1];
  }
  EXPECT_EQ(lo, 45);
  EXPECT_EQ(hi, 55);
  EXPECT_EQ(max_start, 15);  // 60 − 45
  EXPECT_TRUE(starts_differ);
  // No crop, no window: the whole segment.
  const CropDraw c = DrawCrop(50, 0, 0, rng);
  EXPECT_EQ(c.length, 50);
  EXPECT_EQ(c.start[0], 0);
  EXPECT_EQ(c.start[1], 0);
  EXPECT_EQ(SurfIterations(50, 100, 128), 40);  // ceil(5000 / 128)
  EXPECT_EQ(SurfIterations(1, 128, 128), 1);
}

TEST(SurfWindow, PaddedAtEpisodeEdges) {
  EpisodeStore store(StepLayout{.obs_size = 1, .act_size = 1}, 10);
  store.BeginEpisode(0, {});
  for (int t = 0; t < 20; ++t) {
    const float s = static_cast<float>(t);
    const float a = 10.0f + t;
    store.AddStep(ObsView{DType::kFloat32, &s, nullptr, 1},
                  Action::Continuous(std::span<const float>(&a, 1)), 100 + t);
  }
  store.EndEpisode();
  const auto at = [](const Segment& w, int64_t k) {
    float v;
    std::memcpy(&v, w.obs.data() + 4 * k, 4);
    return v;
  };
  // A segment at the start: the 2 steps before it are padding.
  Segment w = ExtractWindow(store, store.Extract(0, 0, 5), 2);
  ASSERT_EQ(w.length, 9);
  EXPECT_EQ(w.start, -2);
  EXPECT_EQ(w.mask, (std::vector<float>{0, 0, 1, 1, 1, 1, 1, 1, 1}));
  EXPECT_EQ(at(w, 2), 0.0f);
  EXPECT_EQ(w.act[2], 10.0f);
  EXPECT_EQ(w.reward[8], 106.0f);
  // In the middle: all real, the central segment at offset 2.
  w = ExtractWindow(store, store.Extract(0, 7, 5), 2);
  EXPECT_EQ(w.valid_steps(), 9);
  EXPECT_EQ(at(w, 0), 5.0f);
  EXPECT_EQ(at(w, 2), 7.0f);
  // At the end: the 2 steps after it are padding.
  w = ExtractWindow(store, store.Extract(0, 15, 5), 2);
  EXPECT_EQ(w.mask, (std::vector<float>{1, 1, 1, 1, 1, 1, 1, 0, 0}));
  EXPECT_EQ(at(w, 6), 19.0f);
  EXPECT_EQ(at(w, 7), 0.0f);
  // Window 0 is the segment itself.
  const Segment s = store.Extract(0, 3, 5);
  w = ExtractWindow(store, s, 0);
  EXPECT_EQ(w.obs, s.obs);
  EXPECT_EQ(w.mask, s.mask);
}

// A small random labelled dataset (continuous steps).
PreferenceDataset RandomDataset(const StepLayout& l, int64_t H, int n, uint64_t seed) {
  PreferenceDataset d(l, H);
  Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    SegmentPair p;
    for (Segment* s : {&p.first, &p.second}) {
      s->length = H;
      std::vector<float> obs(H * l.obs_size);
      for (auto& x : obs) x = static_cast<float>(rng.Uniform(-1, 1));
      s->obs.resize(obs.size() * 4);
      std::memcpy(s->obs.data(), obs.data(), s->obs.size());
      s->act.resize(H * l.act_size);
      for (auto& x : s->act) x = static_cast<float>(rng.Uniform(-1, 1));
      s->reward.assign(H, 0.0f);
      s->mask.assign(H, 1.0f);
    }
    d.Add(p, rng.Below(2) ? Label::kFirst : Label::kSecond);
  }
  return d;
}

TEST(SurfTraining, NoCropNoUnlabeledLossIsPebble) {
  const StepLayout l{.obs_size = 3, .act_size = 2};
  const auto data = RandomDataset(l, 6, 40, 1);
  const auto unlabeled = RandomDataset(l, 6, 30, 2);
  RewardModelConfig c;
  c.hidden = 16;
  c.batch = 16;
  c.max_epochs = 5;
  Rng init_a(7), init_b(7), rng_a(8), rng_b(8), aug(9);
  RewardEnsemble pebble(l, {3}, c, init_a);
  const RewardTrainStats pa = pebble.Train(data, rng_a);
  c.surf.enabled = true;
  c.surf.window = 0;
  c.surf.crop = 0;
  c.surf.lambda_u = 0;
  c.surf.fixed_iterations = false;
  RewardEnsemble surf(l, {3}, c, init_b);
  const RewardTrainStats sa = surf.Train(data, rng_b, &unlabeled, &aug);
  EXPECT_EQ(pa.epochs, sa.epochs);
  EXPECT_EQ(pa.loss, sa.loss);
  // The same networks: the same predictions, bit for bit, on every stored step.
  const int64_t steps = data.size() * 2 * 6;
  std::vector<float> ra(steps * c.members), rb(steps * c.members);
  pebble.PredictMembers(data.obs_data().data(), data.act_data().data(), steps, ra.data());
  surf.PredictMembers(data.obs_data().data(), data.act_data().data(), steps, rb.data());
  EXPECT_EQ(ra, rb);
  EXPECT_EQ(rng_a.state(), rng_b.state());
  EXPECT_EQ(sa.crop_length, 6.0);
  EXPECT_GE(sa.pseudo_accept, 0.0);
  // With λ_u > 0 and cropping the model differs, and every step of the fixed count is taken.
  c.surf.lambda_u = 1;
  c.surf.window = 1;
  c.surf.crop = 1;
  c.surf.fixed_iterations = true;
  c.surf.threshold = 0.5;  // accept every pseudo-label
  Rng init_c(7), rng_c(8);
  const auto windows = RandomDataset(l, 8, 40, 1), unl8 = RandomDataset(l, 8, 30, 2);
  RewardEnsemble full(l, {3}, c, init_c);
  const RewardTrainStats fa = full.Train(windows, rng_c, &unl8, &aug);
  EXPECT_EQ(fa.iterations, SurfIterations(5, 40, 16));
  EXPECT_DOUBLE_EQ(fa.pseudo_accept, 1.0);
  EXPECT_GE(fa.crop_length, 5.0);
  EXPECT_LE(fa.crop_length, 7.0);
  EXPECT_TRUE(std::isfinite(fa.loss));
}

}  // namespace
}  // namespace seer
