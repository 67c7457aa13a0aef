// Tests for pref/sequence_reward: PT's schedule, the attention masks and weights on hand-made
// inputs, causality and padding through whole models, windowed relabelling, determinism,
// save/load, and learning a synthetic non-Markovian preference (with a Markovian MLP and
// shuffled labels as negative controls).
#include "seer/pref/sequence_reward.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "seer/core/error.h"
#include "seer/nn/runtime.h"
#include "seer/pref/dataset.h"
#include "seer/pref/reward_model.h"

namespace seer {
namespace {

// ---- Pure functions ---------------------------------------------------------------------------

TEST(WarmupCosineLr, HandComputedValues) {
  // total 100, warm-up 10 steps, lr 1e-4 → peak 1e-3.
  EXPECT_DOUBLE_EQ(WarmupCosineLr(0, 100, 1e-4, 10, 0.1), 1e-4);
  EXPECT_NEAR(WarmupCosineLr(5, 100, 1e-4, 10, 0.1), 5.5e-4, 1e-12);   // halfway up
  EXPECT_NEAR(WarmupCosineLr(10, 100, 1e-4, 10, 0.1), 1e-3, 1e-12);    // the peak
  EXPECT_NEAR(WarmupCosineLr(55, 100, 1e-4, 10, 0.1), 5.5e-4, 1e-12);  // cosine halfway down
  EXPECT_NEAR(WarmupCosineLr(99, 100, 1e-4, 10, 0.1),
              1e-4 + 9e-4 * 0.5 * (1 + std::cos(M_PI * 89.0 / 90.0)), 1e-12);
  EXPECT_DOUBLE_EQ(WarmupCosineLr(100, 100, 1e-4, 10, 0.1), 1e-4);
  EXPECT_DOUBLE_EQ(WarmupCosineLr(500, 100, 1e-4, 10, 0.1), 1e-4);
}

TEST(AttentionMask, CausalAndPadding) {
  // One sequence of 4 whose first step is padding.
  const auto valid = torch::tensor({0, 1, 1, 1}, torch::kBool).view({1, 4});
  const auto m = AttentionMask(valid).to(torch::kInt).squeeze(0);
  const int expected[4][4] = {{1, 0, 0, 0},  // the padded query: only itself
                              {0, 1, 0, 0},  // key 0 is padding, keys 2, 3 the future
                              {0, 1, 1, 0},
                              {0, 1, 1, 1}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) EXPECT_EQ(m[i][j].item<int>(), expected[i][j]) << i << "," << j;
  }
}

TEST(AttentionMask, PaddingOnly) {
  // The preference attention's mask (PT's: not causal): every real query sees every real key.
  const auto valid = torch::tensor({0, 1, 1, 1}, torch::kBool).view({1, 4});
  const auto m = AttentionMask(valid, /*causal=*/false).to(torch::kInt).squeeze(0);
  const int expected[4][4] = {{1, 0, 0, 0}, {0, 1, 1, 1}, {0, 1, 1, 1}, {0, 1, 1, 1}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) EXPECT_EQ(m[i][j].item<int>(), expected[i][j]) << i << "," << j;
  }
}

TEST(MaskedSoftmax, DisallowedKeysGetExactlyZero) {
  const auto valid = torch::tensor({0, 0, 1, 1, 1}, torch::kBool).view({1, 5});
  const auto allowed = AttentionMask(valid);
  const auto scores =
      torch::tensor({3.0f, -1.0f, 2.0f, 0.5f, 7.0f}).view({1, 1, 5}).expand({1, 5, 5});
  const auto w = MaskedSoftmax(scores, allowed);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      if (!allowed[0][i][j].item<bool>()) {
        EXPECT_EQ(w[0][i][j].item<float>(), 0.0f);
      }
    }
    EXPECT_NEAR(w[0][i].sum().item<float>(), 1.0f, 1e-6);
  }
  // Row 3 (query 3) over keys 2, 3: softmax(2, 0.5).
  EXPECT_NEAR(w[0][3][2].item<float>(), 1 / (1 + std::exp(-1.5f)), 1e-6);
  // The step weights of the real queries sum to 1, and padded keys get none.
  const auto sw = StepWeights(w, valid);
  EXPECT_NEAR(sw.sum().item<float>(), 1.0f, 1e-6);
  EXPECT_EQ(sw[0][0].item<float>(), 0.0f);
  EXPECT_EQ(sw[0][1].item<float>(), 0.0f);
  // Hand-computed: w_4 = α_{4,4} / 3 (only query 4 sees key 4).
  EXPECT_NEAR(sw[0][4].item<float>(), w[0][4][4].item<float>() / 3, 1e-7);
}

