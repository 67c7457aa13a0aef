// End-to-end test of seer dataset make on a tiny SAC run (gym-hopper, 3000 steps, 32-wide
// networks): the run is interrupted and resumed by make, every kind is made, and the files have
// D4RL's structure (h5ls -r against the h5py fixture), medium-replay's rows are the training
// episodes of train.csv, medium-expert is medium ‖ expert. Plus the timeouts of
// TransitionsToD4rl on hand-made transitions.
#include "seer/data/make.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>

#include <unistd.h>

#include "seer/core/csv.h"
#include "seer/core/error.h"
#include "seer/data/labels.h"
#include "seer/train/trainer.h"

namespace fs = std::filesystem;

namespace seer::data {
namespace {

std::string SourceDir() {
  const char* root = std::getenv("SEER_SOURCE_DIR");
  return root != nullptr ? root : ".";
}

std::string Shell(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return "popen failed";
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe.get())) > 0) out.append(buf.data(), n);
  return out;
}

// h5ls -r's lines without metadata/, sizes replaced by N: the structure of a file.
std::string Structure(const std::string& path) {
  std::istringstream in(Shell("h5ls -r " + path));
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find("metadata") != std::string::npos) continue;
    std::string s;
    bool digits = false;
    for (char c : line) {
      if (std::isdigit(static_cast<unsigned char>(c))) {
        if (!digits) s += 'N';
        digits = true;
      } else {
        s += c;
        digits = false;
      }
    }
    // h5ls pads names into columns; collapse the spaces.
    std::string t;
    for (char c : s) {
      if (c == ' ' && !t.empty() && t.back() == ' ') continue;
      t += c;
    }
    out += t + "\n";
  }
  return out;
}

TEST(TransitionsToD4rl, TimeoutsAtCutsAndAtTheEnd) {
  // 2500 steps: a 1000-step episode cut by the limit, one ending in a terminal at row 1500,
  // and an unfinished one of 999 steps.
  const int64_t n = 2500;
  std::vector<float> obs(n), next(n), act(n, 0.0f), rew(n, 1.0f);
  std::vector<uint8_t> term(n, 0);
  term[1500] = 1;
  for (int64_t i = 0; i < n; ++i) obs[i] = static_cast<float>(i);
  for (int64_t i = 0; i < n; ++i) next[i] = i + 1 < n ? obs[i + 1] : -1.0f;
  next[999] = -5.0f;  // the state the limit cut, not the next episode's start
  const D4rlDataset d = TransitionsToD4rl(1, 1, obs, act, rew, next, term, 1000);
  std::vector<int64_t> timeouts;
  for (int64_t i = 0; i < n; ++i) {
    if (d.timeouts[i]) timeouts.push_back(i);
  }
  EXPECT_EQ(timeouts, (std::vector<int64_t>{999, 2499}));
  EXPECT_EQ(d.terminals[1500], 1);
  EXPECT_EQ(d.next_observations[999], -5.0f);

  // A break inside an episode is an error naming the row.
  next[10] = 99.0f;
  try {
    TransitionsToD4rl(1, 1, obs, act, rew, next, term, 1000);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("row 10's next observation"), std::string::npos);
  }
}

class DatasetMake : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs the tests of this binary in parallel processes.
    root_ = fs::temp_directory_path() /
            ("seer_dataset_make_test_" + std::to_string(static_cast<long>(getpid())));
    fs::remove_all(root_);
    const std::vector<std::string> o = {
        "task=gym-hopper", "method=sac", "seed=3", "train.steps=3000", "train.seed_steps=500",
        "train.actor_every=1000", "train.eval_every=1000", "train.eval_episodes=2",
        "train.value_states=0", "agent.hidden=32", "agent.batch=32",
        "runs_dir=" + root_.string(), "name=sac"};
    std::string yaml;
    RunConfig c = ComposeRunConfig(SourceDir() + "/configs", o, &yaml);
    auto t = std::make_unique<Trainer>(c, RunDir::Create(c.runs_dir, c.task, c.method, c.name),
                                       yaml);
    // Stopped half-way, as a signal would: make must resume it.
    t->set_stop_at_step(1500);
    ASSERT_EQ(t->Run(), Trainer::Outcome::kInterrupted);
    run_ = (root_ / "gym-hopper" / "sac" / "sac").string();
  }

  static void TearDownTestSuite() { fs::remove_all(root_); }

  static D4rlDataset Make(const std::string& kind, int64_t rows, uint64_t seed,
                          const std::string& out) {
    MakeOptions m;
    m.run = run_;
    m.task = "gym-hopper";
    m.kind = kind;
    m.rows = rows;
    m.seed = seed;
    m.eval_episodes = 2;
    m.out = (root_ / out).string();
    return MakeDataset(m, [](const std::string& line) { std::printf("%s\n", line.c_str()); });
  }

  static fs::path root_;
  static std::string run_;
};
fs::path DatasetMake::root_;
std::string DatasetMake::run_;

