// Tests for the trainer with a person as its teacher (pref.teacher=human; docs/human.md): a
// labeller thread answers through the run's label store as the label server would, and the
// trainer's preference dataset must hold exactly the store's labels — after timeouts, with
// repeat (gold) pairs, while the agent keeps stepping, and across stops and simulated kills.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <thread>

#include "seer/core/csv.h"
#include "seer/core/error.h"
#include "seer/core/fs.h"
#include "seer/human/human_teacher.h"
#include "seer/human/label_store.h"
#include "seer/pref/dataset.h"
#include "seer/train/trainer.h"

namespace fs = std::filesystem;

namespace seer {
namespace {

std::string ConfigDir() { return std::string(std::getenv("SEER_SOURCE_DIR")) + "/configs"; }

fs::path Root(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / "seer_human_trainer_test" / name;
  fs::remove_all(p);
  return p;
}

// SEER on the 8-state chain with tiny budgets: sessions of 10 queries at steps 200, 500, 800, ...
std::vector<std::string> ChainHuman(const fs::path& root, std::vector<std::string> extra) {
  std::vector<std::string> o = {
      "task=debug-chain-8",      "method=seer",           "seed=3",
      "train.steps=1200",        "train.seed_steps=200",  "train.unsup_steps=0",
      "train.eval_every=400",    "train.eval_episodes=2", "train.replay_capacity=5000",
      "train.value_states=0",    "pref.feedback_every=300", "pref.budget=30",
      "pref.sessions=3",         "pref.segment=8",        "pref.reward_epochs=5",
      "pref.heldout_pairs=0",    "agent.batch=32",        "pref.teacher=human",
      "pref.human_timeout=60",   "pref.human_gold_rate=0", "runs_dir=" + root.string(),
      "name=run"};
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

std::unique_ptr<Trainer> NewRun(const std::vector<std::string>& overrides) {
  std::string yaml;
  RunConfig c = ComposeRunConfig(ConfigDir(), overrides, &yaml);
  RunDir dir = RunDir::Create(c.runs_dir, c.task, c.method, c.name);
  return std::make_unique<Trainer>(c, std::move(dir), yaml);
}

fs::path RunPath(const fs::path& root) { return root / "debug-chain-8" / "seer" / "run"; }

// The choice a scripted person makes for a pair (by its id): every 7th skipped, else left for
// even ids, right for odd ones.
ScreenChoice Rule(int64_t pair_id) {
  if (pair_id % 7 == 0) return ScreenChoice::kSkip;
  return pair_id % 2 == 0 ? ScreenChoice::kLeft : ScreenChoice::kRight;
}

// A person at the page: answers the open session's pairs through the store (another connection,
// as the server's), at most `limit` answers in all; `delay_s` after a new session appears;
// `stop_after` answers into a session numbered `stop_session` (1-based), it raises the stop
// signal (the trainer is stopped or killed there) and pauses until resumed.
class Labeller {
 public:
  struct Options {
    int64_t limit = 1 << 30;
    double delay_s = 0;
    int stop_session = 0;
    int stop_after = 0;
  };
  Labeller(std::string path, Options o) : path_(std::move(path)), o_(o) {
    thread_ = std::thread([this] { Loop(); });
  }
  ~Labeller() {
    done_ = true;
    thread_.join();
  }
  void Resume() { paused_ = false; }
  bool paused() const { return paused_; }
  int64_t answered() const { return answered_; }

 private:
  void Loop() {
    LabelStore store = LabelStore::Open(path_);
    int64_t last_session = 0, in_session = 0;
    while (!done_) {
      const auto open = store.OpenSession();
      if (paused_ || !open || answered_ >= o_.limit) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      if (*open != last_session) {
        last_session = *open;
        in_session = 0;
        std::this_thread::sleep_for(std::chrono::duration<double>(o_.delay_s));
      }
      const auto p = store.NextUnlabelled(*open);
      if (!p) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      if (store.AddLabel(p->id, "web-test", Rule(p->id), 1, 2) == StoreResult::kOk) {
        ++answered_;
        ++in_session;
      }
      const int k = static_cast<int>(store.Sessions().size());
      if (k == o_.stop_session && in_session == o_.stop_after) {
        paused_ = true;
        StopSignal().store(1);
      }
    }
  }
  std::string path_;
  Options o_;
  std::atomic<bool> done_{false}, paused_{false};
  std::atomic<int64_t> answered_{0};
  std::thread thread_;
};

// The trainer's dataset holds exactly the store's decisive answers of non-gold pairs, each
// once, in session and pair order; its feedback counts are the store's answers.
void ExpectDatasetIsTheStore(const Trainer& t, const fs::path& run) {
  LabelStore store = LabelStore::Open((run / "labels.sqlite").string());
  const PreferenceDataset& d = *t.preference_dataset();
  int64_t row = 0, answered = 0, decisive = 0;
  for (const int64_t s : store.Sessions()) {
    ASSERT_FALSE(store.SessionOpen(s)) << "session " << s << " still open";
    std::map<int64_t, Preference> labels;
    for (const auto& l : store.SessionLabels(s)) labels[l.pair_id] = l.preference;
    for (const auto& p : store.SessionPairs(s)) {
      const auto it = labels.find(p.id);
      if (it == labels.end()) {
        EXPECT_TRUE(p.withdrawn) << "pair " << p.id;
        continue;
      }
      if (p.spec.gold_of) continue;  // consistency only
      ++answered;
      if (it->second == Preference::kSkip) continue;
      ++decisive;
      ASSERT_LT(row, d.size()) << "the dataset lacks pair " << p.id;
      const Segment first = DecodeSegment(*store.PairSegmentData(p.id, false), "first");
      const Segment second = DecodeSegment(*store.PairSegmentData(p.id, true), "second");
      const int64_t bytes = static_cast<int64_t>(first.obs.size());
      EXPECT_TRUE(std::equal(first.obs.begin(), first.obs.end(), d.obs(row, 0))) << p.id;
      EXPECT_TRUE(std::equal(second.obs.begin(), second.obs.end(), d.obs(row, 1))) << p.id;
      EXPECT_EQ(bytes, d.segment_length() * d.layout().obs_bytes());
      EXPECT_STREQ(LabelName(d.label(row)), ToString(it->second)) << "pair " << p.id;
      ++row;
    }
  }
  EXPECT_EQ(d.size(), decisive) << "a label applied twice, or one missing";
  EXPECT_EQ(t.total_feedback(), answered);
  EXPECT_EQ(t.labeled_feedback(), decisive);
}

class HumanTrainer : public ::testing::Test {
 protected:
  void SetUp() override { StopSignal().store(0); }
  void TearDown() override { StopSignal().store(0); }
};

TEST_F(HumanTrainer, LabellerAnswersThroughTheStoreAndTheDatasetHoldsExactlyThem) {
  const auto root = Root("answers");
  auto t = NewRun(ChainHuman(root, {}));
  const fs::path run = RunPath(root);
  Labeller person((run / "labels.sqlite").string(), {});
  ASSERT_EQ(t->Run(), Trainer::Outcome::kFinished);
  ExpectDatasetIsTheStore(*t, run);
  // The budget of 30 answers in sessions of 10 at steps 200, 500, 800.
  LabelStore store = LabelStore::Open((run / "labels.sqlite").string());
  ASSERT_EQ(store.Sessions().size(), 3u);
  EXPECT_EQ(t->total_feedback(), 30);
  const CsvTable fb = ReadCsv((run / "feedback.csv").string());
  ASSERT_EQ(fb.rows.size(), 3u);
  EXPECT_EQ(fb.rows[0][fb.Column("step")], 200);
  EXPECT_EQ(fb.rows[2][fb.Column("step")], 800);
  // Every pair was published with both clips, and after the first session with P(σ1 ≻ σ2).
  for (const auto& p : store.SessionPairs(store.Sessions()[1])) {
    EXPECT_TRUE(store.PairClip(p.id, false).has_value());
    EXPECT_TRUE(store.PairClip(p.id, true).has_value());
    ASSERT_TRUE(p.spec.model_p.has_value());
    EXPECT_GE(*p.spec.model_p, 0.0);
    EXPECT_LE(*p.spec.model_p, 1.0);
  }
}

TEST_F(HumanTrainer, TimeoutWithdrawsUnansweredPairsAndKeepsTheirBudget) {
  const auto root = Root("timeout");
  auto t = NewRun(ChainHuman(root, {"pref.human_timeout=2"}));
  const fs::path run = RunPath(root);
  Labeller person((run / "labels.sqlite").string(), {.limit = 4});
  ASSERT_EQ(t->Run(), Trainer::Outcome::kFinished);
  ExpectDatasetIsTheStore(*t, run);
  // Four answers, then nobody: every later pair is withdrawn and costs nothing, so sessions go
  // on at every feedback step (200, 500, 800, 1100) asking the whole remaining budget's share.
  LabelStore store = LabelStore::Open((run / "labels.sqlite").string());
  const auto sessions = store.Sessions();
  ASSERT_EQ(sessions.size(), 4u);
  EXPECT_EQ(store.SessionProgress(sessions[0]).answered, 4);
  EXPECT_EQ(store.SessionProgress(sessions[0]).withdrawn, 6);
  EXPECT_EQ(store.SessionProgress(sessions[3]).withdrawn, 10);
  EXPECT_EQ(t->total_feedback(), 4);
}

TEST_F(HumanTrainer, GoldPairsMeasureConsistencyAndNeverEnterTraining) {
  const auto root = Root("gold");
  auto t = NewRun(ChainHuman(root, {"pref.human_gold_rate=0.3"}));
  const fs::path run = RunPath(root);
  Labeller person((run / "labels.sqlite").string(), {});
  ASSERT_EQ(t->Run(), Trainer::Outcome::kFinished);
  ExpectDatasetIsTheStore(*t, run);
  LabelStore store = LabelStore::Open((run / "labels.sqlite").string());
  int gold = 0;
  for (const int64_t s : store.Sessions()) {
    for (const auto& p : store.SessionPairs(s)) gold += p.spec.gold_of.has_value();
  }
  // round(10 · 0.3 / 0.7) = 4 repeats in each session after the first.
  EXPECT_EQ(gold, 8);
  EXPECT_EQ(t->total_feedback(), 30);
  EXPECT_GT(store.GoldConsistency().compared, 0);
}

TEST_F(HumanTrainer, KeepsSteppingWhileASessionIsOpen) {
  const auto root = Root("keep_stepping");
  auto t = NewRun(ChainHuman(root, {"pref.human_keep_stepping=true"}));
  const fs::path run = RunPath(root);
  Labeller person((run / "labels.sqlite").string(), {.delay_s = 0.3});
  ASSERT_EQ(t->Run(), Trainer::Outcome::kFinished);
  ExpectDatasetIsTheStore(*t, run);
  // Each session's labels were applied at a later step than it was published at (the trainer
  // looks every 100 steps), and no later than the next session's step.
  LabelStore store = LabelStore::Open((run / "labels.sqlite").string());
  const CsvTable fb = ReadCsv((run / "feedback.csv").string());
  ASSERT_EQ(fb.rows.size(), 3u);
  const int64_t published[] = {200, 500, 800};
  for (int i = 0; i < 3; ++i) {
    const double applied = fb.rows[i][fb.Column("step")];
    EXPECT_GT(applied, published[i]) << "session " << i;
    EXPECT_LE(applied, i < 2 ? published[i + 1] : 1200) << "session " << i;
  }
}

// Stops the run 3 answers into its second session (step 500), as a kill would; `kill` drops the
// checkpoint written at the stop, so that the newest one (step 400) predates the publishing.
// `close` closes the session while the trainer is down (its timeout passed elsewhere).
void StopAndResume(const fs::path& root, bool kill, bool close) {
  const fs::path run = RunPath(root);
  std::unique_ptr<Labeller> person;
  {
    auto t = NewRun(ChainHuman(root, {}));
    person = std::make_unique<Labeller>((run / "labels.sqlite").string(),
                                        Labeller::Options{.stop_session = 2, .stop_after = 3});
    ASSERT_EQ(t->Run(), Trainer::Outcome::kInterrupted);
    EXPECT_EQ(t->step(), 500);
  }
  ASSERT_TRUE(person->paused());
  if (kill) fs::remove(run / "checkpoints" / "step_500.ckpt");
  LabelStore store = LabelStore::Open((run / "labels.sqlite").string());
  const auto session = store.SessionAtStep(500);
  ASSERT_TRUE(session.has_value());
  EXPECT_EQ(store.SessionProgress(*session).answered, 3);
  if (close) store.CloseSession(*session, 0);
  StopSignal().store(0);
  auto r = Trainer::Resume(RunDir::Open(run.string()), std::nullopt);
  EXPECT_EQ(r->step(), kill ? 400 : 500);
  person->Resume();
  ASSERT_EQ(r->Run(), Trainer::Outcome::kFinished);
  ExpectDatasetIsTheStore(*r, run);
  // The session at step 500 was taken up again, never published twice.
  EXPECT_EQ(store.Sessions().size(), close ? 4u : 3u);
  EXPECT_EQ(store.SessionProgress(*session).answered, close ? 3 : 10);
  const std::string log = ReadTextFile((run / "log.txt").string());
  if (kill) {
    EXPECT_NE(log.find("already holds it"), std::string::npos);
  }
}

TEST_F(HumanTrainer, ResumeCollectsTheSessionOpenAtTheCheckpoint) {
  StopAndResume(Root("resume_pending"), /*kill=*/false, /*close=*/false);
}

TEST_F(HumanTrainer, ResumeAfterAKillReusesTheOpenPublishedSession) {
  StopAndResume(Root("resume_kill_open"), /*kill=*/true, /*close=*/false);
}

TEST_F(HumanTrainer, ResumeAfterAKillReadsTheClosedPublishedSession) {
  StopAndResume(Root("resume_kill_closed"), /*kill=*/true, /*close=*/true);
}

// The check behind scripts/human_kill_campaign.sh (ctest human_kill_campaign_test): after 20
// SIGKILLs of `seer train` under labelling and a last run to the end, the finished run's
// dataset holds exactly the store's decisive answers, pair by pair, none twice. The script
// runs this test with SEER_KILL_CAMPAIGN_RUN set to its run; on its own it has no run to read.
TEST_F(HumanTrainer, KillCampaignRunHoldsExactlyTheStoresLabels) {
  const char* run = std::getenv("SEER_KILL_CAMPAIGN_RUN");
  if (run == nullptr) GTEST_SKIP() << "run by scripts/human_kill_campaign.sh";
  auto t = Trainer::Resume(RunDir::Open(run), std::nullopt);
  ExpectDatasetIsTheStore(*t, run);
}

TEST_F(HumanTrainer, HumanFeedbackWithSurfIsRefused) {
  const auto root = Root("surf");
  try {
    NewRun(ChainHuman(root, {"surf.enabled=true"}));
    ADD_FAILURE() << "SURF with a person was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pref.teacher"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace seer