// ---- Whole models on hand-made inputs ---------------------------------------------------------

constexpr int64_t kObs = 5, kAct = 2;

SequenceRewardConfig SmallPt(bool weighted_sum) {
  SequenceRewardConfig c;
  c.net = SequenceNet::kTransformer;
  c.embd = 16;
  c.heads = 2;
  c.layers = 2;
  c.pref_attn_embd = 8;
  c.weighted_sum = weighted_sum;
  c.seq_len = 6;
  return c;
}

SequenceRewardConfig SmallLstm() {
  SequenceRewardConfig c;
  c.net = SequenceNet::kLstm;
  c.embd =
      32;  // head 16, 8, 8: at 12 (3 units) Flax's zero biases leave the last ReLUs often all off
  c.seq_len = 6;
  return c;
}

SequenceBatch RandomBatch(int64_t n, int64_t L, uint64_t seed) {
  SequenceBatch b(n, L, kObs, kAct);
  Rng rng(seed);
  for (auto& x : b.obs) x = static_cast<float>(rng.Normal());
  for (auto& x : b.act) x = static_cast<float>(rng.Uniform(-1, 1));
  for (int64_t i = 0; i < n; ++i) {
    for (int64_t t = 0; t < L; ++t) b.timestep[i * L + t] = 3 + t;
  }
  return b;
}

// Every configuration the mask tests run through.
std::vector<SequenceRewardConfig> AllConfigs() {
  return {SmallPt(false), SmallPt(true), SmallLstm()};
}

TEST(SequenceRewardModel, FutureStepsDoNotChangeEarlierOutputs) {
  for (const auto& config : AllConfigs()) {
    Rng init(1);
    const SequenceRewardModel model(kObs, kAct, config, init);
    const int64_t L = 7, cut = 3;
    SequenceBatch a = RandomBatch(2, L, 5), b = a;
    for (int64_t i = 0; i < 2; ++i) {  // steps cut.. differ
      for (int64_t t = cut; t < L; ++t) {
        for (int64_t d = 0; d < kObs; ++d) b.obs_row(i, t)[d] += 1.5f;
        b.act_row(i, t)[0] = -b.act_row(i, t)[0];
      }
    }
    const auto oa = model.Evaluate(a), ob = model.Evaluate(b);
    for (int64_t i = 0; i < 2; ++i) {
      for (int64_t t = 0; t < cut; ++t) {
        EXPECT_EQ(oa.step[i * L + t], ob.step[i * L + t]) << SequenceNetName(config.net) << t;
      }
      EXPECT_NE(oa.step[i * L + L - 1], ob.step[i * L + L - 1]);
    }
    if (config.net != SequenceNet::kTransformer) continue;
    // The token attention: no query attends to a later token.
    const int64_t T = 2 * L, h = oa.heads;
    ASSERT_EQ(static_cast<int64_t>(oa.attention.size()), 2 * h * T * T);
    for (int64_t i = 0; i < 2 * h; ++i) {
      for (int64_t q = 0; q < T; ++q) {
        double row = 0;
        for (int64_t k = 0; k < T; ++k) {
          const float w = oa.attention[(i * T + q) * T + k];
          if (k > q) {
            EXPECT_EQ(w, 0.0f);
          }
          row += w;
        }
        EXPECT_NEAR(row, 1.0, 1e-6);
      }
    }
  }
}

