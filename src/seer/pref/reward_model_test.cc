// Tests for pref/preference_loss and pref/reward_model: hand-computed losses, learning from
// oracle labels (with shuffled-label negative controls), save/load.
#include "seer/pref/reward_model.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>

#include "seer/core/error.h"
#include "seer/envs/registry.h"
#include "seer/envs/sokoban/sokoban.h"
#include "seer/envs/sokoban/solver.h"
#include "seer/nn/runtime.h"
#include "seer/pref/preference_loss.h"
#include "seer/pref/teacher.h"

namespace seer {
namespace {

double Loss(std::vector<float> logits, std::vector<int64_t> labels, double lambda) {
  const int64_t n = labels.size();
  return PreferenceLoss(torch::tensor(logits).view({n, 2}), torch::tensor(labels), lambda)
      .item<double>();
}

TEST(PreferenceLoss, HandComputedValues) {
  // logits (1, 0): log σ(1) = −0.313262, log σ(−1) = −1.313262.
  EXPECT_NEAR(Loss({1, 0}, {0}, 0.0), 0.313262, 1e-5);                 // hard, σ1 preferred
  EXPECT_NEAR(Loss({1, 0}, {1}, 0.0), 1.313262, 1e-5);                 // hard, σ2 preferred
  EXPECT_NEAR(Loss({1, 0}, {0}, 0.1), 0.9 * 0.313262 + 0.1 * 1.313262, 1e-5);  // smoothed
  EXPECT_NEAR(Loss({1, 0}, {1}, 0.05), 0.05 * 0.313262 + 0.95 * 1.313262, 1e-5);
  EXPECT_NEAR(Loss({1, 0}, {2}, 0.05), 0.5 * 0.313262 + 0.5 * 1.313262, 1e-5);  // equal
  EXPECT_NEAR(Loss({1, 0, 1, 0}, {0, 1}, 0.0), (0.313262 + 1.313262) / 2, 1e-5);  // batch mean
}

TEST(PreferenceLoss, ZeroSmoothingIsCrossEntropy) {
  torch::manual_seed(0);  // test data only
  const auto logits = torch::randn({64, 2});
  const auto labels = torch::randint(0, 2, {64}, torch::kLong);
  const double ours = PreferenceLoss(logits, labels, 0.0).item<double>();
  const double ce = torch::nn::functional::cross_entropy(logits, labels).item<double>();
  EXPECT_NEAR(ours, ce, 1e-6);
}

TEST(PreferenceLoss, SmoothedTargets) {
  const auto t = SmoothedTargets(torch::tensor({0, 1, 2}, torch::kLong), 0.05);
  EXPECT_NEAR(t[0][0].item<float>(), 0.95, 1e-6);
  EXPECT_NEAR(t[0][1].item<float>(), 0.05, 1e-6);
  EXPECT_NEAR(t[1][1].item<float>(), 0.95, 1e-6);
  EXPECT_NEAR(t[2][0].item<float>(), 0.5, 1e-6);
}

// ---- Learning on a synthetic task with a known reward ----------------------------------------
//
// A 2-D point mass driven by uniformly random actions a ∈ [−1, 1]²: velocity v ← 0.9 v + 0.1 a,
// position p ← clip(p + 0.1 v, −1, 1), observation s = (p, v), starts uniform in [−1, 1]². True
// reward r(s, a) = −|p − (0.5, 0.5)| / 2 (negative distance to a goal). Episodes of 100 steps,
// segments of 50. (An earlier variant with i.i.d. random observations and a linear reward reached
// only 0.90 held-out accuracy: B-Pref's early stop at 97% training accuracy ends training before
// 200 labels of uncorrelated steps pin the reward down.)
constexpr int64_t kObs = 4, kAct = 2;

EpisodeStore SyntheticStore(uint64_t seed) {
  EpisodeStore store(StepLayout{.obs_size = kObs, .act_size = kAct}, 100);
  Rng rng(seed);
  for (int e = 0; e < 100; ++e) {
    store.BeginEpisode(e, {});
    float s[kObs] = {static_cast<float>(rng.Uniform(-1, 1)), static_cast<float>(rng.Uniform(-1, 1)),
                     0.0f, 0.0f};
    for (int t = 0; t < 100; ++t) {
      float a[kAct];
      for (auto& x : a) x = static_cast<float>(rng.Uniform(-1, 1));
      const double r = -std::hypot(s[0] - 0.5, s[1] - 0.5) / 2;
      store.AddStep(ObsView{DType::kFloat32, s, nullptr, kObs}, Action::Continuous(a), r);
      for (int i = 0; i < 2; ++i) {
        s[2 + i] = 0.9f * s[2 + i] + 0.1f * a[i];
        s[i] = std::clamp(s[i] + 0.1f * s[2 + i], -1.0f, 1.0f);
      }
    }
    store.EndEpisode();
  }
  return store;
}

struct Labelled {
  std::vector<SegmentPair> pairs;
  std::vector<Label> labels;
};

Labelled OracleLabels(const EpisodeStore& store, int n, int64_t H, uint64_t seed,
                      bool ties_equal = false) {
  Rng rng(seed);
  Labelled out;
  out.pairs = DrawCandidates(store, n, H, rng);
  TeacherConfig c;
  c.ties_equal = ties_equal;
  out.labels = ScriptedTeacher(c).LabelPairs(out.pairs, rng);
  return out;
}

PreferenceDataset ToDataset(const StepLayout& layout, int64_t H, const Labelled& l,
                            bool shuffle_labels, uint64_t seed) {
  PreferenceDataset d(layout, H);
  std::vector<Label> labels = l.labels;
  if (shuffle_labels) {
    Rng rng(seed);
    for (size_t i = labels.size() - 1; i > 0; --i) std::swap(labels[i], labels[rng.Below(i + 1)]);
  }
  for (size_t i = 0; i < l.pairs.size(); ++i) d.Add(l.pairs[i], labels[i]);
  d.CountQueries(l.pairs.size(), l.pairs.size());
  return d;
}

double TrainAndEvaluate(const EpisodeStore& train_store, const EpisodeStore& test_store,
                        const std::vector<int64_t>& shape, int64_t H, bool shuffle,
                        double* tie_share = nullptr) {
  SetThreads(1);  // one thread, as runs default to (ctest runs tests side by side)
  const Labelled train = OracleLabels(train_store, 200, H, 11);
  // Held-out pairs from other episodes; exact ties are labelled equal and so excluded.
  const Labelled test = OracleLabels(test_store, 1000, H, 12, /*ties_equal=*/true);
  if (tie_share) {
    int ties = 0;
    for (Label l : test.labels) ties += l == Label::kEqual;
    *tie_share = ties / 1000.0;
  }
  const PreferenceDataset data = ToDataset(train_store.layout(), H, train, shuffle, 13);
  Rng init(21), rng(22);
  // B-Pref's training with its DMC epoch budget (reward_update 50), for the labels and the
  // shuffled-label control alike.
  RewardModelConfig config;
  config.max_epochs = 50;
  RewardEnsemble model(train_store.layout(), shape, config, init);
  const RewardTrainStats stats = model.Train(data, rng);
  std::printf("trained %d epochs, loss %.4f, train accuracy %.3f, %.2f s\n", stats.epochs,
              stats.loss, stats.train_accuracy, stats.seconds);
  return model.Accuracy(test.pairs, test.labels);
}

TEST(RewardModel, MlpLearnsSyntheticRewardFrom200Labels) {
  const EpisodeStore train = SyntheticStore(1), test = SyntheticStore(2);
  const double acc = TrainAndEvaluate(train, test, {kObs}, 50, false);
  std::printf("held-out accuracy %.3f\n", acc);
  EXPECT_GE(acc, 0.95);
  // Negative control: the same training on shuffled labels learns nothing.
  const double control = TrainAndEvaluate(train, test, {kObs}, 50, true);
  std::printf("shuffled-label control accuracy %.3f\n", control);
  EXPECT_GT(control, 0.35);
  EXPECT_LT(control, 0.65);
}

// ---- Learning on Sokoban segments with the conv encoder --------------------------------------
//
// Episodes of sokoban-push-6x6-1 from a stated mix: half uniformly random play (120 steps unless
// solved by chance), a quarter the breadth-first solver's shortest solution from the start, a
// quarter 1–10 random steps then the shortest solution from there (random play when no solution
// remains).
EpisodeStore SokobanStore(uint64_t seed) {
  auto env = MakeEnv("sokoban-push-6x6-1");
  auto* sokoban = dynamic_cast<SokobanEnv*>(env.get());
  EpisodeStore store(StepLayout::FromSpec(env->spec()), 100);
  Rng rng(seed);
  env->Seed(seed);
  std::vector<uint8_t> obs;
  for (int e = 0; e < 100; ++e) {
    TimeStep ts = env->Reset();
    store.BeginEpisode(env->episode_seed(), env->State());
    const int kind = e % 4;  // 0, 1: random; 2: solver; 3: random prefix, then solver
    int random_prefix = kind == 3 ? static_cast<int>(rng.IntInclusive(1, 10)) : 0;
    std::vector<int64_t> plan;
    size_t next = 0;
    if (kind == 2) plan = SolveSokoban(sokoban->room(), 120).value_or(std::vector<int64_t>{});
    while (!ts.done()) {
      int64_t a;
      if (kind == 3 && random_prefix == 0 && plan.empty()) {
        plan = SolveSokoban(sokoban->room(), 120 - sokoban->num_env_steps())
                   .value_or(std::vector<int64_t>{});
        random_prefix = -1;
      }
      if ((kind == 2 || kind == 3) && next < plan.size()) {
        a = plan[next++];
      } else {
        a = static_cast<int64_t>(rng.Below(8));
        if (random_prefix > 0) --random_prefix;
      }
      obs.assign(ts.observation.u8, ts.observation.u8 + ts.observation.size);
      ts = env->Step(Action::Discrete(a));
      store.AddStep(ObsView{DType::kUint8, nullptr, obs.data(), ts.observation.size},
                    Action::Discrete(a), ts.reward);
    }
    store.EndEpisode();
  }
  return store;
}

TEST(RewardModel, ConvLearnsSokobanPreferencesFrom200Labels) {
  const EpisodeStore train = SokobanStore(1), test = SokobanStore(2);
  double ties = 0;
  const double acc = TrainAndEvaluate(train, test, {6, 6, 3}, 50, false, &ties);
  std::printf("held-out accuracy %.3f on pairs without exact ties (ties: %.1f%% of pairs)\n",
              acc, 100 * ties);
  RecordProperty("tie_share", std::to_string(ties));
  EXPECT_GE(acc, 0.95);
  const double control = TrainAndEvaluate(train, test, {6, 6, 3}, 50, true);
  std::printf("shuffled-label control accuracy %.3f\n", control);
  EXPECT_GT(control, 0.35);
  EXPECT_LT(control, 0.65);
}

// ---- Save / load -----------------------------------------------------------------------------

TEST(RewardModel, SaveLoadGivesIdenticalPredictionsAndTraining) {
  const EpisodeStore store = SyntheticStore(3);
  const Labelled l = OracleLabels(store, 64, 20, 5);
  const PreferenceDataset data = ToDataset(store.layout(), 20, l, false, 0);
  RewardModelConfig c;
  c.max_epochs = 2;
  Rng init_a(1), init_b(2), rng(3);
  RewardEnsemble a(store.layout(), {kObs}, c, init_a);
  a.Train(data, rng);
  RewardEnsemble b(store.layout(), {kObs}, c, init_b);
  const Episode& e = store.episode(0);
  std::vector<float> pa(e.length * 3), pb(e.length * 3);
  b.PredictMembers(e.obs.data(), e.act.data(), e.length, pb.data());
  a.PredictMembers(e.obs.data(), e.act.data(), e.length, pa.data());
  EXPECT_NE(pa, pb);
  b.Load(a.Save());
  b.PredictMembers(e.obs.data(), e.act.data(), e.length, pb.data());
  EXPECT_EQ(pa, pb);
  // Adam's moments came along: one more epoch on each gives the same network again.
  Rng ra(9), rb(9);
  c.max_epochs = 1;
  a.Train(data, ra);
  b.Train(data, rb);
  a.PredictMembers(e.obs.data(), e.act.data(), e.length, pa.data());
  b.PredictMembers(e.obs.data(), e.act.data(), e.length, pb.data());
  EXPECT_EQ(pa, pb);
  // Relabeling fills every episode's cached per-member predictions.
  EpisodeStore copy = SyntheticStore(3);
  a.Relabel(copy);
  EXPECT_EQ(copy.episode(0).r_hat, pa);
  const std::vector<uint8_t> junk = {1, 2, 3};
  EXPECT_THROW(b.Load(junk), Error);
}

// r̂ of a step is the same bits however the steps are grouped: alone (as the trainer computes a
// new transition's), in an episode, or in a relabel of everything. Without Predict's padding of
// small chunks the rows computed alone differ in their last bits (BLAS's paths for few rows).
void ExpectGroupingInvariant(const EpisodeStore& store, const std::vector<int64_t>& shape) {
  SetThreads(1);
  RewardModelConfig c;
  Rng init(5);
  const RewardEnsemble m(store.layout(), shape, c, init);
  const int64_t ob = store.layout().obs_bytes(), as = store.layout().act_size;
  const Episode& e = store.episode(0);
  const int64_t n = e.length;
  std::vector<float> all(n);
  m.Predict(e.obs.data(), e.act.data(), n, all.data());
  for (const int64_t group : {1, 3, 7, 64, 65}) {
    std::vector<float> grouped(n);
    for (int64_t r = 0; r < n; r += group) {
      m.Predict(e.obs.data() + r * ob, e.act.data() + r * as, std::min(group, n - r),
                grouped.data() + r, /*position=*/r);
    }
    EXPECT_EQ(grouped, all) << "groups of " << group;
  }
  // The same steps placed elsewhere may differ in the last bits: the place is part of the
  // contract. (Not asserted: it depends on the BLAS build.)
}

TEST(RewardModel, PredictIsTheSameBitsForAnyGrouping) {
  ExpectGroupingInvariant(SyntheticStore(6), {kObs});
  ExpectGroupingInvariant(SokobanStore(3), {6, 6, 3});
}

TEST(RewardModel, SameSeedSameModel) {
  const EpisodeStore store = SyntheticStore(4);
  const Labelled l = OracleLabels(store, 64, 20, 5);
  const PreferenceDataset data = ToDataset(store.layout(), 20, l, false, 0);
  RewardModelConfig c;
  c.max_epochs = 3;
  std::vector<float> out[2];
  for (auto& o : out) {
    Rng init(7), rng(8);
    RewardEnsemble m(store.layout(), {kObs}, c, init);
    m.Train(data, rng);
    o.resize(store.episode(0).length);
    m.Predict(store.episode(0).obs.data(), store.episode(0).act.data(), store.episode(0).length,
              o.data());
  }
  EXPECT_EQ(out[0], out[1]);
}

}  // namespace
}  // namespace seer