TEST_F(DatasetMake, EveryKindOnATinyRun) {
  // expert: make resumes the interrupted run to its end first.
  const D4rlDataset expert = Make("expert", 700, 4, "expert.hdf5");
  for (int step : {0, 1000, 2000, 3000}) {
    EXPECT_TRUE(fs::exists(run_ + "/actors/step_" + std::to_string(step) + ".ckpt")) << step;
  }
  const D4rlDataset e = ReadD4rl((root_ / "expert.hdf5").string());
  EXPECT_EQ(e.rows, 700);
  EXPECT_EQ(e.obs_dim, 11);
  EXPECT_EQ(e.act_dim, 3);
  EXPECT_EQ(e.nq, 6);
  EXPECT_EQ(e.nv, 6);
  EXPECT_EQ(e.float_type, FloatType::kFloat32);
  ASSERT_EQ(e.action_log_probs.size(), 700u);
  for (float lp : e.action_log_probs) EXPECT_TRUE(std::isfinite(lp));
  EXPECT_TRUE(e.terminals[699] || e.timeouts[699]);
  ASSERT_NE(e.FindMetadata("iteration"), nullptr);
  EXPECT_EQ(e.FindMetadata("iteration")->ints[0], 3000);
  // s′ of a row that ends no episode is the next row's s; qpos[1:] is the observation's head.
  for (int64_t i = 0; i + 1 < e.rows; ++i) {
    if (e.terminals[i] || e.timeouts[i]) continue;
    ASSERT_EQ(e.next_observations[i * 11], e.observations[(i + 1) * 11]) << i;
  }
  EXPECT_FLOAT_EQ(e.qpos[1], e.observations[0]);
  // D4RL's structure: h5ls -r prints the h5py fixture's lines (metadata aside).
  EXPECT_EQ(Structure((root_ / "expert.hdf5").string()),
            Structure(SourceDir() + "/src/seer/data/testdata/hopper_tiny.hdf5"));
  // Same seed, same file content.
  EXPECT_EQ(DatasetChecksum(Make("expert", 700, 4, "expert2.hdf5")), DatasetChecksum(expert));

  // Each save's evaluation equals the trainer's eval.csv at that step (same held-out episodes,
  // deterministic actions).
  const D4rlDataset medium = Make("medium", 300, 5, "medium.hdf5");
  const CsvTable evals = ReadCsv(run_ + "/eval.csv");
  const CsvTable returns = ReadCsv(run_ + "/actors/returns.csv");
  int matched = 0;
  for (const auto& row : returns.rows) {
    for (const auto& er : evals.rows) {
      if (er[evals.Column("step")] == row[returns.Column("step")]) {
        EXPECT_NEAR(er[evals.Column("true_episode_reward")], row[returns.Column("mean_return")],
                    1e-9);
        ++matched;
      }
    }
  }
  EXPECT_EQ(matched, 3);  // steps 1000, 2000, 3000 (no evaluation at step 0)
  // The online run's evaluations carry D4RL's score beside the return (hopper: gym's random
  // -20.272305 and expert 3234.3).
  ASSERT_GE(evals.Column("d4rl_score"), 0);
  for (const auto& er : evals.rows) {
    EXPECT_NEAR(er[evals.Column("d4rl_score")],
                100 * (er[evals.Column("true_episode_reward")] + 20.272305) / 3254.572305, 1e-9);
  }
  const int64_t medium_step = medium.FindMetadata("iteration")->ints[0];
  EXPECT_GT(medium_step, 0);
  // The medium rule: the first save after step 0 whose mean return reaches a third of the
  // expert's (the final save's).
  double final_return = NAN;
  for (const auto& row : returns.rows) {
    if (row[returns.Column("step")] == 3000) final_return = row[returns.Column("mean_return")];
  }
  ASSERT_TRUE(std::isfinite(final_return));
  for (const auto& row : returns.rows) {
    const double step = row[returns.Column("step")], r = row[returns.Column("mean_return")];
    if (step == 0) continue;
    if (step < medium_step) EXPECT_LT(r, final_return / 3) << "an earlier save qualifies: " << step;
    if (step == medium_step) EXPECT_GE(r, final_return / 3);
  }
  // Rollouts record the simulator state and the sampled actions' log-probabilities.
  ASSERT_EQ(medium.qpos.size(), 300u * 6);
  ASSERT_EQ(medium.qvel.size(), 300u * 6);
  ASSERT_EQ(medium.action_log_probs.size(), 300u);
  for (int64_t i : {0, 1, 150}) {
    EXPECT_FLOAT_EQ(medium.qpos[i * 6 + 1], medium.observations[i * 11]) << i;  // qpos[1:]
  }

  // medium-expert = medium ‖ expert with the same seed.
  const D4rlDataset ex = Make("expert", 300, 5, "expert3.hdf5");
  const D4rlDataset me = Make("medium-expert", 300, 5, "medium_expert.hdf5");
  ASSERT_EQ(me.rows, 600);
  EXPECT_TRUE(me.metadata.empty());
  EXPECT_EQ(DatasetChecksum(me), DatasetChecksum(Concatenate(medium, ex)));
  EXPECT_EQ(Structure((root_ / "medium_expert.hdf5").string()),
            Structure(SourceDir() + "/src/seer/data/testdata/hopper_tiny.hdf5"));

  // random: the step-0 actor sampling, not uniform actions: a uniform policy on [-1, 1]^3 has
  // the one log-density -3 log 2 everywhere; the untrained tanh-Gaussian's varies.
  const D4rlDataset random = Make("random", 200, 6, "random.hdf5");
  EXPECT_EQ(random.rows, 200);
  EXPECT_TRUE(random.metadata.empty());
  ASSERT_EQ(random.action_log_probs.size(), 200u);
  ASSERT_EQ(random.qpos.size(), 200u * 6);
  const auto [lp_min, lp_max] =
      std::minmax_element(random.action_log_probs.begin(), random.action_log_probs.end());
  for (float lp : random.action_log_probs) ASSERT_TRUE(std::isfinite(lp));
  EXPECT_GT(*lp_max - *lp_min, 0.1f) << "every action has the same log-probability";

  // medium-replay: every training transition up to the medium step, float64; its episodes
  // are train.csv's (lengths and true returns), then the unfinished one with a timeout.
  Make("medium-replay", 1, 0, "medium_replay.hdf5");
  const D4rlDataset mr = ReadD4rl((root_ / "medium_replay.hdf5").string());
  EXPECT_EQ(mr.rows, medium_step);
  EXPECT_EQ(mr.float_type, FloatType::kFloat64);
  const auto trajectories = SplitTrajectories(mr);
  const CsvTable train = ReadCsv(run_ + "/train.csv");
  size_t k = 0;
  for (const auto& row : train.rows) {
    if (row[train.Column("step")] > medium_step) break;
    ASSERT_LT(k, trajectories.size());
    EXPECT_EQ(trajectories[k].length(), row[train.Column("episode_length")]) << k;
    EXPECT_NEAR(trajectories[k].total_return, row[train.Column("true_episode_reward")], 1e-3) << k;
    EXPECT_EQ(trajectories[k].end, static_cast<int64_t>(row[train.Column("step")])) << k;
    ++k;
  }
  EXPECT_GT(k, 5u);
  if (k < trajectories.size()) {  // the unfinished episode at the medium step
    EXPECT_EQ(k + 1, trajectories.size());
    EXPECT_TRUE(trajectories.back().timed_out);
    EXPECT_EQ(trajectories.back().end, medium_step);
  }
  EXPECT_EQ(Structure((root_ / "medium_replay.hdf5").string()).find("infos"), std::string::npos);

  // Offline labels on the made dataset (segments of 10: the tiny run's episodes are short).
  const TransitionStore view = QLearningView(mr);
  ScriptedLabelOptions lo;
  lo.pairs = 20;
  lo.segment = 10;
  const OfflineLabels labels = MakeScriptedLabels(mr, view, "medium_replay.hdf5", lo);
  EXPECT_EQ(labels.stats.oracle_agreement(), 1.0);
}