TEST(SequenceRewardModel, PaddedStepsDoNotChangeRealOutputs) {
  for (const auto& config : AllConfigs()) {
    Rng init(2);
    const SequenceRewardModel model(kObs, kAct, config, init);
    const int64_t L = 6, pad = 2;
    SequenceBatch a = RandomBatch(1, L, 8);
    for (int64_t t = 0; t < pad; ++t) {  // zero-padded, masked
      a.mask[t] = 0;
      a.timestep[t] = 0;
      std::fill_n(a.obs_row(0, t), kObs, 0.0f);
      std::fill_n(a.act_row(0, t), kAct, 0.0f);
    }
    SequenceBatch b = a;
    for (int64_t t = 0; t < pad; ++t) {  // garbage in the padding
      for (int64_t d = 0; d < kObs; ++d) b.obs_row(0, t)[d] = 9.0f - d;
      b.act_row(0, t)[1] = 0.7f;
      b.timestep[t] = 40;
    }
    // The same real steps without any padding.
    SequenceBatch c(1, L - pad, kObs, kAct);
    std::copy(a.obs.begin() + pad * kObs, a.obs.end(), c.obs.begin());
    std::copy(a.act.begin() + pad * kAct, a.act.end(), c.act.begin());
    std::copy(a.timestep.begin() + pad, a.timestep.end(), c.timestep.begin());
    const auto oa = model.Evaluate(a), ob = model.Evaluate(b), oc = model.Evaluate(c);
    const char* name = SequenceNetName(config.net);
    for (int64_t t = pad; t < L; ++t) {
      EXPECT_EQ(oa.step[t], ob.step[t]) << name << " step " << t;
      EXPECT_NEAR(oa.step[t], oc.step[t - pad], 1e-5) << name << " step " << t;
    }
    for (int64_t t = 0; t < pad; ++t) EXPECT_EQ(oa.step[t], 0.0f);
    EXPECT_EQ(oa.score[0], ob.score[0]) << name;
    EXPECT_NEAR(oa.score[0], oc.score[0], 1e-5) << name;
    // The score is the weighted sum of the step outputs' source: the weights sum to 1 (PT; the
    // LSTM's are 1 per real step) and padded steps weigh nothing.
    double wsum = 0;
    for (int64_t t = 0; t < L; ++t) wsum += oa.weight[t];
    for (int64_t t = 0; t < pad; ++t) EXPECT_EQ(oa.weight[t], 0.0f);
    if (config.net == SequenceNet::kLstm) {
      EXPECT_EQ(wsum, L - pad);
      double s = 0;
      for (int64_t t = 0; t < L; ++t) s += oa.step[t];
      EXPECT_NEAR(oa.score[0], s, 1e-5);  // the sum of the per-step outputs
      continue;
    }
    EXPECT_NEAR(wsum, 1.0, 1e-6) << name;
    // S = Σ_t w_t r̂_t (the weighted sum) or the mean of y_t (w_t = 1/n).
    double weighted = 0;
    for (int64_t t = pad; t < L; ++t) weighted += oa.weight[t] * oa.step[t];
    EXPECT_NEAR(oa.score[0], weighted, 1e-6) << name;
    // No real query token attends to a padded token.
    const int64_t T = 2 * L;
    for (int64_t hq = 0; hq < oa.heads; ++hq) {
      for (int64_t q = 2 * pad; q < T; ++q) {
        for (int64_t k = 0; k < 2 * pad; ++k) {
          EXPECT_EQ(oa.attention[(hq * T + q) * T + k], 0.0f);
        }
      }
    }
    if (!config.weighted_sum) continue;
    // The preference attention: not causal (PT's), padded keys excluded, rows summing to 1.
    ASSERT_EQ(static_cast<int64_t>(oa.pref_attention.size()), L * L);
    for (int64_t i = pad; i < L; ++i) {
      double row = 0;
      for (int64_t t = 0; t < L; ++t) {
        const float w = oa.pref_attention[i * L + t];
        if (t < pad) {
          EXPECT_EQ(w, 0.0f);
        } else {
          EXPECT_GT(w, 0.0f) << "query " << i << " key " << t;  // later keys too
        }
        row += w;
      }
      EXPECT_NEAR(row, 1.0, 1e-6);
    }
  }
}

TEST(SequenceRewardModel, PreferenceAttentionWeightsSumToOne) {
  Rng init(3);
  const SequenceRewardModel model(kObs, kAct, SmallPt(true), init);
  const SequenceBatch b = RandomBatch(16, 9, 4);
  const auto o = model.Evaluate(b);
  for (int64_t i = 0; i < b.n; ++i) {
    double s = 0;
    for (int64_t t = 0; t < b.length; ++t) s += o.weight[i * b.length + t];
    EXPECT_NEAR(s, 1.0, 1e-6) << "segment " << i;
  }
}

