// Tests for train/offline_data, train/offline_reward and train/offline_trainer: the prepared view
// and the sampler, config composition, bad input, a complete run directory, resume equivalence,
// evaluating a saved policy, learning on a mixed-quality dataset that the test generates, and
// mr's reward model (held-out accuracy with oracle against shuffled labels).
#include "seer/train/offline_trainer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "seer/core/csv.h"
#include "seer/core/error.h"
#include "seer/core/fs.h"
#include "seer/data/d4rl.h"
#include "seer/data/labels.h"
#include "seer/envs/registry.h"
#include "seer/train/offline_data.h"
#include "seer/train/offline_reward.h"
#include "seer/train/preference_pairs.h"
#include "seer/train/trainer.h"

namespace fs = std::filesystem;

namespace seer {
namespace {

std::string SourceDir() { return std::getenv("SEER_SOURCE_DIR"); }
std::string ConfigDir() { return SourceDir() + "/configs"; }
std::string Fixture(const std::string& name) {
  return SourceDir() + "/src/seer/data/testdata/" + name;
}

fs::path Root(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / "seer_offline_test" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string Read(const fs::path& p) { return ReadTextFile(p.string()); }

std::vector<std::string> With(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// ---- A generated dataset on debug-pointmass ---------------------------------------------------
//
// The point mass (x ∈ [−1, 1], x ← clip(x + 0.1 a), reward −|x − 0.5|, 20 steps) under two
// behaviour policies, chosen per episode: the expert a = clip(5 (0.5 − x), −1, 1) with N(0, 0.1²)
// noise, and uniformly random actions. Each episode ends with a timeout, as D4RL's do.
double ExpertAction(double x) { return std::clamp(5.0 * (0.5 - x), -1.0, 1.0); }

class ExpertAgent : public Agent {
 public:
  Action Act(const ObsView& obs, ActMode, Rng&) override {
    a_[0] = static_cast<float>(ExpertAction(obs.f32[0]));
    return Action::Continuous(a_);
  }
  void Save(ArchiveWriter&, const std::string&) const override {}
  void Load(const ArchiveReader&, const std::string&) override {}

 private:
  std::vector<float> a_ = {0.0f};
};

data::D4rlDataset PointMassDataset(int episodes, double expert_share, uint64_t seed) {
  auto env = MakeEnv("debug-pointmass");
  Rng rng(seed);
  data::D4rlDataset d;
  d.obs_dim = 1;
  d.act_dim = 1;
  std::vector<float> a(1);
  for (int e = 0; e < episodes; ++e) {
    const bool expert = rng.Uniform() < expert_share;
    TimeStep ts = env->ResetToEpisode(rng.Next() >> 1);  // training-side episode seeds
    while (!ts.done()) {
      const double x = ts.observation.f32[0];
      a[0] = static_cast<float>(expert ? std::clamp(ExpertAction(x) + 0.1 * rng.Normal(), -1.0, 1.0)
                                       : rng.Uniform(-1.0, 1.0));
      d.observations.push_back(static_cast<float>(x));
      d.actions.push_back(a[0]);
      ts = env->Step(Action::Continuous(a));
      d.rewards.push_back(static_cast<float>(ts.reward));
      d.terminals.push_back(ts.terminated ? 1 : 0);
      d.timeouts.push_back(ts.truncated ? 1 : 0);
      d.next_observations.push_back(ts.observation.f32[0]);
    }
  }
  d.rows = static_cast<int64_t>(d.rewards.size());
  return d;
}

std::string WritePointMassDataset(const fs::path& dir, int episodes, double expert_share,
                                  uint64_t seed) {
  const std::string path = (dir / "pointmass.hdf5").string();
  data::WriteD4rl(path, PointMassDataset(episodes, expert_share, seed));
  return path;
}

// Oracle labels of `pairs` uniform pairs of 10-transition segments of the dataset (a quarter of
// the point mass's 20-step episode less its dropped timeout row leaves 10 starts per episode);
// `shuffle` permutes the labels among the pairs (seeded), which keeps their counts and breaks
// every link to the segments.
std::string WritePointMassLabels(const fs::path& dir, const std::string& dataset, int64_t pairs,
                                 uint64_t seed, bool shuffle,
                                 const std::string& name = "pointmass.labels") {
  const data::D4rlDataset d = data::ReadD4rl(dataset);
  const data::TransitionStore view = data::QLearningView(d);
  data::ScriptedLabelOptions o;
  o.pairs = pairs;
  o.teacher = "oracle";
  o.seed = seed;
  o.segment = 10;
  data::OfflineLabels l = data::MakeScriptedLabels(d, view, dataset, o);
  if (shuffle) {
    Rng rng(seed + 1000);
    for (size_t i = l.pairs.size() - 1; i > 0; --i) {
      std::swap(l.pairs[i].label, l.pairs[rng.Below(i + 1)].label);
    }
    data::RecountStats(view, l);
  }
  const std::string path = (dir / name).string();
  data::WriteLabels(path, l);
  return path;
}

std::unique_ptr<OfflineTrainer> NewRun(const fs::path& root, const std::string& dataset,
                                       const std::string& name, std::vector<std::string> extra) {
  std::vector<std::string> o = {"task=debug-pointmass", "dataset=" + dataset,
                                "runs_dir=" + (root / "runs").string(), "name=" + name};
  o.insert(o.end(), extra.begin(), extra.end());
  std::string yaml;
  OfflineConfig c = ComposeOfflineConfig(ConfigDir(), o, &yaml);
  auto t = std::make_unique<OfflineTrainer>(c);
  t->Start(RunDir::Create(c.runs_dir, c.task, c.method, c.name), yaml);
  return t;
}

// ---- The prepared view and the sampler ------------------------------------------------------

data::TransitionStore SmallStore() {
  // Two trajectories in the view: rows 0–2 (the last done) and rows 3–4; returns 6 and 9.
  data::D4rlDataset d;
  d.obs_dim = 1;
  d.act_dim = 1;
  d.rows = 6;
  d.observations = {0, 1, 2, 3, 4, 5};
  d.actions = {0.5f, 1.0f, -1.0f, 0.25f, 1.0f, 0.0f};
  d.rewards = {1, 2, 3, 4, 5, 6};
  d.terminals = {0, 0, 1, 0, 0, 0};
  d.timeouts = {0, 0, 0, 0, 0, 0};
  return data::QLearningView(d);
}

TEST(OfflineData, TrajectoryReturnsOfTheView) {
  const auto store = SmallStore();
  ASSERT_EQ(store.size, 5);
  EXPECT_EQ(ViewTrajectoryReturns(store), (std::vector<double>{6, 9}));
  // A timeout drops its row: the view's rows before and after it are separate trajectories.
  data::D4rlDataset d;
  d.obs_dim = d.act_dim = 1;
  d.rows = 5;
  d.observations = {0, 1, 2, 3, 4};
  d.actions = {0, 0, 0, 0, 0};
  d.rewards = {1, 2, 3, 4, 5};
  d.terminals = {0, 0, 0, 0, 0};
  d.timeouts = {0, 1, 0, 0, 0};
  EXPECT_EQ(ViewTrajectoryReturns(data::QLearningView(d)), (std::vector<double>{1, 7}));
}

TEST(OfflineData, PreparationOnHandComputedNumbers) {
  OfflinePreprocessing p;
  p.normalize_reward = true;
  p.reward_scale = 1000;
  p.reward_shift = 0.5;
  p.action_clip = 1e-5;
  p.normalize_states = true;
  const OfflineTransitions t(SmallStore(), p);
  // r · 1000 / (9 − 6) + 0.5.
  EXPECT_DOUBLE_EQ(t.reward_factor(), 1000.0 / 3.0);
  const auto b = t.Gather(torch::tensor({0, 1, 4}, torch::kInt64));
  EXPECT_NEAR(b.reward[0].item<float>(), 1000.0 / 3 + 0.5, 1e-3);
  EXPECT_NEAR(b.reward[2].item<float>(), 5000.0 / 3 + 0.5, 1e-3);
  // Actions inside ±(1 − 1e-5).
  EXPECT_FLOAT_EQ(b.action[0][0].item<float>(), 0.5f);
  EXPECT_FLOAT_EQ(b.action[1][0].item<float>(), static_cast<float>(1 - 1e-5));
  // States: observations 0..4 have mean 2 and std √2; s′ uses the same moments.
  ASSERT_EQ(t.state_mean().size(), 1u);
  EXPECT_FLOAT_EQ(t.state_mean()[0], 2.0f);
  const float denom = static_cast<float>(std::sqrt(2.0) + 1e-3);
  EXPECT_NEAR(b.obs[2][0].item<float>(), (4 - 2) / denom, 1e-6);
  EXPECT_NEAR(b.next_obs[2][0].item<float>(), (5 - 2) / denom, 1e-6);
  // Done: row 2 of the view ends a trajectory with a terminal.
  const auto done = t.Gather(torch::tensor({2, 3}, torch::kInt64)).not_done;
  EXPECT_EQ(done[0].item<float>(), 0.0f);
  EXPECT_EQ(done[1].item<float>(), 1.0f);
}

TEST(OfflineData, SamplerDrawsRowsFromTheRunsRng) {
  const OfflineTransitions t(SmallStore(), OfflinePreprocessing{});
  Rng a(3), b(3);
  const auto x = t.Sample(64, a);
  // The indices are B draws of Below(N), in order; each row is the stored transition.
  for (int64_t i = 0; i < 64; ++i) {
    const int64_t row = static_cast<int64_t>(b.Below(5));
    ASSERT_EQ(x.index[i].item<int64_t>(), row);
    EXPECT_EQ(x.obs[i][0].item<float>(), t.store().observation(row)[0]);
    EXPECT_EQ(x.reward[i].item<float>(), t.store().reward(row));
    EXPECT_EQ(x.next_obs[i][0].item<float>(), t.store().next_observation(row)[0]);
  }
  EXPECT_TRUE(x.obs.is_contiguous() && x.action.is_contiguous());
  EXPECT_EQ(x.obs.sizes(), (torch::IntArrayRef{64, 1}));
  EXPECT_EQ(x.reward.sizes(), (torch::IntArrayRef{64}));
}

// IPL's feedback windows: on one trajectory whose observation is its row index, every window is
// T consecutive rows of its segment at an offset in [0, H − T] shared by the pair's segments;
// s′ is the next row, actions are the prepared (clipped) ones, labels are P(σ2 ≻ σ1); over many
// draws every training pair and every offset occurs.
TEST(OfflineData, PairSamplerDrawsAlignedWindowsOfTheLabelledSegments) {
  data::D4rlDataset d;
  d.obs_dim = 1;
  d.act_dim = 1;
  d.rows = 31;
  for (int i = 0; i < d.rows; ++i) {
    d.observations.push_back(static_cast<float>(i));
    d.actions.push_back(i % 2 ? 1.0f : -0.5f);
    d.rewards.push_back(0.0f);
    d.terminals.push_back(0);
    d.timeouts.push_back(0);
  }
  OfflinePreprocessing prep;
  prep.action_clip = 1e-5;
  const OfflineTransitions data(data::QLearningView(d), prep);
  const int64_t H = 8, T = 3;
  const std::vector<data::OfflinePair> pairs = {
      {0, 10, Label::kFirst}, {5, 20, Label::kSecond}, {12, 15, Label::kEqual}};
  const OfflinePairSampler sampler(pairs, H, T);
  Rng rng(7);
  std::set<std::pair<int64_t, int64_t>> seen;  // (pair, offset)
  for (int draw = 0; draw < 200; ++draw) {
    const PreferenceBatch b = sampler.Sample(data, 4, rng);
    ASSERT_EQ(b.obs1.sizes(), (std::vector<int64_t>{4, T, 1}));
    ASSERT_EQ(b.not_done2.sizes(), (std::vector<int64_t>{4, T}));
    for (int64_t i = 0; i < 4; ++i) {
      const auto start1 = static_cast<int64_t>(b.obs1[i][0][0].item<float>());
      const auto start2 = static_cast<int64_t>(b.obs2[i][0][0].item<float>());
      int64_t k = -1;
      for (int64_t j = 0; j < 3; ++j) {
        const int64_t o = start1 - pairs[j].start_1;
        if (o >= 0 && o <= H - T && start2 - pairs[j].start_2 == o) k = j;
      }
      ASSERT_GE(k, 0) << "window (" << start1 << ", " << start2 << ") of no pair";
      seen.insert({k, start1 - pairs[k].start_1});
      EXPECT_EQ(b.label[i].item<float>(), IplTarget(pairs[k].label));
      for (int64_t t = 0; t < T; ++t) {
        EXPECT_EQ(b.obs1[i][t][0].item<float>(), start1 + t);
        EXPECT_EQ(b.next_obs2[i][t][0].item<float>(), start2 + t + 1);
        EXPECT_LE(b.act1[i][t][0].item<float>(), 1.0f - 1e-5f);
        EXPECT_EQ(b.not_done1[i][t].item<float>(), 1.0f);
      }
    }
  }
  EXPECT_EQ(seen.size(), 3u * (H - T + 1));
  EXPECT_EQ(IplTarget(Label::kSecond), 1.0f);
  EXPECT_EQ(IplTarget(Label::kFirst), 0.0f);
  EXPECT_EQ(IplTarget(Label::kEqual), 0.5f);
  // All(): every pair in order, whole segments.
  const PreferenceBatch all = sampler.All(data);
  ASSERT_EQ(all.obs2.sizes(), (std::vector<int64_t>{3, H, 1}));
  EXPECT_EQ(all.obs2[1][H - 1][0].item<float>(), 20 + H - 1);
  // The same stream draws the same windows.
  Rng a(3), b(3);
  EXPECT_TRUE(torch::equal(sampler.Sample(data, 5, a).obs1, sampler.Sample(data, 5, b).obs1));
  // A window longer than the segment is refused, naming the key.
  try {
    OfflinePairSampler(pairs, H, H + 1);
    FAIL() << "a window longer than the segments";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'ipl.feedback_steps'"), std::string::npos) << e.what();
  }
}

TEST(OfflineData, ConstantReturnsCannotBeNormalized) {
  data::D4rlDataset d;
  d.obs_dim = d.act_dim = 1;
  d.rows = 3;
  d.observations = {0, 1, 2};
  d.actions = {0, 0, 0};
  d.rewards = {1, 1, 1};
  d.terminals = {1, 1, 0};
  d.timeouts = {0, 0, 0};
  OfflinePreprocessing p;
  p.normalize_reward = true;
  EXPECT_THROW(OfflineTransitions(data::QLearningView(d), p), Error);
}

// ---- Config and bad input -------------------------------------------------------------------

TEST(OfflineConfig, PresetsAndOverrides) {
  const auto iql = ComposeOfflineConfig(ConfigDir(), {"dataset=x.hdf5", "method=iql"});
  EXPECT_TRUE(iql.data.normalize_reward);
  EXPECT_DOUBLE_EQ(iql.data.action_clip, 1e-5);
  EXPECT_DOUBLE_EQ(iql.iql.expectile, 0.7);
  EXPECT_DOUBLE_EQ(iql.iql.temperature, 3.0);
  EXPECT_TRUE(fs::path(iql.dataset).is_absolute());
  // The cosine length is resolved into the config (so a resume with more steps keeps it).
  std::string yaml;
  const auto short_run = ComposeOfflineConfig(
      ConfigDir(), {"dataset=x.hdf5", "method=iql", "train.steps=5000"}, &yaml);
  EXPECT_EQ(short_run.iql.schedule_steps, 5000);
  EXPECT_NE(yaml.find("schedule_steps: 5000"), std::string::npos) << yaml;
  const auto td3bc =
      ComposeOfflineConfig(ConfigDir(), {"dataset=x.hdf5", "method=td3bc", "td3bc.alpha=1"});
  EXPECT_TRUE(td3bc.data.normalize_states);
  EXPECT_FALSE(td3bc.data.normalize_reward);
  EXPECT_DOUBLE_EQ(td3bc.td3bc.alpha, 1.0);
  // Dataset presets: the task and the paper's label budget, under the command line's overrides.
  EXPECT_EQ(OfflineDatasetPresets(ConfigDir()),
            (std::vector<std::string>{"hopper-medium-expert", "hopper-medium-replay",
                                      "walker2d-medium-expert", "walker2d-medium-replay"}));
  const auto mr_budget = ComposeOfflineConfig(
      ConfigDir(), {"dataset=x.hdf5", "method=mr", "labels=l", "preset=walker2d-medium-replay"});
  EXPECT_EQ(mr_budget.task, "gym-walker2d");
  EXPECT_EQ(mr_budget.reward.queries, 500);
  EXPECT_EQ(mr_budget.reward.members, 3);  // the method preset still applies
  const auto me =
      ComposeOfflineConfig(ConfigDir(), {"dataset=x.hdf5", "method=ipl", "labels=l",
                                         "preset=hopper-medium-expert", "reward.queries=50"});
  EXPECT_EQ(me.task, "gym-hopper");
  EXPECT_EQ(me.reward.queries, 50);            // the command line wins
  EXPECT_FALSE(me.iql.cosine_schedule);        // IPL-IQL: a constant actor rate (schedule null)
  EXPECT_TRUE(mr_budget.iql.cosine_schedule);  // MR-IQL anneals it
  try {
    ComposeOfflineConfig(ConfigDir(), {"dataset=x.hdf5", "preset=hopper-medium"});
    FAIL() << "an unknown dataset preset";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("config key 'preset'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("hopper-medium-replay"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ComposeOfflineConfig(ConfigDir(), {"method=iql"}), Error);  // no dataset
  EXPECT_THROW(ComposeOfflineConfig(ConfigDir(), {"dataset=x", "method=cql"}), Error);
  EXPECT_THROW(ComposeOfflineConfig(ConfigDir(), {"dataset=x", "iql.expectil=0.5"}), Error);
  // mr: IQL's settings, PT's +0.5 for a learned reward, the B-Pref ensemble, labels absolute.
  const auto mr = ComposeOfflineConfig(ConfigDir(), {"dataset=x.hdf5", "method=mr", "labels=l"});
  EXPECT_TRUE(mr.data.normalize_reward);
  EXPECT_DOUBLE_EQ(mr.data.reward_shift, 0.5);
  EXPECT_DOUBLE_EQ(mr.data.action_clip, 1e-5);
  EXPECT_DOUBLE_EQ(mr.iql.expectile, 0.7);
  EXPECT_EQ(mr.reward.members, 3);
  EXPECT_EQ(mr.reward.hidden, 256);
  EXPECT_DOUBLE_EQ(mr.reward.heldout, 0.1);
  EXPECT_DOUBLE_EQ(mr.reward.label_smoothing, 0.0);
  EXPECT_TRUE(fs::path(mr.labels).is_absolute());
  // pt and lstm: PT's README network and schedule, the sequence methods' caps, mr's data rule.
  const auto pt = ComposeOfflineConfig(ConfigDir(), {"dataset=x.hdf5", "method=pt", "labels=l"});
  EXPECT_EQ(pt.pt.net, SequenceNet::kTransformer);
  EXPECT_EQ(pt.pt.embd, 256);
  EXPECT_EQ(pt.pt.heads, 4);
  EXPECT_EQ(pt.pt.layers, 1);
  EXPECT_FALSE(pt.pt.weighted_sum);
  EXPECT_DOUBLE_EQ(pt.pt.lr, 1e-4);
  EXPECT_EQ(pt.pt.seq_len, 25);
  EXPECT_DOUBLE_EQ(pt.data.reward_shift, 0.5);
  EXPECT_DOUBLE_EQ(pt.iql.expectile, 0.7);
  const auto lstm =
      ComposeOfflineConfig(ConfigDir(), {"dataset=x.hdf5", "method=lstm", "labels=l"});
  EXPECT_EQ(lstm.lstm.net, SequenceNet::kLstm);
  EXPECT_EQ(lstm.lstm.embd, 256);
  EXPECT_DOUBLE_EQ(lstm.lstm.lr, 1e-3);  // PT's NMR: Adam at a constant 1e-3
  EXPECT_DOUBLE_EQ(lstm.lstm.peak_factor, 1.0);
  EXPECT_DOUBLE_EQ(lstm.lstm.weight_decay, 0.0);
  EXPECT_DOUBLE_EQ(lstm.reward.heldout, 0.1);
  // seer: mr's model with SEER's λ = 0.05, the IQL backbone, Q_ξ with β = 6, η = 0.3 (the
  // sweep's, results/offline/sweep), τ_reg = 1, the in-sample regularizer.
  const auto seer =
      ComposeOfflineConfig(ConfigDir(), {"dataset=x.hdf5", "method=seer", "labels=l"});
  EXPECT_DOUBLE_EQ(seer.reward.label_smoothing, 0.05);
  EXPECT_DOUBLE_EQ(seer.data.reward_shift, 0.5);
  EXPECT_DOUBLE_EQ(seer.iql.expectile, 0.7);
  EXPECT_DOUBLE_EQ(seer.iql.temperature, 3.0);
  EXPECT_DOUBLE_EQ(seer.offline_seer.eta, 0.3);
  EXPECT_DOUBLE_EQ(seer.offline_seer.beta, 6.0);
  EXPECT_DOUBLE_EQ(seer.offline_seer.tau_reg, 1.0);
  EXPECT_EQ(seer.offline_seer.reg, "awr");
  EXPECT_TRUE(fs::path(seer.labels).is_absolute());
  try {
    ComposeOfflineConfig(ConfigDir(),
                         {"dataset=x", "method=seer", "labels=l", "offline_seer.reg=forward"});
    ADD_FAILURE() << "offline_seer.reg=forward accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("offline_seer.reg"), std::string::npos) << e.what();
  }
  try {
    ComposeOfflineConfig(ConfigDir(), {"dataset=x", "method=seer"});
    ADD_FAILURE() << "seer without labels accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("config key 'labels': required"), std::string::npos)
        << e.what();
  }
}

TEST(OfflineReward, PearsonCorrelationOnHandComputedNumbers) {
  // a − ā = (−1, 0, 1), b − b̄ = (−7/3, −1/3, 8/3): 5 / √(2 · 38/3).
  const std::vector<float> a = {1, 2, 3}, b = {2, 4, 7};
  EXPECT_NEAR(PearsonCorrelation(a, b), 5 / std::sqrt(2 * 38.0 / 3), 1e-12);
  const std::vector<float> c = {1, 1, 1};
  EXPECT_TRUE(std::isnan(PearsonCorrelation(a, c)));
  const std::vector<float> minus = {3, 2, 1};
  EXPECT_NEAR(PearsonCorrelation(a, minus), -1.0, 1e-12);
}

std::string ErrorOf(const std::vector<std::string>& overrides) {
  try {
    OfflineTrainer t(ComposeOfflineConfig(ConfigDir(), overrides));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(OfflineTrainer, BadInputNamesTheFileAndTheKey) {
  // Another task's dimensions: hopper's 11 / 3 against the point mass's 1 / 1.
  const std::string hopper = Fixture("hopper_tiny.hdf5");
  std::string e = ErrorOf({"task=debug-pointmass", "dataset=" + hopper});
  EXPECT_NE(e.find("hopper_tiny.hdf5"), std::string::npos) << e;
  EXPECT_NE(e.find("observation"), std::string::npos) << e;
  // NaN values and a missing key.
  e = ErrorOf({"task=gym-hopper", "dataset=" + Fixture("bad_nan.hdf5")});
  EXPECT_NE(e.find("bad_nan.hdf5"), std::string::npos) << e;
  e = ErrorOf({"task=gym-hopper", "dataset=" + Fixture("bad_missing_actions.hdf5")});
  EXPECT_NE(e.find("actions"), std::string::npos) << e;
  e = ErrorOf({"task=gym-hopper", "dataset=/nonexistent/d.hdf5"});
  EXPECT_NE(e.find("/nonexistent/d.hdf5"), std::string::npos) << e;
  // A discrete task.
  e = ErrorOf({"task=debug-chain-8", "dataset=" + hopper});
  EXPECT_NE(e.find("'task'"), std::string::npos) << e;
  // The fixture itself is fine for hopper.
  EXPECT_EQ(ErrorOf({"task=gym-hopper", "dataset=" + hopper}), "");
}

TEST(OfflineTrainer, MrBadInputNamesTheKeyAndWritesNothing) {
  const auto root = Root("mr_bad");
  const fs::path a_dir = root / "a", b_dir = root / "b";
  fs::create_directories(a_dir);
  fs::create_directories(b_dir);
  const std::string a = WritePointMassDataset(a_dir, 20, 0.5, 1);
  const std::string b = WritePointMassDataset(b_dir, 20, 0.5, 2);
  const std::string labels_a = WritePointMassLabels(root, a, 20, 1, false);
  const std::string runs = "runs_dir=" + (root / "runs").string();
  const std::vector<std::string> base = {"task=debug-pointmass", runs};
  // Labels of another dataset: the label file and its checksum key are named.
  std::string e = ErrorOf(With(base, {"method=mr", "dataset=" + b, "labels=" + labels_a}));
  EXPECT_NE(e.find("'labels'"), std::string::npos) << e;
  EXPECT_NE(e.find(labels_a), std::string::npos) << e;
  EXPECT_NE(e.find("dataset_xxh64"), std::string::npos) << e;
  // seer reads its labels the same way.
  e = ErrorOf(With(base, {"method=seer", "dataset=" + b, "labels=" + labels_a}));
  EXPECT_NE(e.find("'labels'"), std::string::npos) << e;
  EXPECT_NE(e.find("dataset_xxh64"), std::string::npos) << e;
  // mr without labels=, and a missing label file.
  e = ErrorOf(With(base, {"method=mr", "dataset=" + a}));
  EXPECT_NE(e.find("config key 'labels': required"), std::string::npos) << e;
  e = ErrorOf(With(base, {"method=mr", "dataset=" + a, "labels=/nonexistent/x.labels"}));
  EXPECT_NE(e.find("/nonexistent/x.labels"), std::string::npos) << e;
  // Labels given to a method that trains on the true reward.
  for (const char* m : {"iql", "td3bc"}) {
    e = ErrorOf(With(base, {std::string("method=") + m, "dataset=" + a, "labels=" + labels_a}));
    EXPECT_NE(e.find("config key 'labels'"), std::string::npos) << e;
    EXPECT_NE(e.find(std::string("method '") + m + "'"), std::string::npos) << e;
  }
  // State normalisation with a learner that acts on raw states.
  e = ErrorOf(With(base, {"method=iql", "dataset=" + a, "data.normalize_states=true"}));
  EXPECT_NE(e.find("config key 'data.normalize_states'"), std::string::npos) << e;
  // A label budget above the file's 20 pairs, for a reward model and for ipl.
  for (const char* m : {"mr", "ipl"}) {
    e = ErrorOf(With(base, {std::string("method=") + m, "dataset=" + a, "labels=" + labels_a,
                            "reward.queries=21", "ipl.feedback_steps=10"}));
    EXPECT_NE(e.find("config key 'reward.queries'"), std::string::npos) << m << ": " << e;
    EXPECT_NE(e.find("holds 20"), std::string::npos) << m << ": " << e;
  }
  // A pair whose segment runs past the data, or crosses a trajectory end: the file is
  // well-formed (seer's writer, its own checksum), the dataset refuses it.
  {
    const data::D4rlDataset d = data::ReadD4rl(a);
    const data::TransitionStore view = data::QLearningView(d);
    data::OfflineLabels l = data::ParseLabels(labels_a);
    const int64_t past = view.size - 3;
    int64_t crossing = -1;
    for (int64_t s = 0; s + 10 <= view.size && crossing < 0; ++s) {
      if (!data::CheckSegment(view, s, 10).empty()) crossing = s;
    }
    ASSERT_GE(crossing, 0);
    for (const int64_t bad : {past, crossing}) {
      SCOPED_TRACE("segment start " + std::to_string(bad));
      l.pairs[7].start_2 = bad;
      const std::string path = (root / ("bad_" + std::to_string(bad) + ".labels")).string();
      data::WriteLabels(path, l);
      for (const char* m : {"mr", "seer", "ipl"}) {
        e = ErrorOf(With(base, {std::string("method=") + m, "dataset=" + a, "labels=" + path,
                                "ipl.feedback_steps=10"}));
        EXPECT_NE(e.find("'labels'"), std::string::npos) << m << ": " << e;
        EXPECT_NE(e.find(path), std::string::npos) << m << ": " << e;
        EXPECT_NE(e.find(std::to_string(bad)), std::string::npos) << m << ": " << e;
      }
    }
  }
  // The labels fit their own dataset.
  EXPECT_EQ(ErrorOf(With(base, {"method=mr", "dataset=" + a, "labels=" + labels_a})), "");
  EXPECT_FALSE(fs::exists(root / "runs"));
}

// ---- Runs -------------------------------------------------------------------------------------

const std::vector<std::string> kSmallIql = {
    "method=iql",         "train.steps=40", "train.eval_every=10", "train.eval_episodes=2",
    "train.value_tail=5", "train.batch=32", "iql.hidden=16",       "data.reward_scale=20"};
const std::vector<std::string> kSmallMr = {
    "method=mr",          "train.steps=40",   "train.eval_every=10", "train.eval_episodes=2",
    "train.value_tail=5", "train.batch=32",   "iql.hidden=16",       "data.reward_scale=20",
    "reward.members=2",   "reward.hidden=16", "reward.epochs=10",    "reward.batch=16"};
const std::vector<std::string> kSmallSeer = {
    "method=seer",           "train.steps=40",   "train.eval_every=10", "train.eval_episodes=2",
    "train.value_tail=5",    "train.batch=32",   "iql.hidden=16",       "data.reward_scale=20",
    "reward.members=2",      "reward.hidden=16", "reward.epochs=10",    "reward.batch=16",
    "offline_seer.hidden=16"};
const std::vector<std::string> kSmallPt = {
    "method=pt",          "train.steps=40", "train.eval_every=10", "train.eval_episodes=2",
    "train.value_tail=5", "train.batch=32", "iql.hidden=16",       "data.reward_scale=20",
    "pt.embd=16",         "pt.heads=2",     "pt.pref_attn_embd=8", "pt.epochs=4",
    "pt.batch=16",        "pt.seq_len=5"};
const std::vector<std::string> kSmallLstm = {
    "method=lstm",        "train.steps=40", "train.eval_every=10", "train.eval_episodes=2",
    "train.value_tail=5", "train.batch=32", "iql.hidden=16",       "data.reward_scale=20",
    "lstm.embd=16",       "lstm.epochs=4",  "lstm.batch=16",       "lstm.seq_len=5"};
const std::vector<std::string> kSmallIpl = {
    "method=ipl",          "train.steps=40", "train.eval_every=10", "train.eval_episodes=2",
    "train.value_tail=5",  "train.batch=32", "iql.hidden=16",       "ipl.feedback_pairs=4",
    "ipl.feedback_steps=6"};
const std::vector<std::string> kSmallTd3bc = {
    "method=td3bc",       "train.steps=40", "train.eval_every=10", "train.eval_episodes=2",
    "train.value_tail=5", "train.batch=32", "td3bc.hidden=16"};

TEST(OfflineTrainer, WritesCompleteRunDirectory) {
  const auto root = Root("complete");
  const std::string data = WritePointMassDataset(root, 20, 0.5, 1);
  auto t = NewRun(root, data, "r", kSmallIql);
  ASSERT_EQ(t->Run(), OfflineTrainer::Outcome::kFinished);
  const fs::path dir = root / "runs/debug-pointmass/iql/r";
  for (const char* f : {"config.yaml", "eval.csv", "train.csv", "updates.csv", "values.csv",
                        "log.txt", "random_baseline.csv", "checkpoints/LATEST"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  const CsvTable eval = ReadCsv((dir / "eval.csv").string());
  ASSERT_EQ(eval.rows.size(), 4u);
  EXPECT_EQ(eval.rows.back()[eval.Column("step")], 40);
  EXPECT_TRUE(std::isnan(eval.rows[0][eval.Column("d4rl_score")]));  // no D4RL reference
  const CsvTable updates = ReadCsv((dir / "updates.csv").string());
  for (const char* k : {"value_loss", "critic_loss", "actor_loss", "weight", "actor_lr"}) {
    EXPECT_GE(updates.Column(k), 0) << k;
  }
  // The cosine schedule ends with the run: the last period's mean lr is a few % of the start's.
  EXPECT_LT(updates.rows.back()[updates.Column("actor_lr")], 0.1 * 3e-4);
  EXPECT_NE(Read(dir / "config.yaml").find("expectile: 0.7"), std::string::npos);
  // `seer offline eval` repeats the last evaluation from the checkpoint alone.
  const auto report = EvaluateOfflineRun(dir.string(), 0);
  EXPECT_EQ(report.step, 40);
  EXPECT_EQ(report.eval.mean_return, eval.rows.back()[eval.Column("true_episode_reward")]);
}

// The scored states: every step of a terminated episode, all but the last `tail` of a cut one.
TEST(OfflineValues, StatesScoredOnHandMadeEpisodes) {
  // Episodes: steps 0–2 terminated, 3–6 cut by the time limit, 7–8 cut.
  const std::vector<uint8_t> end = {0, 0, 1, 0, 0, 0, 1, 0, 1};
  const std::vector<uint8_t> terminated = {0, 0, 1, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(OfflineValueStates(end, terminated, 2), (std::vector<int64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(OfflineValueStates(end, terminated, 0),
            (std::vector<int64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(OfflineValueStates(end, terminated, 9), (std::vector<int64_t>{0, 1, 2}));
}

// With γ = 0, no reward transform and no tail left out, the Monte-Carlo return of the true
// reward is the evaluation's mean reward per step: the evaluation's return / 20 on the point
// mass's 20-step episodes. values.csv scores the evaluation's own episodes.
TEST(OfflineTrainer, ValuesScoreTheEvaluationEpisodesWithTheMethodsReward) {
  const auto root = Root("values");
  const std::string data = WritePointMassDataset(root, 20, 0.5, 4);
  NewRun(root, data, "g0",
         With(kSmallIql, {"iql.gamma=0", "data.normalize_reward=false", "train.value_tail=0"}))
      ->Run();
  const fs::path dir = root / "runs/debug-pointmass/iql/g0";
  const CsvTable eval = ReadCsv((dir / "eval.csv").string());
  const CsvTable values = ReadCsv((dir / "values.csv").string());
  ASSERT_EQ(values.rows.size(), eval.rows.size());
  for (size_t i = 0; i < values.rows.size(); ++i) {
    EXPECT_EQ(values.rows[i][0], eval.rows[i][0]);
    EXPECT_EQ(values.rows[i][values.Column("states")], 40);
    EXPECT_NEAR(values.rows[i][values.Column("mc_return")],
                eval.rows[i][eval.Column("true_episode_reward")] / 20, 1e-5);
  }
  // The dataset's reward transform (r · f, f = 20 / (max G − min G)) scales the same return.
  NewRun(root, data, "scaled", With(kSmallIql, {"iql.gamma=0", "train.value_tail=0"}))->Run();
  const CsvTable scaled = ReadCsv((root / "runs/debug-pointmass/iql/scaled/values.csv").string());
  const CsvTable scaled_eval =
      ReadCsv((root / "runs/debug-pointmass/iql/scaled/eval.csv").string());
  data::TransitionStore view = data::QLearningView(data::ReadD4rl(data));
  OfflinePreprocessing prep;
  prep.normalize_reward = true;
  prep.reward_scale = 20;
  const double f = OfflineTransitions(std::move(view), prep).reward_factor();
  for (size_t i = 0; i < scaled.rows.size(); ++i) {
    EXPECT_NEAR(scaled.rows[i][scaled.Column("mc_return")],
                f * scaled_eval.rows[i][scaled_eval.Column("true_episode_reward")] / 20, 1e-4);
  }
}

void ExpectResumeEqualsUninterrupted(const std::string& name, std::vector<std::string> settings) {
  const auto root = Root("resume_" + name);
  const std::string data = WritePointMassDataset(root, 20, 0.5, 2);
  const std::string method = settings[0].substr(7);
  if (OfflineMethodUsesLabels(method)) {
    settings.push_back("labels=" + WritePointMassLabels(root, data, 40, 2, false));
  }
  NewRun(root, data, "full", settings)->Run();
  {
    auto cut = NewRun(root, data, "cut", settings);
    cut->set_stop_at_step(25);  // stopped between evaluations: a checkpoint at 25
    ASSERT_EQ(cut->Run(), OfflineTrainer::Outcome::kInterrupted);
  }
  const fs::path base = root / "runs/debug-pointmass" / method;
  auto r = OfflineTrainer::Resume(RunDir::Open((base / "cut").string()), std::nullopt);
  EXPECT_EQ(r->step(), 25);
  ASSERT_EQ(r->Run(), OfflineTrainer::Outcome::kFinished);
  for (const char* f : {"eval.csv", "train.csv", "updates.csv", "values.csv"}) {
    EXPECT_EQ(Read(base / "full" / f), Read(base / "cut" / f)) << f;
  }
  // values.csv: a row per evaluation, 2 episodes of 20 steps less their 5-step tails scored;
  // Q_ξ only for seer.
  const CsvTable values = ReadCsv((base / "full/values.csv").string());
  ASSERT_EQ(values.rows.size(), 4u);
  for (const auto& row : values.rows) {
    EXPECT_EQ(row[values.Column("states")], 30);
    EXPECT_EQ(row[values.Column("episodes_terminated")], 0);
    EXPECT_TRUE(std::isfinite(row[values.Column("mc_return")]));
    EXPECT_TRUE(std::isfinite(row[values.Column("q_theta")]));
    EXPECT_EQ(std::isfinite(row[values.Column("q_xi")]), method == "seer");
  }
  if (OfflineMethodUsesLabels(method) && method != "ipl") {
    EXPECT_EQ(Read(base / "full/reward_model.csv"), Read(base / "cut/reward_model.csv"));
    EXPECT_NE(Read(base / "cut/log.txt").find("the run's reward model"), std::string::npos);
  }
}

TEST(OfflineTrainer, IqlResumeEqualsUninterrupted) {
  ExpectResumeEqualsUninterrupted("iql", kSmallIql);
}
TEST(OfflineTrainer, Td3BcResumeEqualsUninterrupted) {
  ExpectResumeEqualsUninterrupted("td3bc", kSmallTd3bc);
}
// The own normalisation: eval.csv's own_score is 100 (G − G_random) / (G_expert − G_random) with
// the run's random baseline and score.expert_return; without the key the column is absent; a
// resumed run and `seer offline eval` give the same scores.
TEST(OfflineTrainer, OwnScoreNormalisesByTheRandomBaselineAndTheGivenExpert) {
  const auto root = Root("own_score");
  const std::string data = WritePointMassDataset(root, 20, 0.5, 3);
  NewRun(root, data, "plain", kSmallIql)->Run();
  NewRun(root, data, "own", With(kSmallIql, {"score.expert_return=-3"}))->Run();
  const fs::path base = root / "runs/debug-pointmass/iql";
  EXPECT_LT(ReadCsv((base / "plain/eval.csv").string()).Column("own_score"), 0);
  const CsvTable eval = ReadCsv((base / "own/eval.csv").string());
  const CsvTable random = ReadCsv((base / "own/random_baseline.csv").string());
  const double g_random = random.rows[0][random.Column("true_episode_reward")];
  ASSERT_GE(eval.Column("own_score"), 0);
  for (const auto& row : eval.rows) {
    const double g = row[eval.Column("true_episode_reward")];
    EXPECT_NEAR(row[eval.Column("own_score")], 100.0 * (g - g_random) / (-3.0 - g_random), 1e-9);
  }
  // The other columns are the plain run's.
  const CsvTable plain = ReadCsv((base / "plain/eval.csv").string());
  EXPECT_EQ(plain.rows.back()[1], eval.rows.back()[1]);
  const auto report = EvaluateOfflineRun((base / "own").string(), 0);
  EXPECT_EQ(report.eval.own_score, eval.rows.back()[eval.Column("own_score")]);
}
TEST(OfflineTrainer, OwnScoreResumeEqualsUninterrupted) {
  ExpectResumeEqualsUninterrupted("iql_own", With(kSmallIql, {"score.expert_return=-3"}));
}

// The reward model is trained once, saved in every checkpoint, and the resumed run relabels the
// dataset with the saved one: it never trains again.
TEST(OfflineTrainer, MrResumeEqualsUninterrupted) {
  ExpectResumeEqualsUninterrupted("mr", kSmallMr);
}

// pt and lstm: the sequence model is trained once and saved; the resumed run relabels the dataset
// with PT's windowed inference from the saved model, bit for bit.
TEST(OfflineTrainer, PtResumeEqualsUninterrupted) {
  ExpectResumeEqualsUninterrupted("pt", kSmallPt);
}
TEST(OfflineTrainer, PtWeightedSumResumeEqualsUninterrupted) {
  ExpectResumeEqualsUninterrupted("pt_weighted", With(kSmallPt, {"pt.weighted_sum=true"}));
}
TEST(OfflineTrainer, LstmResumeEqualsUninterrupted) {
  ExpectResumeEqualsUninterrupted("lstm", kSmallLstm);
}

// Offline SEER's checkpoints add Q_ξ, V_ξ, V̄_ξ, their optimizers and (reverse_kl) the noise
// stream to mr's.
TEST(OfflineTrainer, SeerResumeEqualsUninterrupted) {
  ExpectResumeEqualsUninterrupted("seer", kSmallSeer);
}
TEST(OfflineTrainer, SeerReverseKlResumeEqualsUninterrupted) {
  ExpectResumeEqualsUninterrupted("seer_reverse_kl",
                                  With(kSmallSeer, {"offline_seer.reg=reverse_kl"}));
}

// IPL's checkpoints add the pair stream to IQL's networks and optimizers.
TEST(OfflineTrainer, IplResumeEqualsUninterrupted) {
  ExpectResumeEqualsUninterrupted("ipl", kSmallIpl);
}

TEST(OfflineTrainer, IplWritesCompleteRunDirectory) {
  const auto root = Root("ipl_complete");
  const std::string data = WritePointMassDataset(root, 20, 0.5, 1);
  const std::string labels = WritePointMassLabels(root, data, 50, 1, false);
  auto t = NewRun(root, data, "r", With(kSmallIpl, {"labels=" + labels}));
  ASSERT_EQ(t->Run(), OfflineTrainer::Outcome::kFinished);
  const fs::path dir = root / "runs/debug-pointmass/ipl/r";
  for (const char* f : {"config.yaml", "eval.csv", "train.csv", "updates.csv", "log.txt",
                        "random_baseline.csv", "checkpoints/LATEST"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  EXPECT_FALSE(fs::exists(dir / "reward_model.csv"));  // no reward model
  EXPECT_NE(Read(dir / "config.yaml").find("chi2_coeff: 0.5"), std::string::npos);
  // 50 pairs, 5 held out (reward.heldout 0.1), as mr would split them.
  EXPECT_NE(Read(dir / "log.txt").find("ipl: 50 labelled pairs"), std::string::npos);
  EXPECT_NE(Read(dir / "log.txt").find("45 for training, 5 held out"), std::string::npos);
  const CsvTable updates = ReadCsv((dir / "updates.csv").string());
  ASSERT_EQ(updates.rows.size(), 4u);
  for (const char* k : {"pref_loss", "chi2", "critic_loss", "pref_accuracy", "heldout_accuracy",
                        "r_fb", "r_data", "value_loss", "actor_loss", "actor_lr"}) {
    ASSERT_GE(updates.Column(k), 0) << k;
  }
  for (const auto& row : updates.rows) {
    const double acc = row[updates.Column("heldout_accuracy")];
    EXPECT_TRUE(acc >= 0 && acc <= 1) << acc;
  }
  const CsvTable eval = ReadCsv((dir / "eval.csv").string());
  const auto report = EvaluateOfflineRun(dir.string(), 0);
  EXPECT_EQ(report.step, 40);
  EXPECT_EQ(report.eval.mean_return, eval.rows.back()[eval.Column("true_episode_reward")]);
}

// Labels that are all equal (a calibrated equal share can leave an update without a decisive
// pair): the update has no accuracy to report, and the run goes on.
TEST(OfflineTrainer, IplTrainsOnEqualLabelsWithoutAnAccuracy) {
  const auto root = Root("ipl_equal");
  const std::string data = WritePointMassDataset(root, 20, 0.5, 1);
  const data::D4rlDataset d = data::ReadD4rl(data);
  const data::TransitionStore view = data::QLearningView(d);
  data::ScriptedLabelOptions o;
  o.pairs = 30;
  o.segment = 10;
  o.equal_share = 0.999;  // round(29.97) = 30: every pair
  const data::OfflineLabels l = data::MakeScriptedLabels(d, view, data, o);
  ASSERT_EQ(l.stats.equal, 30);
  const std::string labels = (root / "equal.labels").string();
  data::WriteLabels(labels, l);
  auto t = NewRun(root, data, "r", With(kSmallIpl, {"labels=" + labels}));
  ASSERT_EQ(t->Run(), OfflineTrainer::Outcome::kFinished);
  const CsvTable updates = ReadCsv((root / "runs/debug-pointmass/ipl/r/updates.csv").string());
  EXPECT_LT(updates.Column("pref_accuracy"), 0);
  EXPECT_LT(updates.Column("heldout_accuracy"), 0);
  EXPECT_GE(updates.Column("pref_loss"), 0);
}

TEST(OfflineTrainer, IplBadInputNamesTheKeyAndWritesNothing) {
  const auto root = Root("ipl_bad");
  const std::string data = WritePointMassDataset(root, 20, 0.5, 1);
  const std::string labels = WritePointMassLabels(root, data, 20, 1, false);
  const std::vector<std::string> base = {"task=debug-pointmass", "dataset=" + data,
                                         "runs_dir=" + (root / "runs").string(), "method=ipl"};
  // The preset's 64-step windows do not fit the 10-step segments.
  std::string e = ErrorOf(With(base, {"labels=" + labels}));
  EXPECT_NE(e.find("config key 'ipl.feedback_steps'"), std::string::npos) << e;
  EXPECT_NE(e.find("10"), std::string::npos) << e;
  e = ErrorOf(base);
  EXPECT_NE(e.find("config key 'labels': required"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(root / "runs"));
  EXPECT_EQ(ErrorOf(With(base, {"labels=" + labels, "ipl.feedback_steps=10"})), "");
}

TEST(OfflineTrainer, SeerWritesCompleteRunDirectory) {
  const auto root = Root("seer_complete");
  const std::string data = WritePointMassDataset(root, 20, 0.5, 1);
  const std::string labels = WritePointMassLabels(root, data, 50, 1, false);
  for (const std::string reg : {"awr", "reverse_kl"}) {
    auto t =
        NewRun(root, data, reg, With(kSmallSeer, {"labels=" + labels, "offline_seer.reg=" + reg}));
    ASSERT_EQ(t->Run(), OfflineTrainer::Outcome::kFinished);
    const fs::path dir = root / "runs/debug-pointmass/seer" / reg;
    for (const char* f : {"config.yaml", "eval.csv", "train.csv", "updates.csv", "log.txt",
                          "reward_model.csv", "random_baseline.csv", "checkpoints/LATEST"}) {
      EXPECT_TRUE(fs::exists(dir / f)) << reg << " " << f;
    }
    EXPECT_NE(Read(dir / "config.yaml").find("label_smoothing: 0.05"), std::string::npos);
    // IQL's statistics, Q_ξ's, the regularizer's and the policy's entropy.
    const CsvTable updates = ReadCsv((dir / "updates.csv").string());
    for (const char* k : {"value_loss", "critic_loss", "actor_loss", "weight", "xi_q_loss",
                          "xi_v_loss", "xi_q_mean", "xi_v_mean", "reg_loss", "entropy"}) {
      EXPECT_GE(updates.Column(k), 0) << reg << " " << k;
    }
    EXPECT_GE(updates.Column(reg == "awr" ? "reg_weight" : "kl"), 0) << reg;
    const CsvTable eval = ReadCsv((dir / "eval.csv").string());
    ASSERT_EQ(eval.rows.size(), 4u);
    const auto report = EvaluateOfflineRun(dir.string(), 0);
    EXPECT_EQ(report.step, 40);
    EXPECT_EQ(report.eval.mean_return, eval.rows.back()[eval.Column("true_episode_reward")]);
  }
}

// Without label smoothing and with η = 0, offline SEER is mr: the same reward model, the same
// relabelled dataset, the same IQL updates (Q_ξ learns beside them and is never read).
TEST(OfflineTrainer, SeerWithoutSmoothingAndRegularizerIsMrBitForBit) {
  const auto root = Root("seer_is_mr");
  const std::string data = WritePointMassDataset(root, 20, 0.5, 5);
  const std::string labels = WritePointMassLabels(root, data, 50, 5, false);
  NewRun(root, data, "r", With(kSmallMr, {"labels=" + labels}))->Run();
  NewRun(root, data, "r",
         With(kSmallSeer, {"labels=" + labels, "reward.label_smoothing=0", "offline_seer.eta=0"}))
      ->Run();
  const fs::path mr = root / "runs/debug-pointmass/mr/r";
  const fs::path seer = root / "runs/debug-pointmass/seer/r";
  for (const char* f : {"eval.csv", "train.csv", "reward_model.csv", "random_baseline.csv"}) {
    EXPECT_EQ(Read(mr / f), Read(seer / f)) << f;
  }
  const CsvTable a = ReadCsv((mr / "updates.csv").string());
  const CsvTable b = ReadCsv((seer / "updates.csv").string());
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (size_t c = 0; c < a.columns.size(); ++c) {
    const int cb = b.Column(a.columns[c]);
    ASSERT_GE(cb, 0) << a.columns[c];
    for (size_t r = 0; r < a.rows.size(); ++r) {
      EXPECT_EQ(a.rows[r][c], b.rows[r][cb]) << a.columns[c] << " row " << r;
    }
  }
  // With λ = 0.05 the reward model differs, so the check above is not vacuous.
  NewRun(root, data, "smoothed", With(kSmallSeer, {"labels=" + labels, "offline_seer.eta=0"}))
      ->Run();
  EXPECT_NE(Read(mr / "reward_model.csv"),
            Read(root / "runs/debug-pointmass/seer/smoothed/reward_model.csv"));
}

// `--resume RUN train.steps=N` extends the run, and config.yaml says so: rewritten atomically
// after the checkpoint has loaded, its header kept; a budget below the checkpoint's step is
// refused and changes nothing.
TEST(OfflineTrainer, ResumeWithMoreStepsRecordsThemInConfig) {
  const auto root = Root("more_steps");
  const std::string data = WritePointMassDataset(root, 20, 0.5, 6);
  const fs::path dir = root / "runs/debug-pointmass/iql/r";
  {
    std::vector<std::string> o = {"task=debug-pointmass", "dataset=" + data,
                                  "runs_dir=" + (root / "runs").string(), "name=r"};
    o.insert(o.end(), kSmallIql.begin(), kSmallIql.end());
    std::string yaml;
    OfflineConfig c = ComposeOfflineConfig(ConfigDir(), o, &yaml);
    OfflineTrainer t(c);
    t.Start(RunDir::Create(c.runs_dir, c.task, c.method, c.name), "# written by a test\n" + yaml);
    ASSERT_EQ(t.Run(), OfflineTrainer::Outcome::kFinished);
  }
  const std::string before = Read(dir / "config.yaml");
  EXPECT_THROW(OfflineTrainer::Resume(RunDir::Open(dir.string()), 30), Error);
  EXPECT_EQ(Read(dir / "config.yaml"), before);
  auto r = OfflineTrainer::Resume(RunDir::Open(dir.string()), 60);
  const std::string after = Read(dir / "config.yaml");
  EXPECT_EQ(after.rfind("# written by a test\n", 0), 0u) << after;
  EXPECT_EQ(LoadOfflineConfig((dir / "config.yaml").string()).train.steps, 60);
  // Only train.steps changed; IQL's cosine length stays the run's first budget.
  EXPECT_EQ(LoadOfflineConfig((dir / "config.yaml").string()).iql.schedule_steps, 40);
  EXPECT_EQ(WithTrainSteps(before, 60), after);
  ASSERT_EQ(r->Run(), OfflineTrainer::Outcome::kFinished);
  EXPECT_EQ(r->step(), 60);
  r.reset();  // its run directory's lock goes with it (one writer per run)
  // A later resume without an override keeps the extended budget.
  auto again = OfflineTrainer::Resume(RunDir::Open(dir.string()), std::nullopt);
  EXPECT_EQ(again->config().train.steps, 60);
  EXPECT_EQ(Read(dir / "config.yaml"), after);
}

TEST(OfflineTrainer, MrWritesCompleteRunDirectory) {
  const auto root = Root("mr_complete");
  const std::string data = WritePointMassDataset(root, 20, 0.5, 1);
  const std::string labels = WritePointMassLabels(root, data, 50, 1, false);
  auto t = NewRun(root, data, "r", With(kSmallMr, {"labels=" + labels}));
  ASSERT_EQ(t->Run(), OfflineTrainer::Outcome::kFinished);
  const fs::path dir = root / "runs/debug-pointmass/mr/r";
  for (const char* f : {"config.yaml", "eval.csv", "train.csv", "updates.csv", "log.txt",
                        "reward_model.csv", "checkpoints/LATEST"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  const CsvTable rm = ReadCsv((dir / "reward_model.csv").string());
  ASSERT_EQ(rm.rows.size(), 1u);
  // 50 pairs: round(0.1 · 50) = 5 held out.
  EXPECT_EQ(rm.rows[0][rm.Column("pairs")], 50);
  EXPECT_EQ(rm.rows[0][rm.Column("heldout_pairs")], 5);
  EXPECT_EQ(rm.rows[0][rm.Column("train_pairs")], 45);
  const double acc = rm.rows[0][rm.Column("heldout_accuracy")];
  EXPECT_TRUE(acc >= 0 && acc <= 1) << acc;
  EXPECT_TRUE(std::isfinite(rm.rows[0][rm.Column("reward_correlation")]));
  const std::string log = Read(dir / "log.txt");
  EXPECT_NE(log.find("held-out preference accuracy"), std::string::npos);
  EXPECT_NE(log.find("Pearson correlation with the true reward"), std::string::npos);
  // IQL's statistics, and the policy evaluates from its checkpoint alone.
  const CsvTable updates = ReadCsv((dir / "updates.csv").string());
  EXPECT_GE(updates.Column("value_loss"), 0);
  const CsvTable eval = ReadCsv((dir / "eval.csv").string());
  const auto report = EvaluateOfflineRun(dir.string(), 0);
  EXPECT_EQ(report.step, 40);
  EXPECT_EQ(report.eval.mean_return, eval.rows.back()[eval.Column("true_episode_reward")]);
}

// Held-out preference accuracy of the reward model on labels from the oracle teacher against the
// same pairs with their labels shuffled. The criterion, fixed before any run: 1000 pairs, so
// round(0.1 · 1000) = 100 are held out (equal labels, exact ties, are practically absent on
// continuous returns). A model that knows nothing scores Binomial(100, ½) / 100, mean 0.5 and
// standard deviation 0.05: shuffled labels must land within three of them, |acc − 0.5| ≤ 0.15;
// oracle labels must reach 0.8, six standard deviations above chance, and r̂ must correlate
// with the true reward (Pearson > 0.5). Only the reward model matters, so IQL runs one update.
TEST(OfflineReward, HeldOutAccuracyOracleAgainstShuffledLabels) {
  const auto root = Root("mr_accuracy");
  const std::string data = WritePointMassDataset(root, 300, 0.3, 7);
  const std::vector<std::string> s = {
      "method=mr",     "train.steps=1",        "train.eval_every=1", "train.eval_episodes=1",
      "iql.hidden=16", "data.reward_scale=20", "reward.hidden=32",   "reward.epochs=50"};
  double acc[2], corr[2], decisive[2];
  for (int shuffled = 0; shuffled < 2; ++shuffled) {
    const std::string name = shuffled ? "shuffled" : "oracle";
    const std::string labels =
        WritePointMassLabels(root, data, 1000, 7, shuffled, name + ".labels");
    auto t = NewRun(root, data, name, With(s, {"labels=" + labels}));
    ASSERT_EQ(t->Run(), OfflineTrainer::Outcome::kFinished);
    const CsvTable rm =
        ReadCsv((root / "runs/debug-pointmass/mr" / name / "reward_model.csv").string());
    acc[shuffled] = rm.rows[0][rm.Column("heldout_accuracy")];
    corr[shuffled] = rm.rows[0][rm.Column("reward_correlation")];
    decisive[shuffled] = rm.rows[0][rm.Column("heldout_decisive")];
    std::printf("%s labels: held-out accuracy %.3f over %.0f pairs, correlation %.3f\n",
                name.c_str(), acc[shuffled], decisive[shuffled], corr[shuffled]);
  }
  EXPECT_GE(decisive[0], 95);
  EXPECT_GE(decisive[1], 95);
  EXPECT_GE(acc[0], 0.8);
  EXPECT_GT(corr[0], 0.5);
  EXPECT_LE(std::abs(acc[1] - 0.5), 0.15);
}

TEST(OfflineTrainer, ResumeRefusesAnotherDataset) {
  const auto root = Root("other_dataset");
  const std::string data = WritePointMassDataset(root, 20, 0.5, 3);
  {
    auto t = NewRun(root, data, "r", kSmallIql);
    t->set_stop_at_step(15);
    t->Run();
  }
  WritePointMassDataset(root, 20, 0.5, 4);  // the same file name, other transitions
  try {
    OfflineTrainer::Resume(RunDir::Open((root / "runs/debug-pointmass/iql/r").string()),
                           std::nullopt);
    FAIL() << "resumed on another dataset";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not the one the run trained on"), std::string::npos)
        << e.what();
  }
}

// ---- Learning on a mixed-quality dataset ------------------------------------------------------
//
// 300 episodes of the point mass, 30% by the (noisy) expert and 70% uniformly random. Cloning the
// whole dataset — the same IQL actor trained with β = 0, every transition weighted 1 — learns
// the mixture's mean action, 0.3 of the expert's, and falls short; IQL and TD3+BC must use the
// rewards to pick out the expert's actions. The score of a method is the share of the gap
// between cloning and the expert (noise-free, on the same held-out episodes) that it closes:
//   score = (G_method − G_clone) / (G_expert − G_clone),
// "clearly above cloning" is score ≥ 0.5, and cloning itself must be poor: below half-way
// between the uniform random policy and the expert. Each seed generates its own dataset.
// The reward scale of IQL's normalisation is the episode length (20) instead of 1000: D4RL's
// 1000 is its episode length, so that the normalised per-step reward is of order 1 there too.
struct Scores {
  double method = 0, clone = 0, expert = 0, random = 0;
};

double FinalReturn(const fs::path& root, const std::string& data, const std::string& name,
                   std::vector<std::string> settings) {
  auto t = NewRun(root, data, name, settings);
  EXPECT_EQ(t->Run(), OfflineTrainer::Outcome::kFinished);
  return t->last_eval()->mean_return;
}

const std::vector<std::string> kLearn = {"train.steps=3000", "train.eval_every=3000",
                                         "train.eval_episodes=50", "train.batch=256"};

void ExpectBeatsCloning(const std::string& method, const std::vector<std::string>& settings) {
  int passed = 0;
  for (int seed = 1; seed <= 3; ++seed) {
    const auto root = Root("learn_" + method + std::to_string(seed));
    const std::string data = WritePointMassDataset(root, 300, 0.3, 100 + seed);
    const std::string s = "seed=" + std::to_string(seed);
    Scores g;
    g.method =
        FinalReturn(root, data, "method", With(With({"method=" + method, s}, kLearn), settings));
    g.clone = FinalReturn(
        root, data, "clone",
        With({"method=iql", s, "iql.temperature=0", "iql.hidden=64", "data.reward_scale=20"},
             kLearn));
    // The expert and the random policy on the same held-out episodes as every evaluation.
    auto env = MakeEnv("debug-pointmass");
    ExpertAgent expert;
    Rng rng(0);
    g.expert = Evaluate(*env, expert, 50, rng).mean_return;
    auto random = MakeAgent("random", env->spec());
    g.random = Evaluate(*env, *random, 50, rng).mean_return;
    const double score = (g.method - g.clone) / (g.expert - g.clone);
    const double clone_share = (g.clone - g.random) / (g.expert - g.random);
    std::printf(
        "%s seed %d: return %.3f, cloning %.3f, expert %.3f, random %.3f; score %.3f, "
        "cloning at %.3f of random→expert\n",
        method.c_str(), seed, g.method, g.clone, g.expert, g.random, score, clone_share);
    EXPECT_LT(clone_share, 0.5) << "cloning should be poor on this dataset (seed " << seed << ")";
    passed += score >= 0.5;
  }
  EXPECT_EQ(passed, 3) << method << " closed half the gap from cloning to the expert in " << passed
                       << " of 3 seeds";
}

TEST(OfflineLearning, IqlBeatsCloningOnMixedQualityData) {
  ExpectBeatsCloning("iql", {"iql.hidden=64", "data.reward_scale=20"});
}
TEST(OfflineLearning, Td3BcBeatsCloningOnMixedQualityData) {
  ExpectBeatsCloning("td3bc", {"td3bc.hidden=64"});
}

// Offline SEER learns its reward from the labels: with oracle labels it must pick out the
// expert's actions, with the same pairs' labels shuffled (a reward that knows nothing, r̂ nearly
// constant) it cannot. Same dataset, scores and cloning baseline as above; 1000 pairs of
// 10-transition segments as the reward model's accuracy test. The criterion, fixed before any
// run: in 3 of 3 seeds oracle labels close ≥ 0.5 of the gap from cloning to the expert and at
// least 0.25 more of it than shuffled labels.
void ExpectOracleLabelsBeatShuffled(const std::string& method,
                                    const std::vector<std::string>& method_settings) {
  int passed = 0;
  for (int seed = 1; seed <= 3; ++seed) {
    const auto root = Root("learn_" + method + std::to_string(seed));
    const std::string data = WritePointMassDataset(root, 300, 0.3, 100 + seed);
    const std::string s = "seed=" + std::to_string(seed);
    const auto settings = With(With({"method=" + method, s}, method_settings), kLearn);
    double g[2];
    for (int shuffled = 0; shuffled < 2; ++shuffled) {
      const std::string name = shuffled ? "shuffled" : "oracle";
      const std::string labels =
          WritePointMassLabels(root, data, 1000, 100 + seed, shuffled, name + ".labels");
      g[shuffled] = FinalReturn(root, data, name, With(settings, {"labels=" + labels}));
    }
    const double clone = FinalReturn(
        root, data, "clone",
        With({"method=iql", s, "iql.temperature=0", "iql.hidden=64", "data.reward_scale=20"},
             kLearn));
    auto env = MakeEnv("debug-pointmass");
    ExpertAgent expert;
    Rng rng(0);
    const double g_expert = Evaluate(*env, expert, 50, rng).mean_return;
    const double oracle = (g[0] - clone) / (g_expert - clone);
    const double shuffled = (g[1] - clone) / (g_expert - clone);
    std::printf(
        "%s seed %d: oracle labels %.3f (score %.3f), shuffled %.3f (score %.3f), "
        "cloning %.3f, expert %.3f\n",
        method.c_str(), seed, g[0], oracle, g[1], shuffled, clone, g_expert);
    passed += oracle >= 0.5 && oracle - shuffled >= 0.25;
  }
  EXPECT_EQ(passed, 3) << method << ": oracle labels beat shuffled ones in " << passed
                       << " of 3 seeds";
}

TEST(OfflineLearning, SeerOracleLabelsBeatShuffledLabels) {
  ExpectOracleLabelsBeatShuffled("seer",
                                 {"iql.hidden=64", "offline_seer.hidden=64", "data.reward_scale=20",
                                  "reward.hidden=32", "reward.epochs=50"});
}

// IPL learns from the labels alone (it never reads a reward): with oracle labels it must pick out
// the expert's actions, with the same pairs' labels shuffled it cannot. The dataset, scores,
// cloning baseline and criterion are offline SEER's above, fixed before any run; IPL's own
// settings are its preset's, with windows of the whole 10-step segments.
TEST(OfflineLearning, IplOracleLabelsBeatShuffledLabels) {
  ExpectOracleLabelsBeatShuffled("ipl", {"iql.hidden=64", "ipl.feedback_steps=10"});
}

}  // namespace
}  // namespace seer
