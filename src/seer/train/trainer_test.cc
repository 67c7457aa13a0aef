// Tests for train/trainer: a complete run directory, determinism, resume equivalence.
#include "seer/train/trainer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "seer/core/csv.h"
#include "seer/core/error.h"
#include "seer/core/fs.h"

namespace fs = std::filesystem;

namespace seer {
namespace {

std::string ConfigDir() { return std::string(std::getenv("SEER_SOURCE_DIR")) + "/configs"; }

fs::path Root(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / "seer_trainer_test" / name;
  fs::remove_all(p);
  return p;
}

std::unique_ptr<Trainer> NewRun(const fs::path& root, const std::string& name,
                                std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"method=random", "seed=5", "train.steps=3000", "train.eval_every=1000",
                                "train.eval_episodes=3", "runs_dir=" + root.string(),
                                "name=" + name};
  o.insert(o.end(), extra.begin(), extra.end());
  std::string yaml;
  RunConfig c = ComposeRunConfig(ConfigDir(), o, &yaml);
  RunDir dir = RunDir::Create(c.runs_dir, c.task, c.method, c.name);
  return std::make_unique<Trainer>(c, std::move(dir), yaml);
}

TEST(Trainer, WritesCompleteRunDirectory) {
  const auto root = Root("complete");
  auto t = NewRun(root, "a");
  ASSERT_EQ(t->Run(), Trainer::Outcome::kFinished);
  const fs::path dir = root / "sokoban-push-5x5-1" / "random" / "a";
  for (const char* f : {"config.yaml", "train.csv", "eval.csv", "log.txt", "checkpoints/LATEST"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  // The random policy's score on the same 3 held-out episodes, written at the start.
  const CsvTable random = ReadCsv((dir / "random_baseline.csv").string());
  ASSERT_EQ(random.rows.size(), 1u);
  EXPECT_EQ(random.rows[0][random.Column("episodes")], 3);
  EXPECT_GE(random.rows[0][random.Column("true_episode_reward")], -12.0 - 1e-9);
  EXPECT_LE(random.rows[0][random.Column("success_rate")], 1.0);
  const std::string log = ReadTextFile((dir / "log.txt").string());
  EXPECT_NE(log.find("a uniform random policy on the 3 held-out episodes: return "),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("(a uniform random policy: "), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(dir / "curves.png") || log.find("no plot:") != std::string::npos);
  const CsvTable eval = ReadCsv((dir / "eval.csv").string());
  ASSERT_EQ(eval.rows.size(), 3u);
  EXPECT_EQ(eval.rows[0][eval.Column("step")], 1000);
  EXPECT_EQ(eval.rows[2][eval.Column("step")], 3000);
  const CsvTable train = ReadCsv((dir / "train.csv").string());
  for (const char* c : {"step", "episode", "episode_reward", "true_episode_reward",
                        "total_feedback", "labeled_feedback", "success"}) {
    EXPECT_GE(train.Column(c), 0) << c;
  }
  // Random play on 5x5 rooms: episodes end by truncation (120 steps) or by solving.
  ASSERT_GT(train.rows.size(), 20u);
  for (const auto& row : train.rows) {
    EXPECT_LE(row[train.Column("episode_length")], 120);
    EXPECT_GE(row[train.Column("true_episode_reward")], -12.0 - 1e-9);
  }
  // Only the newest 2 checkpoints are kept.
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints")) n += e.path().extension() == ".ckpt";
  EXPECT_EQ(n, 2);
}

TEST(Trainer, SameSeedSameMetrics) {
  const auto root = Root("determinism");
  NewRun(root, "a")->Run();
  NewRun(root, "b")->Run();
  const fs::path base = root / "sokoban-push-5x5-1" / "random";
  EXPECT_EQ(ReadTextFile((base / "a/train.csv").string()), ReadTextFile((base / "b/train.csv").string()));
  EXPECT_EQ(ReadTextFile((base / "a/eval.csv").string()), ReadTextFile((base / "b/eval.csv").string()));
  NewRun(root, "c", {"seed=6"})->Run();
  EXPECT_NE(ReadTextFile((base / "a/train.csv").string()), ReadTextFile((base / "c/train.csv").string()));
}

TEST(Trainer, ResumeEqualsUninterrupted) {
  const auto root = Root("resume");
  NewRun(root, "full")->Run();
  // A run stopped after its first checkpoint (step 1000), then resumed to the end. Rows written
  // after the checkpoint (up to step 1500 here) must be dropped and recomputed.
  {
    auto t = NewRun(root, "cut", {"train.steps=1500"});
    t->Run();
  }
  const fs::path base = root / "sokoban-push-5x5-1" / "random";
  // Make the 1500-step checkpoint disappear so resume starts from step 1000 as after a crash.
  fs::remove(base / "cut/checkpoints/step_1500.ckpt");
  WriteFileAtomic((base / "cut/checkpoints/LATEST").string(), std::string("step_1000.ckpt\n"));
  auto r = Trainer::Resume(RunDir::Open((base / "cut").string()), 3000);
  EXPECT_EQ(r->step(), 1000);
  ASSERT_EQ(r->Run(), Trainer::Outcome::kFinished);
  EXPECT_EQ(ReadTextFile((base / "full/train.csv").string()), ReadTextFile((base / "cut/train.csv").string()));
  EXPECT_EQ(ReadTextFile((base / "full/eval.csv").string()), ReadTextFile((base / "cut/eval.csv").string()));
  EXPECT_NE(ReadTextFile((base / "cut/log.txt").string()).find("resumed from"), std::string::npos);
}

// A short SEER run (DQN, preferences, graph memory, regularizer) at a test scale.
const std::vector<std::string> kSmallSeer = {
    "method=seer", "train.steps=2400", "train.seed_steps=400", "train.unsup_steps=200",
    "train.replay_capacity=3000",
    "pref.feedback_every=500", "pref.budget=40", "pref.sessions=4", "pref.reward_epochs=20",
    "pref.heldout_pairs=40", "agent.batch=32", "agent.target_update_every=400",
    "train.eval_every=800"};

std::string Read(const fs::path& p) { return ReadTextFile(p.string()); }

// Resume past a damaged newest checkpoint: a truncated file, a flipped bit and a LATEST naming a
// missing file each fall back to step_1000.ckpt, say so, and still end bit-identical.
TEST(Trainer, ResumeSkipsDamagedNewestCheckpoint) {
  const auto root = Root("damaged");
  NewRun(root, "full")->Run();
  const fs::path base = root / "sokoban-push-5x5-1" / "random";
  enum class Damage { kTruncate, kFlipBit, kMissing };
  int i = 0;
  for (Damage damage : {Damage::kTruncate, Damage::kFlipBit, Damage::kMissing}) {
    const std::string name = "cut" + std::to_string(i++);
    NewRun(root, name, {"train.steps=1500"})->Run();
    const fs::path ckpt = base / name / "checkpoints" / "step_1500.ckpt";
    ASSERT_TRUE(fs::exists(ckpt));
    std::vector<uint8_t> bytes = ReadFile(ckpt.string());
    if (damage == Damage::kTruncate) {
      bytes.resize(bytes.size() / 2);
      WriteFileAtomic(ckpt.string(), bytes);
    } else if (damage == Damage::kFlipBit) {
      bytes[bytes.size() - 100] ^= 0x10;
      WriteFileAtomic(ckpt.string(), bytes);
    } else {
      fs::remove(ckpt);
    }
    auto r = Trainer::Resume(RunDir::Open((base / name).string()), 3000);
    EXPECT_EQ(r->step(), 1000) << name;
    ASSERT_EQ(r->Run(), Trainer::Outcome::kFinished);
    EXPECT_EQ(Read(base / "full/train.csv"), Read(base / name / "train.csv")) << name;
    EXPECT_EQ(Read(base / "full/eval.csv"), Read(base / name / "eval.csv")) << name;
    const std::string log = Read(base / name / "log.txt");
    EXPECT_NE(log.find("skipped checkpoint " + ckpt.string()), std::string::npos) << log;
    EXPECT_NE(log.find("resumed from " + (base / name / "checkpoints/step_1000.ckpt").string()),
              std::string::npos)
        << log;
    if (damage == Damage::kMissing) {
      EXPECT_NE(log.find("named by checkpoints/LATEST but missing"), std::string::npos) << log;
    } else {
      EXPECT_TRUE(fs::exists(ckpt.string() + ".damaged")) << name;  // kept aside, out of rotation
    }
  }
  // No intact checkpoint: the error lists every file tried, and nothing is changed.
  const std::string name = "none";
  NewRun(root, name, {"train.steps=1500"})->Run();
  const std::string before = Read(base / name / "eval.csv");
  const std::string log_before = Read(base / name / "log.txt");
  for (const char* f : {"step_1000.ckpt", "step_1500.ckpt"}) {
    const fs::path ckpt = base / name / "checkpoints" / f;
    std::vector<uint8_t> bytes = ReadFile(ckpt.string());
    bytes.resize(10);
    WriteFileAtomic(ckpt.string(), bytes);
  }
  try {
    Trainer::Resume(RunDir::Open((base / name).string()), 3000, "the program's banner");
    FAIL() << "resumed without an intact checkpoint";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no intact checkpoint"), std::string::npos) << what;
    EXPECT_NE(what.find("step_1500.ckpt"), std::string::npos) << what;
    EXPECT_NE(what.find("step_1000.ckpt"), std::string::npos) << what;
  }
  EXPECT_EQ(before, Read(base / name / "eval.csv"));
  EXPECT_EQ(log_before, Read(base / name / "log.txt"));  // not even the banner
}

TEST(Trainer, SeerRunIsDeterministic) {
  const auto root = Root("seer_determinism");
  NewRun(root, "a", kSmallSeer)->Run();
  NewRun(root, "b", kSmallSeer)->Run();
  const fs::path base = root / "sokoban-push-5x5-1" / "seer";
  for (const char* f : {"train.csv", "eval.csv", "feedback.csv"}) {
    EXPECT_EQ(Read(base / "a" / f), Read(base / "b" / f)) << f;
  }
  // Every session asked its 10 queries; the budget of 40 was spent in 4 sessions.
  const CsvTable fb = ReadCsv((base / "a/feedback.csv").string());
  ASSERT_EQ(fb.rows.size(), 4u);
  // Seed steps, then 200 unsupervised steps, then a session every 500 steps.
  EXPECT_EQ(fb.rows[0][fb.Column("step")], 600);
  EXPECT_EQ(fb.rows[3][fb.Column("step")], 2100);
  EXPECT_EQ(fb.rows[3][fb.Column("labels")], 10);
  const CsvTable eval = ReadCsv((base / "a/eval.csv").string());
  EXPECT_EQ(eval.rows.back()[eval.Column("labeled_feedback")], 40);
  // updates.csv logs the graph's size and the share of Q̂ targets that bootstrapped 0 from a
  // state with no recorded action (decisions.md item 4; its counting is graph_memory_test's). The
  // replay holds every transition here, so the graph only grows.
  const CsvTable u = ReadCsv((base / "a/updates.csv").string());
  const int gv = u.Column("graph_vertices"), share = u.Column("graph_empty_bootstrap_share");
  ASSERT_GE(gv, 0);
  ASSERT_GE(share, 0);
  for (size_t r = 0; r < u.rows.size(); ++r) {
    EXPECT_GE(u.rows[r][gv], r > 0 ? u.rows[r - 1][gv] : 1.0) << "row " << r;
    EXPECT_GE(u.rows[r][share], 0.0);
    EXPECT_LE(u.rows[r][share], 1.0);
  }
}

TEST(Trainer, SeerResumeEqualsUninterrupted) {
  const auto root = Root("seer_resume");
  NewRun(root, "full", kSmallSeer)->Run();
  // Stopped mid-episode during the unsupervised phase (as by SIGTERM), then resumed from that
  // checkpoint: everything after it (sessions, graph, regularizer) is run again.
  {
    auto t = NewRun(root, "cut", kSmallSeer);
    t->set_stop_at_step(555);
    ASSERT_EQ(t->Run(), Trainer::Outcome::kInterrupted);
  }
  const fs::path base = root / "sokoban-push-5x5-1" / "seer";
  auto r = Trainer::Resume(RunDir::Open((base / "cut").string()), std::nullopt);
  EXPECT_EQ(r->step(), 555);
  ASSERT_EQ(r->Run(), Trainer::Outcome::kFinished);
  for (const char* f : {"train.csv", "eval.csv", "feedback.csv", "values.csv", "updates.csv"}) {
    EXPECT_EQ(Read(base / "full" / f), Read(base / "cut" / f)) << f;
  }
  const std::string log = Read(base / "cut/log.txt");
  EXPECT_NE(log.find("resumed from"), std::string::npos);
  EXPECT_NE(log.find("at step 555"), std::string::npos);
}

// SEER with an oracle teacher learns the chain task from at most 50 labels; the same run with
// each session's labels shuffled (negative control) does not.
std::vector<std::string> ChainSeer(const std::string& extra) {
  return {"task=debug-chain-8", "method=seer", "train.steps=6000", "train.seed_steps=500",
          "train.replay_capacity=10000", "pref.feedback_every=500", "pref.budget=50",
          "pref.sessions=5", "pref.segment=8", "pref.reward_epochs=50", "pref.heldout_pairs=50",
          "agent.lr=1e-3", "agent.batch=64", "agent.update_every=1", "agent.target_update_every=200",
          "agent.eps_fraction=0.3", "train.eval_every=1000", "train.eval_episodes=4", extra};
}

TEST(Trainer, SeerSolvesChainWithFiftyOracleLabels) {
  const auto root = Root("chain");
  NewRun(root, "oracle", ChainSeer("pref.shuffle_labels=false"))->Run();
  NewRun(root, "shuffled", ChainSeer("pref.shuffle_labels=true"))->Run();
  const fs::path base = root / "debug-chain-8" / "seer";
  const CsvTable good = ReadCsv((base / "oracle/eval.csv").string());
  const CsvTable bad = ReadCsv((base / "shuffled/eval.csv").string());
  const int sr = good.Column("success_rate"), fb = good.Column("labeled_feedback");
  EXPECT_LE(good.rows.back()[fb], 50);
  // Every held-out start reaches the goal with the learned reward ...
  EXPECT_EQ(good.rows.back()[sr], 1.0);
  // ... and not with shuffled labels.
  EXPECT_LT(bad.rows.back()[sr], 1.0);
  std::printf("chain: oracle success %.2f, shuffled success %.2f\n", good.rows.back()[sr],
              bad.rows.back()[sr]);
}

// Continuous SEER (SAC + Q_ξ + KL) with an oracle teacher drives the point mass to its goal with
// at most 100 labels; with each session's labels shuffled it does not.
std::vector<std::string> PointMassSeer(const std::string& extra) {
  return {"task=debug-pointmass", "method=seer", "train.steps=4000", "train.seed_steps=200",
          "train.unsup_steps=0", "train.replay_capacity=10000", "pref.feedback_every=400",
          "pref.budget=100", "pref.sessions=5", "pref.segment=10", "pref.reward_epochs=50",
          "pref.heldout_pairs=50", "agent.batch=64", "agent.hidden=64", "agent.sac_lr=1e-3",
          "train.eval_every=1000", "train.eval_episodes=5", extra};
}

TEST(Trainer, ContinuousSeerSolvesPointMassWithOracleLabels) {
  const auto root = Root("pointmass");
  NewRun(root, "oracle", PointMassSeer("pref.shuffle_labels=false"))->Run();
  NewRun(root, "shuffled", PointMassSeer("pref.shuffle_labels=true"))->Run();
  const fs::path base = root / "debug-pointmass" / "seer";
  const CsvTable good = ReadCsv((base / "oracle/eval.csv").string());
  const CsvTable bad = ReadCsv((base / "shuffled/eval.csv").string());
  const int sr = good.Column("success_rate"), fb = good.Column("labeled_feedback");
  const int ret = good.Column("true_episode_reward");
  std::printf("pointmass: oracle success %.2f return %.2f, shuffled success %.2f return %.2f\n",
              good.rows.back()[sr], good.rows.back()[ret], bad.rows.back()[sr],
              bad.rows.back()[ret]);
  EXPECT_LE(good.rows.back()[fb], 100);
  EXPECT_EQ(good.rows.back()[sr], 1.0);
  EXPECT_LT(bad.rows.back()[sr], 1.0);
  // The conservative critic was part of the run (checkpointed with it).
  EXPECT_NE(Read(base / "oracle/config.yaml").find("q_xi: true"), std::string::npos);
  // 20-step episodes leave no state before the value check's 500-step tail: no values.csv.
  EXPECT_FALSE(fs::exists(base / "oracle/values.csv"));
}

TEST(Trainer, ContinuousSeerResumeEqualsUninterrupted) {
  const auto root = Root("pointmass_resume");
  auto cfg = PointMassSeer("train.steps=1500");
  cfg.push_back("train.value_states=200");
  cfg.push_back("train.value_tail=5");
  NewRun(root, "full", cfg)->Run();
  {
    auto t = NewRun(root, "cut", cfg);
    t->set_stop_at_step(777);
    ASSERT_EQ(t->Run(), Trainer::Outcome::kInterrupted);
  }
  const fs::path base = root / "debug-pointmass" / "seer";
  auto r = Trainer::Resume(RunDir::Open((base / "cut").string()), std::nullopt);
  ASSERT_EQ(r->Run(), Trainer::Outcome::kFinished);
  for (const char* f : {"train.csv", "eval.csv", "feedback.csv", "updates.csv", "values.csv"}) {
    EXPECT_EQ(Read(base / "full" / f), Read(base / "cut" / f)) << f;
  }
  // The critic against the soft Monte-Carlo return, at every evaluation after the first session.
  const CsvTable v = ReadCsv((base / "full/values.csv").string());
  ASSERT_GE(v.rows.size(), 1u);
  for (const auto& row : v.rows) {
    EXPECT_EQ(row[v.Column("states")], 200);
    EXPECT_GT(row[v.Column("alpha")], 0);
    for (const char* col : {"soft_mc_return", "q_min", "q_mean", "mc_return", "q_xi"}) {
      EXPECT_TRUE(std::isfinite(row[v.Column(col)])) << col;
    }
    EXPECT_LE(row[v.Column("q_min")], row[v.Column("q_mean")]);
  }
  // SAC's temperature and policy entropy, and the KL term, are logged per evaluation period.
  const CsvTable u = ReadCsv((base / "full/updates.csv").string());
  for (const char* col : {"alpha", "entropy", "kl", "critic_loss", "q_xi_v_loss"}) {
    EXPECT_GE(u.Column(col), 0) << col;
  }
}

TEST(Trainer, ContinuousSeerRegularizesOnlyAfterTheUnsupervisedPhase) {
  // PEBBLE's unsupervised phase (steps 200-1200) comes before Algorithm 1's loop: neither Q_ξ nor
  // the KL toward π̂ takes part in it, yet their columns exist from the first row on.
  const auto root = Root("pointmass_unsup");
  auto cfg = PointMassSeer("train.steps=2000");
  cfg.push_back("train.unsup_steps=1000");
  NewRun(root, "a", cfg)->Run();
  const CsvTable u = ReadCsv((root / "debug-pointmass/seer/a/updates.csv").string());
  ASSERT_EQ(u.rows.size(), 2u);
  const int step = u.Column("step"), kl = u.Column("kl"), q = u.Column("q_xi_q_loss");
  ASSERT_GE(kl, 0);
  ASSERT_GE(q, 0);
  EXPECT_EQ(u.rows[0][step], 1000);
  EXPECT_TRUE(std::isnan(u.rows[0][kl]));
  EXPECT_TRUE(std::isnan(u.rows[0][q]));
  EXPECT_TRUE(std::isfinite(u.rows[1][kl]));
  EXPECT_TRUE(std::isfinite(u.rows[1][q]));
  EXPECT_TRUE(std::isfinite(u.rows[0][u.Column("entropy")]));
}

// r̂ of new transitions computed late, in blocks (the default), gives the same run, bit for bit,
// as computing it at every step: discrete SEER (graph, DQN, Sokoban) and continuous SEER (SAC,
// Q_ξ, point mass), each with reward learning in the middle of episodes.
TEST(Trainer, LateRewardsEqualEveryStepRewards) {
  const auto root = Root("late_rewards");
  struct Case {
    std::vector<std::string> config;
    std::string task, method;
  };
  // The third: MRN (its relabels after meta steps) with a replay of 300 rows, so that pending
  // rows wrap around the ring.
  auto mrn = PointMassSeer("train.steps=1500");
  for (auto& o : mrn) {
    if (o == "method=seer") o = "method=mrn";
    if (o == "train.replay_capacity=10000") o = "train.replay_capacity=300";
  }
  mrn.push_back("mrn.meta_steps=100");
  const Case cases[] = {{kSmallSeer, "sokoban-push-5x5-1", "seer"},
                        {PointMassSeer("train.steps=1500"), "debug-pointmass", "seer"},
                        {mrn, "debug-pointmass", "mrn"}};
  for (const Case& c : cases) {
    auto every_step = c.config;
    every_step.push_back("train.late_rewards=false");
    NewRun(root, "late", c.config)->Run();
    NewRun(root, "every", every_step)->Run();
    const fs::path base = root / c.task / c.method;
    for (const char* f : {"train.csv", "eval.csv", "feedback.csv", "updates.csv"}) {
      EXPECT_EQ(Read(base / "late" / f), Read(base / "every" / f)) << c.task << " " << f;
    }
  }
}

TEST(Trainer, AlphaTemperatureRegularizerNeedsSac) {
  const auto root = Root("tau_reg_alpha");
  auto cfg = PointMassSeer("method=seer-td3");
  cfg.push_back("seer.tau_reg_alpha=true");
  try {
    NewRun(root, "td3", cfg);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("seer.tau_reg_alpha"), std::string::npos) << e.what();
  }
  // With SAC it runs, and logs the KL.
  cfg = PointMassSeer("train.steps=700");
  cfg.push_back("seer.tau_reg_alpha=true");
  NewRun(root, "sac", cfg)->Run();
  const CsvTable u = ReadCsv((root / "debug-pointmass/seer/sac/updates.csv").string());
  EXPECT_TRUE(std::isfinite(u.rows.back()[u.Column("kl")]));
}

// ---- SURF and MRN on the point mass (docs/algorithms/surf.md, mrn.md) ------------------------

// PointMassSeer's schedule for another method (SURF's window and crop scaled to H = 10).
std::vector<std::string> PointMass(const std::string& method, std::vector<std::string> extra) {
  auto c = PointMassSeer("method=" + method);
  if (method == "surf") {
    // Test scale: windows of H ± 1, one unlabelled batch of 128 pairs per step, 30 passes'
    // worth of steps.
    for (const char* k : {"surf.window=1", "surf.crop=1", "surf.inv_label_ratio=5", "surf.mu=1",
                          "pref.reward_epochs=30"}) {
      c.push_back(k);
    }
  }
  if (method == "mrn") c.push_back("mrn.meta_steps=100");
  c.insert(c.end(), extra.begin(), extra.end());
  return c;
}

// Every column of `a`'s CSV has the same values in `b`'s (which may have more columns).
void ExpectSameColumns(const fs::path& a, const fs::path& b) {
  const CsvTable ta = ReadCsv(a.string()), tb = ReadCsv(b.string());
  ASSERT_EQ(ta.rows.size(), tb.rows.size()) << a;
  for (size_t c = 0; c < ta.columns.size(); ++c) {
    const int cb = tb.Column(ta.columns[c]);
    ASSERT_GE(cb, 0) << ta.columns[c];
    for (size_t r = 0; r < ta.rows.size(); ++r) {
      const double x = ta.rows[r][c], y = tb.rows[r][cb];
      EXPECT_TRUE(x == y || (std::isnan(x) && std::isnan(y)))
          << a.filename() << " " << ta.columns[c] << " row " << r << ": " << x << " vs " << y;
    }
  }
}

TEST(Trainer, SurfWithoutUnlabeledLossOrCropIsPebble) {
  // λ_u = 0, windows of H (no crop) and PEBBLE's epochs: SURF's machinery runs (unlabelled
  // buffer, crops, pseudo-label counts, all on SURF's own stream) and changes nothing.
  const auto root = Root("surf_is_pebble");
  NewRun(root, "pebble", PointMass("pebble", {"train.steps=1600", "pref.reward_epochs=10"}))
      ->Run();
  NewRun(root, "surf", PointMass("surf", {"train.steps=1600", "pref.reward_epochs=10",
                                          "surf.lambda_u=0", "surf.window=0", "surf.crop=0",
                                          "surf.fixed_iterations=false"}))
      ->Run();
  const fs::path a = root / "debug-pointmass/pebble/pebble", b = root / "debug-pointmass/surf/surf";
  for (const char* f : {"train.csv", "eval.csv", "feedback.csv"}) {
    EXPECT_EQ(Read(a / f), Read(b / f)) << f;
  }
  ExpectSameColumns(a / "updates.csv", b / "updates.csv");
  const CsvTable u = ReadCsv((b / "updates.csv").string());
  ASSERT_GE(u.Column("surf_pseudo_accept"), 0);
  EXPECT_TRUE(std::isfinite(u.rows.back()[u.Column("surf_pseudo_accept")]));
  EXPECT_EQ(u.rows.back()[u.Column("surf_crop_length")], 10);
}

// MRN's code takes no meta step at the first session (step 200 here, meta every 100): a run that
// stops at 250 has none, one that stops at 300 has one.
TEST(Trainer, MrnTakesNoMetaStepAtTheFirstSession) {
  const auto root = Root("mrn_first_session");
  for (int steps : {250, 300}) {
    const std::string name = "to" + std::to_string(steps);
    NewRun(root, name, PointMass("mrn", {"train.steps=" + std::to_string(steps)}))->Run();
    const CsvTable u = ReadCsv((root / "debug-pointmass/mrn" / name / "updates.csv").string());
    const double loss = u.rows.back()[u.Column("mrn_meta_loss")];
    EXPECT_EQ(std::isnan(loss), steps == 250) << steps << ": " << loss;
  }
}

TEST(Trainer, MrnWithZeroOuterWeightIsPebble) {
  const auto root = Root("mrn_is_pebble");
  NewRun(root, "pebble", PointMass("pebble", {"train.steps=1600"}))->Run();
  NewRun(root, "mrn", PointMass("mrn", {"train.steps=1600", "mrn.outer_weight=0"}))->Run();
  const fs::path a = root / "debug-pointmass/pebble/pebble", b = root / "debug-pointmass/mrn/mrn";
  for (const char* f : {"train.csv", "eval.csv", "feedback.csv"}) {
    EXPECT_EQ(Read(a / f), Read(b / f)) << f;
  }
  ExpectSameColumns(a / "updates.csv", b / "updates.csv");
  const CsvTable u = ReadCsv((b / "updates.csv").string());
  ASSERT_GE(u.Column("mrn_meta_loss"), 0);
  EXPECT_TRUE(std::isfinite(u.rows[0][u.Column("mrn_meta_loss")]));
}

// SURF and MRN with an oracle teacher drive the point mass to its goal with at most 100 labels;
// with each session's labels shuffled they do not.
// Learns the point mass with oracle labels at every seed, and fails with shuffled labels: the
// target reached in at most half the final evaluation's episodes, on average over the seeds.
void ExpectSolvesPointMass(const std::string& method, const std::vector<int>& seeds) {
  const auto root = Root("pointmass_" + method);
  double shuffled = 0;
  for (int seed : seeds) {
    const std::string s = "seed=" + std::to_string(seed), tag = "_s" + std::to_string(seed);
    NewRun(root, "oracle" + tag, PointMass(method, {"pref.shuffle_labels=false", s}))->Run();
    NewRun(root, "shuffled" + tag, PointMass(method, {"pref.shuffle_labels=true", s}))->Run();
    const fs::path base = root / "debug-pointmass" / method;
    const CsvTable good = ReadCsv((base / ("oracle" + tag) / "eval.csv").string());
    const CsvTable bad = ReadCsv((base / ("shuffled" + tag) / "eval.csv").string());
    const int sr = good.Column("success_rate"), fb = good.Column("labeled_feedback");
    std::printf("pointmass %s seed %d: oracle success %.2f, shuffled success %.2f\n",
                method.c_str(), seed, good.rows.back()[sr], bad.rows.back()[sr]);
    EXPECT_LE(good.rows.back()[fb], 100);
    EXPECT_EQ(good.rows.back()[sr], 1.0) << "seed " << seed;
    shuffled += bad.rows.back()[sr] / static_cast<double>(seeds.size());
  }
  EXPECT_LE(shuffled, 0.5);
}

// SURF over three seeds: its pseudo-labels amplify whatever direction the reward model takes,
// so with shuffled labels r̂ ends up for or against the true reward by chance (held-out
// accuracy 0.18–0.80 over seeds 1–6), and at seed 5 the shuffled run reached the target in 4 of
// 5 episodes (docs/algorithms/surf.md). One seed would test that draw, not the method.
TEST(Trainer, SurfSolvesPointMassWithOracleLabels) { ExpectSolvesPointMass("surf", {4, 5, 6}); }
TEST(Trainer, MrnSolvesPointMassWithOracleLabels) { ExpectSolvesPointMass("mrn", {5}); }

void ExpectResumeEqualsUninterrupted(const std::string& method) {
  const auto root = Root("resume_" + method);
  const auto cfg = PointMass(method, {"train.steps=1500"});
  NewRun(root, "full", cfg)->Run();
  {
    auto t = NewRun(root, "cut", cfg);
    t->set_stop_at_step(777);  // after two sessions, mid-episode, between meta steps
    ASSERT_EQ(t->Run(), Trainer::Outcome::kInterrupted);
  }
  const fs::path base = root / "debug-pointmass" / method;
  auto r = Trainer::Resume(RunDir::Open((base / "cut").string()), std::nullopt);
  ASSERT_EQ(r->Run(), Trainer::Outcome::kFinished);
  for (const char* f : {"train.csv", "eval.csv", "feedback.csv", "updates.csv"}) {
    EXPECT_EQ(Read(base / "full" / f), Read(base / "cut" / f)) << method << " " << f;
  }
}

TEST(Trainer, SurfResumeEqualsUninterrupted) { ExpectResumeEqualsUninterrupted("surf"); }
TEST(Trainer, MrnResumeEqualsUninterrupted) { ExpectResumeEqualsUninterrupted("mrn"); }

// A small SAC-discrete run on Sokoban rooms (the conv QNetwork), a session every 400 steps.
const std::vector<std::string> kDiscreteSmall = {"train.steps=1600",     "train.seed_steps=200",
                                                 "pref.budget=40",       "pref.feedback_every=400",
                                                 "pref.reward_epochs=5", "train.eval_every=800"};

// `method` with its own term switched off (`off`) runs pebble bit for bit: train/eval/feedback
// CSVs byte for byte, every pebble column of updates.csv, and its own statistic `column` written.
void ExpectDiscreteIsPebble(const std::string& method, const std::vector<std::string>& off,
                            const std::string& column) {
  const auto root = Root(method + "_discrete_is_pebble");
  auto pebble = kDiscreteSmall, other = kDiscreteSmall;
  pebble.push_back("method=pebble");
  other.push_back("method=" + method);
  other.insert(other.end(), off.begin(), off.end());
  NewRun(root, "pebble", pebble)->Run();
  NewRun(root, method, other)->Run();
  const fs::path a = root / "sokoban-push-5x5-1/pebble/pebble";
  const fs::path b = root / "sokoban-push-5x5-1" / method / method;
  for (const char* f : {"train.csv", "eval.csv", "feedback.csv"}) {
    EXPECT_EQ(Read(a / f), Read(b / f)) << f;
  }
  ExpectSameColumns(a / "updates.csv", b / "updates.csv");
  const CsvTable u = ReadCsv((b / "updates.csv").string());
  ASSERT_GE(u.Column(column), 0) << column;
  bool written = false;
  for (const auto& row : u.rows) written = written || std::isfinite(row[u.Column(column)]);
  EXPECT_TRUE(written) << column;
}

// The discrete virtual critic runs every 200 env steps while the budget lasts, and with outer
// weight 0 changes nothing.
TEST(Trainer, DiscreteMrnWithZeroOuterWeightIsPebble) {
  ExpectDiscreteIsPebble("mrn", {"mrn.meta_steps=200", "mrn.outer_weight=0"}, "mrn_meta_loss");
}

// SURF on the discrete backbone: with λ_u = 0 and no crop it is pebble bit for bit (and resumes
// bit for bit, below).
TEST(Trainer, DiscreteSurfWithoutUnlabeledLossOrCropIsPebble) {
  ExpectDiscreteIsPebble(
      "surf", {"surf.lambda_u=0", "surf.window=0", "surf.crop=0", "surf.fixed_iterations=false"},
      "surf_pseudo_accept");
}

TEST(Trainer, DiscreteSurfResumeEqualsUninterrupted) {
  const auto root = Root("surf_discrete_resume");
  auto cfg = kDiscreteSmall;
  cfg.push_back("method=surf");
  NewRun(root, "full", cfg)->Run();
  {
    auto t = NewRun(root, "cut", cfg);
    t->set_stop_at_step(1001);  // after two sessions, before the third
    ASSERT_EQ(t->Run(), Trainer::Outcome::kInterrupted);
  }
  const fs::path base = root / "sokoban-push-5x5-1/surf";
  auto r = Trainer::Resume(RunDir::Open((base / "cut").string()), std::nullopt);
  ASSERT_EQ(r->Run(), Trainer::Outcome::kFinished);
  for (const char* f : {"train.csv", "eval.csv", "feedback.csv", "updates.csv"}) {
    EXPECT_EQ(Read(base / "full" / f), Read(base / "cut" / f)) << f;
  }
  // SURF's own statistics were written: pseudo-labels were drawn from its unlabelled pairs.
  const CsvTable u = ReadCsv((base / "full/updates.csv").string());
  double pairs = 0;
  for (const auto& row : u.rows) {
    if (std::isfinite(row[u.Column("surf_unlabeled_pairs")])) {
      pairs = std::max(pairs, row[u.Column("surf_unlabeled_pairs")]);
    }
  }
  EXPECT_GT(pairs, 0);
}

TEST(Trainer, MrnNeedsSac) {
  const auto root = Root("mrn_td3");
  try {
    NewRun(root, "td3", PointMass("seer-td3", {"mrn.enabled=true"}));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("mrn.enabled"), std::string::npos) << e.what();
  }
}

TEST(Trainer, ExistingRunDirectoryIsNotOverwritten) {
  const auto root = Root("exists");
  NewRun(root, "a")->Run();
  EXPECT_THROW(NewRun(root, "a"), Error);
}

}  // namespace
}  // namespace seer