TEST(SequenceRewardModel, WindowedRewardsAreTheLastOutputsOfPaddedWindows) {
  for (const auto& config : AllConfigs()) {
    Rng init(4);
    const SequenceRewardModel model(kObs, kAct, config, init);
    const int64_t T = 11;
    const SequenceBatch traj = RandomBatch(1, T, 9);
    const auto r = model.WindowedRewards(traj.obs.data(), traj.act.data(), T);
    ASSERT_EQ(static_cast<int64_t>(r.size()), T);
    const int64_t W = config.seq_len;
    for (int64_t t = 0; t < T; ++t) {
      // PT's window: zeros, mask 0 and timestep 0 before the trajectory's start; the real steps'
      // timesteps 1, 2, … whatever the window's place in the trajectory.
      SequenceBatch w(1, W, kObs, kAct);
      int64_t place = 0;
      for (int64_t j = 0; j < W; ++j) {
        const int64_t k = t - (W - 1) + j;
        if (k < 0) {
          w.mask[j] = 0;
          continue;
        }
        std::memcpy(w.obs_row(0, j), traj.obs.data() + k * kObs, kObs * sizeof(float));
        std::memcpy(w.act_row(0, j), traj.act.data() + k * kAct, kAct * sizeof(float));
        w.timestep[j] = ++place;
      }
      const SequenceBatch mine = model.Window(traj.obs.data(), traj.act.data(), T, t);
      EXPECT_EQ(mine.obs, w.obs);
      EXPECT_EQ(mine.act, w.act);
      EXPECT_EQ(mine.mask, w.mask);
      EXPECT_EQ(mine.timestep, w.timestep);
      const auto o = model.Evaluate(w);
      // A one-window forward pass against one of 11 windows: BLAS may round differently.
      EXPECT_NEAR(r[t], o.step[W - 1], 1e-5) << SequenceNetName(config.net) << " t " << t;
    }
  }
}

// The relabelling runs PT's last block at each window's last state token only: the same values
// as the full pass up to float rounding, at 1 and 2 layers, with and without the preference
// attention, over enough steps for several blocks of windows.
TEST(SequenceRewardModel, WindowedRewardsEqualTheFullPass) {
  for (int layers : {1, 2}) {
    for (bool weighted_sum : {false, true}) {
      SequenceRewardConfig config = SmallPt(weighted_sum);
      config.layers = layers;
      config.seq_len = 25;
      Rng init(5);
      const SequenceRewardModel model(kObs, kAct, config, init);
      const int64_t T = 600;
      const SequenceBatch traj = RandomBatch(1, T, 11);
      const auto fast = model.WindowedRewards(traj.obs.data(), traj.act.data(), T);
      const auto full = model.FullPassRewards(traj.obs.data(), traj.act.data(), T);
      ASSERT_EQ(fast.size(), full.size());
      double scale = 0;
      for (float x : full) scale = std::max(scale, std::fabs(static_cast<double>(x)));
      ASSERT_GT(scale, 0);
      for (int64_t t = 0; t < T; ++t) {
        EXPECT_NEAR(fast[t], full[t], 1e-5 * scale)
            << "layers " << layers << " weighted_sum " << weighted_sum << " t " << t;
      }
    }
  }
}

// ---- A synthetic non-Markovian preference -----------------------------------------------------
//
// Every segment of H steps holds exactly one "event" step (feature 0 = 1) and one "pulse" step
// (feature 1 = 1) at two distinct uniform places; every other feature of every step is i.i.d.
// N(0, 1) noise (observation features 2..4, both action features). A segment is good when its
// pulse comes after its event, and every pair holds one good and one bad segment (sides drawn
// uniformly); the label prefers the good one. The features carry no time and no history, and the
// sequences are given timestep 0 at every step (so PT's timestep embedding says nothing either).
//
// Why no Markovian reward explains it: Σ_t r(s_t, a_t) is invariant under reordering the steps,
// and a bad segment is distributed exactly as a good one with its event and pulse steps swapped
// in place (the two places are an unordered uniform pair, the features i.i.d. given the step's
// kind). So for any r the good and the bad segment's sums are exchangeable and a Markovian model
// prefers the good one with probability 1/2 (ties aside): its expected held-out accuracy is 0.5.
// (With timesteps a time-dependent r(s, t) = t · (pulse − event) would explain it, which is why
// the timesteps are all 0 here.) The sequence models must use the order: the LSTM can carry "an
// event has happened" in its state, PT's causal attention can look back from the pulse for it.
constexpr int64_t kH = 10;  // segment length
constexpr int64_t kTrainPairs = 1000, kValPairs = 200, kTestPairs = 400;

