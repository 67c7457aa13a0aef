// Tests for human/label_store: publish, label, conflicts, undo only while open, withdrawal on
// close, the swap undone, durability across reopening, and concurrent writers (no label lost,
// none duplicated).
#include "seer/human/label_store.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <set>
#include <thread>

#include "seer/core/error.h"
#include "seer/human/feedback_session.h"

namespace seer {
namespace {

namespace fs = std::filesystem;

class LabelStoreTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("seer_label_store_" + std::to_string(getpid()) + "_" +
            testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "labels.sqlite").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::vector<PairSpec> Pairs(int n) {
    std::vector<PairSpec> v;
    for (int i = 0; i < n; ++i) {
      PairSpec p;
      p.first = {10 + i, 0, 50};
      p.second = {20 + i, 5, 50};
      p.swapped = i % 2 == 1;
      v.push_back(p);
    }
    return v;
  }

  fs::path dir_;
  std::string path_;
};

TEST_F(LabelStoreTest, LabelsMapScreenChoicesThroughTheSwap) {
  LabelStore s = LabelStore::Open(path_);
  const int64_t session = s.PublishSession(1000, Pairs(4), 1.0);
  const auto pairs = s.SessionPairs(session);
  ASSERT_EQ(pairs.size(), 4u);
  EXPECT_EQ(pairs[1].spec.first.episode_id, 11);
  EXPECT_EQ(pairs[1].spec.second.start, 5);
  EXPECT_TRUE(pairs[1].spec.swapped);
  // Pair 0 is shown as published, pair 1 swapped: "left" means segment 1, then segment 2.
  EXPECT_EQ(s.AddLabel(pairs[0].id, "ann", ScreenChoice::kLeft, 2.0, 3.0), StoreResult::kOk);
  EXPECT_EQ(s.AddLabel(pairs[1].id, "ann", ScreenChoice::kLeft, 3.0, 4.0), StoreResult::kOk);
  EXPECT_EQ(s.AddLabel(pairs[2].id, "ann", ScreenChoice::kEqual, 4.0, 5.0), StoreResult::kOk);
  const auto labels = s.SessionLabels(session);
  ASSERT_EQ(labels.size(), 3u);
  EXPECT_EQ(labels[0].preference, Preference::kFirst);
  EXPECT_EQ(labels[1].preference, Preference::kSecond);
  EXPECT_EQ(labels[1].choice, ScreenChoice::kLeft);
  EXPECT_EQ(labels[2].preference, Preference::kEqual);
  EXPECT_EQ(labels[0].labeller, "ann");
  EXPECT_DOUBLE_EQ(labels[1].shown_at, 3.0);
  EXPECT_DOUBLE_EQ(labels[1].answered_at, 4.0);
  EXPECT_EQ(s.NextUnlabelled(session)->position, 3);
  EXPECT_EQ(ToPreference(ScreenChoice::kRight, true), Preference::kFirst);
  EXPECT_EQ(ToPreference(ScreenChoice::kRight, false), Preference::kSecond);
}

TEST_F(LabelStoreTest, SecondLabelIsAConflictAndChangesNothing) {
  LabelStore s = LabelStore::Open(path_);
  const int64_t session = s.PublishSession(1000, Pairs(2), 1.0);
  const int64_t pair = s.SessionPairs(session)[0].id;
  ASSERT_EQ(s.AddLabel(pair, "ann", ScreenChoice::kLeft, 1, 2), StoreResult::kOk);
  const std::string before = s.Dump();
  EXPECT_EQ(s.AddLabel(pair, "ann", ScreenChoice::kRight, 1, 2), StoreResult::kConflict);
  EXPECT_EQ(s.AddLabel(pair, "bob", ScreenChoice::kLeft, 1, 2), StoreResult::kConflict);
  EXPECT_EQ(s.AddLabel(999, "ann", ScreenChoice::kLeft, 1, 2), StoreResult::kNoSuchPair);
  EXPECT_EQ(s.Dump(), before);
}

TEST_F(LabelStoreTest, UndoKeepsAnAuditRowAndFreesThePairWhileOpen) {
  LabelStore s = LabelStore::Open(path_);
  const int64_t session = s.PublishSession(1000, Pairs(2), 1.0);
  const int64_t pair = s.SessionPairs(session)[0].id;
  ASSERT_EQ(s.AddLabel(pair, "ann", ScreenChoice::kLeft, 1, 2), StoreResult::kOk);
  EXPECT_EQ(s.Undo(pair, "bob", 3), StoreResult::kNothingToUndo);  // not bob's label
  EXPECT_EQ(s.Undo(pair, "ann", 3), StoreResult::kOk);
  EXPECT_EQ(s.Undo(pair, "ann", 3), StoreResult::kNothingToUndo);
  EXPECT_TRUE(s.SessionLabels(session).empty());
  // Labelled once more after the undo; the retracted label and the retraction stay.
  ASSERT_EQ(s.AddLabel(pair, "ann", ScreenChoice::kRight, 4, 5), StoreResult::kOk);
  const auto labels = s.SessionLabels(session);
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_EQ(labels[0].choice, ScreenChoice::kRight);
  const auto counts = s.CountLabels();
  EXPECT_EQ(counts.labels, 1);
  EXPECT_EQ(counts.retractions, 1);
  const std::string dump = s.Dump();
  EXPECT_NE(dump.find("|left|first|1.0|2.0|1\n"), std::string::npos) << dump;  // retracted row
  // Closed: no undo, no new labels; the unanswered pair is withdrawn.
  s.CloseSession(session, 6);
  EXPECT_FALSE(s.SessionOpen(session));
  EXPECT_EQ(s.Undo(pair, "ann", 7), StoreResult::kSessionClosed);
  const int64_t other = s.SessionPairs(session)[1].id;
  EXPECT_TRUE(s.Pair(other)->withdrawn);
  EXPECT_FALSE(s.Pair(pair)->withdrawn);
  EXPECT_EQ(s.AddLabel(other, "ann", ScreenChoice::kLeft, 7, 8), StoreResult::kSessionClosed);
  EXPECT_FALSE(s.NextUnlabelled(session).has_value());
  EXPECT_FALSE(s.OpenSession().has_value());
}

TEST_F(LabelStoreTest, LabelsSurviveReopeningAndSkipsAreCounted) {
  int64_t session = 0;
  {
    LabelStore s = LabelStore::Open(path_);
    session = s.PublishSession(2000, Pairs(3), 1.0);
    const auto pairs = s.SessionPairs(session);
    s.AddLabel(pairs[0].id, "ann", ScreenChoice::kSkip, 1, 2);
    s.AddLabel(pairs[1].id, "ann", ScreenChoice::kRight, 1, 2);
  }
  LabelStore s = LabelStore::Open(path_);
  EXPECT_EQ(s.OpenSession(), session);
  const auto labels = s.SessionLabels(session);
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_EQ(labels[0].preference, Preference::kSkip);
  EXPECT_EQ(s.CountLabels().labels, 1);
  EXPECT_EQ(s.CountLabels().skips, 1);
}

TEST_F(LabelStoreTest, NotALabelStoreIsAClearError) {
  {
    std::FILE* f = std::fopen(path_.c_str(), "w");
    std::fputs("not a database, just text that is long enough to be looked at\n", f);
    std::fclose(f);
  }
  try {
    LabelStore::Open(path_);
    FAIL() << "opened a text file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
  }
}

// Eight writers, each on its own connection, race for the same 200 pairs: every pair ends with
// exactly one label, every other attempt is a conflict, nothing is lost or duplicated.
TEST_F(LabelStoreTest, ConcurrentWritersNeitherLoseNorDuplicate) {
  int64_t session = 0;
  std::vector<int64_t> ids;
  {
    LabelStore s = LabelStore::Open(path_);
    session = s.PublishSession(1000, Pairs(200), 1.0);
    for (const auto& p : s.SessionPairs(session)) ids.push_back(p.id);
  }
  constexpr int kWriters = 8;
  std::vector<int> ok(kWriters, 0), conflicts(kWriters, 0);
  std::vector<std::thread> threads;
  for (int w = 0; w < kWriters; ++w) {
    threads.emplace_back([&, w] {
      LabelStore s = LabelStore::Open(path_);
      for (size_t i = 0; i < ids.size(); ++i) {
        const int64_t id = ids[(i + 25 * w) % ids.size()];
        const auto r = s.AddLabel(id, "w" + std::to_string(w), ScreenChoice::kLeft, 1, 2);
        if (r == StoreResult::kOk) ++ok[w];
        else if (r == StoreResult::kConflict) ++conflicts[w];
      }
    });
  }
  for (auto& t : threads) t.join();
  int total_ok = 0, total_conflicts = 0;
  for (int w = 0; w < kWriters; ++w) total_ok += ok[w], total_conflicts += conflicts[w];
  EXPECT_EQ(total_ok, 200);
  EXPECT_EQ(total_conflicts, 200 * (kWriters - 1));
  LabelStore s = LabelStore::Open(path_);
  const auto labels = s.SessionLabels(session);
  ASSERT_EQ(labels.size(), 200u);
  std::set<int64_t> pairs;
  for (const auto& l : labels) pairs.insert(l.pair_id);
  EXPECT_EQ(pairs.size(), 200u);
}

// Processes open a store that does not exist yet at the same moment (the trainer creates it
// while `label serve` starts): every open succeeds, whichever comes first. 20 fresh files, 8
// openers each, released together.
TEST_F(LabelStoreTest, ConcurrentOpensOfAFreshStoreAllSucceed) {
  for (int round = 0; round < 20; ++round) {
    const std::string path = (dir_ / ("fresh" + std::to_string(round) + ".sqlite")).string();
    constexpr int kOpeners = 8;
    std::atomic<int> ready{0}, failures{0};
    std::vector<std::string> errors(kOpeners);
    std::vector<std::thread> threads;
    for (int i = 0; i < kOpeners; ++i) {
      threads.emplace_back([&, i] {
        ready.fetch_add(1);
        while (ready.load() < kOpeners) std::this_thread::yield();
        try {
          LabelStore s = LabelStore::Open(path);
          s.Sessions();
        } catch (const Error& e) {
          failures.fetch_add(1);
          errors[i] = e.what();
        }
      });
    }
    for (auto& t : threads) t.join();
    for (const auto& e : errors) EXPECT_TRUE(e.empty()) << "round " << round << ": " << e;
    ASSERT_EQ(failures.load(), 0) << "round " << round;
  }
}

// Gold (repeat) pairs measure consistency; the reward model's stored probability measures its
// agreement with decisive labels; clips travel with their pairs and show in the dump by size.
TEST_F(LabelStoreTest, GoldConsistencyModelAgreementAndClips) {
  LabelStore s = LabelStore::Open(path_);
  auto pairs = Pairs(3);
  pairs[0].model_p = 0.9;  // the model prefers segment 1
  pairs[1].model_p = 0.2;
  pairs[0].first_clip = Clip{2, 2, 1, {1, 2, 3}};
  const int64_t first = s.PublishSession(10, pairs, 1.0);
  const auto stored = s.SessionPairs(first);
  EXPECT_DOUBLE_EQ(*stored[0].spec.model_p, 0.9);
  EXPECT_FALSE(stored[2].spec.model_p.has_value());
  ASSERT_TRUE(s.PairClip(stored[0].id, false).has_value());
  EXPECT_EQ(s.PairClip(stored[0].id, false)->png, std::vector<uint8_t>({1, 2, 3}));
  EXPECT_FALSE(s.PairClip(stored[0].id, true).has_value());
  EXPECT_NE(s.Dump().find("# clips\n" + std::to_string(stored[0].id) + "|1|2|2|1|3\n"),
            std::string::npos);
  // Pair 0 shown as published, pair 1 swapped: both answers agree with the model.
  ASSERT_EQ(s.AddLabel(stored[0].id, "ann", ScreenChoice::kLeft, 1, 2), StoreResult::kOk);
  ASSERT_EQ(s.AddLabel(stored[1].id, "ann", ScreenChoice::kLeft, 1, 2), StoreResult::kOk);
  EXPECT_EQ(s.ModelAgreement().compared, 2);
  EXPECT_EQ(s.ModelAgreement().agreed, 2);
  // Repeats of pairs 0 and 1: one answered the same, one the other way.
  std::vector<PairSpec> gold(2);
  gold[0] = pairs[0];
  gold[0].gold_of = stored[0].id;
  gold[0].first_clip.reset();
  gold[1] = pairs[1];
  gold[1].gold_of = stored[1].id;
  gold[1].swapped = false;
  const auto repeats = s.SessionPairs(s.PublishSession(20, gold, 3.0));
  ASSERT_EQ(s.AddLabel(repeats[0].id, "ann", ScreenChoice::kLeft, 4, 5), StoreResult::kOk);
  ASSERT_EQ(s.AddLabel(repeats[1].id, "ann", ScreenChoice::kLeft, 4, 5), StoreResult::kOk);
  EXPECT_EQ(s.GoldConsistency().compared, 2);
  EXPECT_EQ(s.GoldConsistency().agreed, 1);
  EXPECT_EQ(s.Sessions().size(), 2u);
  const auto progress = s.SessionProgress(first);
  EXPECT_EQ(progress.asked, 3);
  EXPECT_EQ(progress.answered, 2);
  EXPECT_EQ(s.AllLabels().size(), 4u);
  EXPECT_EQ(s.Unlabelled(first, 10).size(), 1u);
  EXPECT_EQ(s.Unlabelled(first, 10, 3).size(), 0u);
}

// The page's four answers become the reward model's four labels, each to its own.
TEST(FeedbackSession, ToLabelMapsEachAnswerToItsLabel) {
  EXPECT_EQ(ToLabel(Preference::kFirst), Label::kFirst);
  EXPECT_EQ(ToLabel(Preference::kSecond), Label::kSecond);
  EXPECT_EQ(ToLabel(Preference::kEqual), Label::kEqual);
  EXPECT_EQ(ToLabel(Preference::kSkip), Label::kSkip);
}

}  // namespace
}  // namespace seer