// A fresh checkout has only the committed artefacts (results/offline/data/artefacts/<task>/):
// config.yaml, eval.csv, actors/returns.csv and the saves at step 0, at the medium step and at
// the end. From them make rebuilds every kind without training, the same bytes as from the
// whole run, and refuses a medium save that its deterministic rerun does not reproduce.
TEST_F(DatasetMake, RebuildsFromTheCommittedArtefacts) {
  const D4rlDataset medium = Make("medium", 300, 5, "whole_medium.hdf5");
  const D4rlDataset expert = Make("expert", 300, 5, "whole_expert.hdf5");
  const D4rlDataset random = Make("random", 100, 6, "whole_random.hdf5");
  const D4rlDataset replay = Make("medium-replay", 1, 0, "whole_mr.hdf5");
  const int64_t medium_step = medium.FindMetadata("iteration")->ints[0];

  const fs::path art = root_ / "artefacts";
  fs::remove_all(art);
  fs::create_directories(art / "actors");
  for (const char* f : {"config.yaml", "eval.csv", "actors/returns.csv"}) {
    fs::copy_file(fs::path(run_) / f, art / f);
  }
  for (int64_t s : {int64_t{0}, medium_step, int64_t{3000}}) {
    const std::string name = "actors/step_" + std::to_string(s) + ".ckpt";
    fs::copy_file(fs::path(run_) / name, art / name);
  }
  MakeOptions m;
  m.run = art.string();
  m.task = "gym-hopper";
  m.eval_episodes = 2;
  auto make = [&](const std::string& kind, int64_t rows, uint64_t seed) {
    m.kind = kind;
    m.rows = rows;
    m.seed = seed;
    m.out = (root_ / ("art_" + kind + ".hdf5")).string();
    return DatasetChecksum(MakeDataset(m, [](const std::string&) {}));
  };
  EXPECT_EQ(make("medium", 300, 5), DatasetChecksum(medium));
  EXPECT_EQ(make("expert", 300, 5), DatasetChecksum(expert));
  EXPECT_EQ(make("random", 100, 6), DatasetChecksum(random));
  EXPECT_FALSE(fs::exists(art / "checkpoints")) << "make trained the artefacts' run";
  // medium-replay: the rerun to the medium step, checked against the committed save.
  EXPECT_EQ(make("medium-replay", 1, 0), DatasetChecksum(replay));
  EXPECT_TRUE(fs::exists(art / "rerun"));

  // A committed medium save that the rerun does not reproduce is refused, naming both files.
  fs::remove_all(art / "rerun");
  const std::string save =
      (art / ("actors/step_" + std::to_string(medium_step) + ".ckpt")).string();
  fs::copy_file(art / "actors/step_0.ckpt", save, fs::copy_options::overwrite_existing);
  m.kind = "medium-replay";
  m.out = (root_ / "art_bad.hdf5").string();
  try {
    MakeDataset(m, [](const std::string&) {});
    FAIL() << "a medium save that the rerun does not reproduce was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("differs from " + save), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(m.out)) << "a refused dataset was written";
}

TEST(DatasetMakeArguments, BadArguments) {
  const fs::path root = fs::temp_directory_path() /
                        ("seer_dataset_make_args_" + std::to_string(static_cast<long>(getpid())));
  fs::remove_all(root);
  {
    // A run directory (config.yaml) that never trains.
    const std::vector<std::string> o = {"task=gym-hopper", "method=sac", "train.actor_every=1000",
                                        "runs_dir=" + root.string(), "name=sac"};
    std::string yaml;
    RunConfig c = ComposeRunConfig(SourceDir() + "/configs", o, &yaml);
    Trainer t(c, RunDir::Create(c.runs_dir, c.task, c.method, c.name), yaml);
  }
  const std::string run = (root / "gym-hopper" / "sac" / "sac").string();
  const auto error = [](MakeOptions m) {
    try {
      MakeDataset(m, [](const std::string&) {});
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  MakeOptions m;
  m.run = run;
  m.out = (root / "x.hdf5").string();
  m.kind = "mediun";
  EXPECT_NE(error(m).find("--kind: 'mediun' is not one of"), std::string::npos);
  m.kind = "expert";
  m.task = "gym-walker2d";
  EXPECT_NE(error(m).find("--task gym-walker2d: the run"), std::string::npos);
  m.task = "";
  m.run = (root / "nothing").string();
  EXPECT_NE(error(m).find("is not a run directory"), std::string::npos);
  EXPECT_FALSE(fs::exists(root / "x.hdf5"));
  fs::remove_all(root);
}

}  // namespace
}  // namespace seer::data