void FillSegment(SequenceBatch& b, int64_t row, bool good, Rng& rng) {
  for (int64_t t = 0; t < kH; ++t) {
    float* s = b.obs_row(row, t);
    s[0] = s[1] = 0.0f;
    for (int64_t d = 2; d < kObs; ++d) s[d] = static_cast<float>(rng.Normal());
    for (int64_t d = 0; d < kAct; ++d) b.act_row(row, t)[d] = static_cast<float>(rng.Normal());
  }
  int64_t first = rng.Below(kH), second = rng.Below(kH - 1);
  if (second >= first) ++second;
  if (first > second) std::swap(first, second);
  // Good: event first, then the pulse; bad: the pulse first.
  b.obs_row(row, good ? first : second)[0] = 1.0f;
  b.obs_row(row, good ? second : first)[1] = 1.0f;
}

SequencePairs MakePairs(int64_t n, Rng& rng) {
  SequencePairs p;
  p.segments = SequenceBatch(2 * n, kH, kObs, kAct);  // timesteps all 0, masks all 1
  for (int64_t i = 0; i < n; ++i) {
    const bool first_good = rng.Below(2) == 0;
    FillSegment(p.segments, 2 * i, first_good, rng);
    FillSegment(p.segments, 2 * i + 1, !first_good, rng);
    p.labels.push_back(first_good ? Label::kFirst : Label::kSecond);
  }
  return p;
}

// The negative control's labels: a permutation of the true labels (the same counts), redrawn
// until exactly half of the pairs keep their true preference. A plain permutation leaves the
// shuffled labels agreeing with the truth on a Binomial(n, ½) share (±1.6 % for 1000 pairs), and
// a model that can represent the true rule follows that residue: in the first run seed 1's
// training labels agreed on 51.4 % and PT reached 0.605 on the test pairs. With exactly half the
// true rule explains the shuffled labels no better than its negation, so what the control can
// still find is leakage, not the rule.
void ShuffleLabels(SequencePairs& p, const std::vector<Label>& truth, Rng& rng) {
  const int64_t n = p.size();
  for (;;) {
    p.labels = truth;
    for (int64_t i = n - 1; i > 0; --i) std::swap(p.labels[i], p.labels[rng.Below(i + 1)]);
    int64_t agree = 0;
    for (int64_t i = 0; i < n; ++i) agree += p.labels[i] == truth[i];
    if (2 * agree == n) return;
  }
}

struct Task {
  SequencePairs train, validation, test;
};

Task MakeTask(uint64_t seed) {
  Rng rng = Rng(seed).Derive("synthetic-pairs");
  Task t;
  t.train = MakePairs(kTrainPairs, rng);
  t.validation = MakePairs(kValPairs, rng);
  t.test = MakePairs(kTestPairs, rng);
  return t;
}

// Small models for the test (PT's own widths — 256, 4 heads — cost far more than the test's
// budget on one core): PT 32 wide, 2 heads, 1 layer, dropout 0.1; LSTM at E = 64 (its LSTM 32
// wide). The base learning
// rate is 3e-4 (peak 3e-3 on PT's schedule) instead of PT's 1e-4, batch 64, at most 60 epochs,
// patience 10.
SequenceRewardConfig TestConfig(SequenceNet net) {
  SequenceRewardConfig c;
  c.net = net;
  c.embd = 32;
  c.heads = 2;
  c.layers = 1;
  c.dropout = 0.1;
  c.pref_attn_embd = 16;
  if (net == SequenceNet::kLstm) c.embd = 64;  // an LSTM of 32 (E/2)
  c.lr = 3e-4;
  c.batch = 64;
  c.max_epochs = 60;
  c.patience = 10;
  return c;
}

struct Trained {
  double accuracy = 0;  // on the test pairs (true labels)
  SequenceTrainStats stats;
};

Trained TrainSequence(SequenceNet net, const Task& task, uint64_t seed, bool shuffled,
                      bool weighted_sum = false) {
  Rng root(seed);
  Rng init = root.Derive("reward-init"), train_rng = root.Derive("reward-train");
  SequenceRewardConfig config = TestConfig(net);
  config.weighted_sum = weighted_sum;
  SequenceRewardModel model(kObs, kAct, config, init);
  SequencePairs train = task.train, validation = task.validation;
  if (shuffled) {  // the negative control: training and validation labels permuted
    Rng shuffle = root.Derive("shuffle");
    ShuffleLabels(train, task.train.labels, shuffle);
    ShuffleLabels(validation, task.validation.labels, shuffle);
  }
  Trained t;
  t.stats = model.Train(train, validation, train_rng);
  t.accuracy = model.Accuracy(task.test);
  return t;
}

// The Markovian MLP (the project's RewardEnsemble, one member, B-Pref's training) on the same
// pairs; its accuracy on the test pairs.
double TrainMarkovian(const Task& task, uint64_t seed, double* cpu_seconds) {
  const StepLayout layout{.obs_size = kObs, .act_size = kAct};
  auto segment = [&](const SequenceBatch& b, int64_t row) {
    Segment s;
    s.length = kH;
    s.obs.resize(kH * kObs * sizeof(float));
    std::memcpy(s.obs.data(), b.obs.data() + row * kH * kObs, s.obs.size());
    s.act.assign(b.act.begin() + row * kH * kAct, b.act.begin() + (row + 1) * kH * kAct);
    s.reward.assign(kH, 0.0f);
    s.mask.assign(kH, 1.0f);
    return s;
  };
  auto pairs = [&](const SequencePairs& p) {
    std::vector<SegmentPair> out;
    for (int64_t i = 0; i < p.size(); ++i) {
      out.push_back({segment(p.segments, 2 * i), segment(p.segments, 2 * i + 1)});
    }
    return out;
  };
  PreferenceDataset data(layout, kH, kTrainPairs);
  const auto train = pairs(task.train);
  for (int64_t i = 0; i < task.train.size(); ++i) data.Add(train[i], task.train.labels[i]);
  RewardModelConfig rc;
  rc.members = 1;
  Rng root(seed);
  Rng init = root.Derive("reward-init"), rng = root.Derive("reward-train");
  const std::clock_t c0 = std::clock();
  RewardEnsemble mlp(layout, {kObs}, rc, init);
  mlp.Train(data, rng);
  *cpu_seconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  return mlp.Accuracy(pairs(task.test), task.test.labels);
}

// Thresholds fixed before the first run (issue 23): PT and LSTM ≥ 0.9, the Markovian MLP ≤ 0.65,
// PT on shuffled labels ≤ 0.6, in each of 3 seeds; each training under 60 s of one core.
TEST(SyntheticNonMarkovian, SequenceModelsLearnItAndControlsDoNot) {
  SetThreads(1);
  for (uint64_t seed : {1, 2, 3}) {
    const Task task = MakeTask(seed);
    const Trained pt = TrainSequence(SequenceNet::kTransformer, task, seed, false);
    const Trained lstm = TrainSequence(SequenceNet::kLstm, task, seed, false);
    const Trained shuffled = TrainSequence(SequenceNet::kTransformer, task, seed, true);
    double mlp_cpu = 0;
    const double mlp = TrainMarkovian(task, seed, &mlp_cpu);
    std::printf(
        "seed %lu: pt %.3f (%d epochs, best %d, %.1f s cpu), lstm %.3f (%d epochs, best %d, "
        "%.1f s cpu), mlp %.3f (%.1f s cpu), pt shuffled %.3f (%d epochs, %.1f s cpu)\n",
        seed, pt.accuracy, pt.stats.epochs, pt.stats.best_epoch, pt.stats.cpu_seconds,
        lstm.accuracy, lstm.stats.epochs, lstm.stats.best_epoch, lstm.stats.cpu_seconds, mlp,
        mlp_cpu, shuffled.accuracy, shuffled.stats.epochs, shuffled.stats.cpu_seconds);
    EXPECT_GE(pt.accuracy, 0.9) << "seed " << seed;
    EXPECT_GE(lstm.accuracy, 0.9) << "seed " << seed;
    EXPECT_LE(mlp, 0.65) << "seed " << seed;
    EXPECT_LE(shuffled.accuracy, 0.6) << "seed " << seed;
    for (double s :
         {pt.stats.cpu_seconds, lstm.stats.cpu_seconds, shuffled.stats.cpu_seconds, mlp_cpu}) {
      EXPECT_LT(s, 60.0) << "seed " << seed;
    }
  }
}

// The paper's form, the preference-attention weighted sum (the README run's default is the mean):
// the same threshold, fixed before the first run.
TEST(SyntheticNonMarkovian, PreferenceAttentionLearnsItToo) {
  SetThreads(1);
  for (uint64_t seed : {1, 2, 3}) {
    const Task task = MakeTask(seed);
    const Trained pt = TrainSequence(SequenceNet::kTransformer, task, seed, false, true);
    std::printf("seed %lu: pt weighted_sum %.3f (%d epochs, best %d, %.1f s cpu)\n", seed,
                pt.accuracy, pt.stats.epochs, pt.stats.best_epoch, pt.stats.cpu_seconds);
    EXPECT_GE(pt.accuracy, 0.9) << "seed " << seed;
    EXPECT_LT(pt.stats.cpu_seconds, 60.0) << "seed " << seed;
  }
}

// ---- Determinism and save/load ----------------------------------------------------------------

SequenceRewardConfig TinyTrainConfig(SequenceNet net) {
  SequenceRewardConfig c = TestConfig(net);
  c.embd = 16;
  c.max_epochs = 3;
  return c;
}

std::vector<uint8_t> TrainedBytes(SequenceNet net, const Task& task, uint64_t seed) {
  Rng root(seed);
  Rng init = root.Derive("reward-init"), rng = root.Derive("reward-train");
  SequenceRewardModel model(kObs, kAct, TinyTrainConfig(net), init);
  model.Train(task.validation, task.test, rng);
  return model.Save();
}

TEST(SequenceRewardModel, SameSeedSameBytes) {
  SetThreads(1);
  const Task task = MakeTask(7);
  for (SequenceNet net : {SequenceNet::kTransformer, SequenceNet::kLstm}) {
    const auto a = TrainedBytes(net, task, 11);
    (void)torch::rand({100});  // advances torch's global generator: no draw may come from it
    const auto b = TrainedBytes(net, task, 11);
    EXPECT_EQ(a, b) << SequenceNetName(net);
    EXPECT_NE(a, TrainedBytes(net, task, 12)) << SequenceNetName(net);
  }
}

// PT's rule for the parameters kept: the epoch whose validation loss first beats the best so far
// by more than min_delta; training stops `patience` epochs after the last such epoch.
TEST(SequenceRewardModel, KeepsTheEpochOfTheBestValidationLoss) {
  SetThreads(1);
  const Task task = MakeTask(7);
  for (SequenceNet net : {SequenceNet::kTransformer, SequenceNet::kLstm}) {
    for (const double min_delta : {0.0, 1e-3, 0.05}) {
      SequenceRewardConfig c = TinyTrainConfig(net);
      c.max_epochs = 12;
      c.patience = 3;
      c.min_delta = min_delta;
      Rng init(5), rng(6);
      SequenceRewardModel model(kObs, kAct, c, init);
      const SequenceTrainStats s = model.Train(task.validation, task.test, rng);
      const std::vector<double>& v = s.validation_losses;
      ASSERT_EQ(static_cast<int>(v.size()), s.epochs);
      // The rule, by hand over the recorded curve.
      int best = 0, since = 0, stop = 0;
      double best_loss = INFINITY;
      for (int e = 1; e <= static_cast<int>(v.size()); ++e) {
        if (v[e - 1] < best_loss - min_delta) {
          best_loss = v[e - 1];
          best = e;
          since = 0;
        } else if (++since >= c.patience) {
          stop = e;
          break;
        }
      }
      EXPECT_EQ(s.best_epoch, best) << SequenceNetName(net) << " min_delta " << min_delta;
      EXPECT_EQ(s.epochs, stop > 0 ? stop : c.max_epochs) << SequenceNetName(net);
      // The model holds the kept epoch's parameters: its loss is the recorded one.
      EXPECT_NEAR(model.Loss(task.test), v[best - 1], 1e-6) << SequenceNetName(net);
      EXPECT_NEAR(s.validation_loss, v[best - 1], 1e-6) << SequenceNetName(net);
    }
  }
}

// keep = last: every epoch runs whatever the validation loss does, and the last parameters stay.
TEST(SequenceRewardModel, KeepLastRunsEveryEpochAndKeepsTheLast) {
  SetThreads(1);
  const Task task = MakeTask(7);
  SequenceRewardConfig c = TinyTrainConfig(SequenceNet::kLstm);
  c.max_epochs = 8;
  c.patience = 1;  // would stop at the first epoch without a better loss under best_loss
  c.keep = "last";
  Rng init(5), rng(6);
  SequenceRewardModel model(kObs, kAct, c, init);
  const SequenceTrainStats s = model.Train(task.validation, task.test, rng);
  EXPECT_EQ(s.epochs, 8);
  EXPECT_EQ(s.best_epoch, 8);
  ASSERT_EQ(s.validation_losses.size(), 8u);
  EXPECT_NEAR(model.Loss(task.test), s.validation_losses.back(), 1e-6);
  // The same training without validation pairs keeps the same (last) parameters.
  Rng init2(5), rng2(6);
  SequenceRewardModel no_val(kObs, kAct, c, init2);
  no_val.Train(task.validation, SequencePairs{}, rng2);
  EXPECT_EQ(no_val.Save(), model.Save());
  c.keep = "first";
  Rng init3(5);
  EXPECT_THROW(SequenceRewardModel(kObs, kAct, c, init3), Error);
}

// Loss on hand-set scores: a model whose scores are all equal has loss log 2 on every pair,
// equal labels included.
TEST(SequenceRewardModel, LossOfIndifferentScoresIsLogTwo) {
  SetThreads(1);
  SequenceRewardConfig c = TinyTrainConfig(SequenceNet::kLstm);
  Rng init(3);
  SequenceRewardModel model(kObs, kAct, c, init);
  Task task = MakeTask(7);
  SequencePairs p = task.test;
  // σ1 and σ2 of every pair the same sequence: S(σ1) = S(σ2) whatever the parameters.
  const int64_t per = p.segments.length * kObs, per_a = p.segments.length * kAct;
  for (int64_t i = 0; i < p.size(); ++i) {
    std::copy_n(p.segments.obs.begin() + 2 * i * per, per,
                p.segments.obs.begin() + (2 * i + 1) * per);
    std::copy_n(p.segments.act.begin() + 2 * i * per_a, per_a,
                p.segments.act.begin() + (2 * i + 1) * per_a);
  }
  p.labels[0] = Label::kEqual;
  EXPECT_NEAR(model.Loss(p), std::log(2.0), 1e-6);
  EXPECT_TRUE(std::isnan(model.Loss(SequencePairs{})));
}

TEST(SequenceRewardModel, DropoutIsUsedInTraining) {
  // Same seeds, dropout 0 against 0.1: training differs, so dropout is drawn during training
  // (and SameSeedSameBytes shows those draws come from the seeded stream, not torch's global
  // generator, which advances between its trainings).
  SetThreads(1);
  const Task task = MakeTask(7);
  std::vector<std::vector<uint8_t>> bytes;
  for (double dropout : {0.0, 0.1}) {
    SequenceRewardConfig c = TinyTrainConfig(SequenceNet::kTransformer);
    c.dropout = dropout;
    Rng init(5), rng(6);
    SequenceRewardModel model(kObs, kAct, c, init);
    model.Train(task.validation, SequencePairs{}, rng);
    bytes.push_back(model.Save());
  }
  EXPECT_NE(bytes[0], bytes[1]);
}

TEST(SequenceRewardModel, SaveLoadPredictsBitIdentically) {
  SetThreads(1);
  const Task task = MakeTask(8);
  for (SequenceNet net : {SequenceNet::kTransformer, SequenceNet::kLstm}) {
    SequenceRewardConfig c = TinyTrainConfig(net);
    c.weighted_sum = net == SequenceNet::kTransformer;  // the preference attention's too
    Rng init(1), rng(2), other(99);
    SequenceRewardModel a(kObs, kAct, c, init);
    a.Train(task.validation, SequencePairs{}, rng);
    const auto bytes = a.Save();
    SequenceRewardModel b(kObs, kAct, c, other);
    EXPECT_NE(b.Evaluate(task.test.segments).score, a.Evaluate(task.test.segments).score);
    b.Load(bytes);
    EXPECT_EQ(b.Evaluate(task.test.segments).score, a.Evaluate(task.test.segments).score);
    EXPECT_EQ(b.Evaluate(task.test.segments).step, a.Evaluate(task.test.segments).step);
    EXPECT_EQ(b.Save(), bytes);
    const SequenceBatch traj = RandomBatch(1, 30, 3);
    EXPECT_EQ(b.WindowedRewards(traj.obs.data(), traj.act.data(), 30),
              a.WindowedRewards(traj.obs.data(), traj.act.data(), 30));
    // A model of another shape refuses the bytes.
    SequenceRewardConfig wider = c;
    wider.embd = 32;
    Rng init2(3);
    SequenceRewardModel w(kObs, kAct, wider, init2);
    EXPECT_THROW(w.Load(bytes), Error);
  }
}

}  // namespace
}  // namespace seer
