// Tests for human/label_dataset (`seer label dataset`): segments rendered from qpos/qvel,
// publishing, a labeller answering through the store, the offline label file it writes (read back
// as `seer offline` reads it), taking up the same session again, and bad input.
#include "seer/human/label_dataset.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "seer/core/error.h"
#include "seer/core/fs.h"
#include "seer/envs/mujoco/gym_mujoco.h"
#include "seer/envs/registry.h"

namespace fs = std::filesystem;

namespace seer {
namespace {

std::string Fixture(const std::string& name) {
  return std::string(std::getenv("SEER_SOURCE_DIR")) + "/src/seer/data/testdata/" + name;
}

fs::path TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / "seer_label_dataset_test" / name;
  fs::remove_all(p);
  return p;
}

LabelDatasetOptions Options(const fs::path& dir) {
  LabelDatasetOptions o;
  o.dataset = Fixture("hopper_tiny.hdf5");
  o.task = "gym-hopper";
  o.pairs = 6;
  o.segment = 3;
  o.seed = 2;
  o.dir = dir.string();
  o.frame_size = 32;
  return o;
}

// A person: once the store holds a session, answers its pairs (the first skipped, then left and
// right by the pair id's parity) through another connection.
void Answer(const std::string& path) {
  for (int tries = 0; tries < 2000 && !fs::exists(path); ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  LabelStore store = LabelStore::Open(path);
  for (int tries = 0; tries < 4000; ++tries) {
    const auto open = store.OpenSession();
    if (!open) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    while (const auto p = store.NextUnlabelled(*open)) {
      const ScreenChoice c = p->position == 0 ? ScreenChoice::kSkip
                             : p->id % 2 == 0 ? ScreenChoice::kLeft
                                              : ScreenChoice::kRight;
      store.AddLabel(p->id, "web-test", c, 1, 2);
    }
    return;
  }
}

TEST(LabelDataset, RendersSegmentsFromTheDatasetsPhysicsState) {
  const auto dataset = data::ReadD4rl(Fixture("hopper_tiny.hdf5"));
  const auto view = data::QLearningView(dataset);
  auto env = MakeEnv("gym-hopper");
  const auto a = RenderDatasetSegment(dataset, view, *env, 4, 3, 24, 16);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0].width, 24);
  EXPECT_EQ(a[0].height, 16);
  // Frame k shows raw row source_row[4 + k]'s state: the same as setting it by hand.
  auto* gym = dynamic_cast<GymMujocoEnv*>(env.get());
  const int64_t row = view.source_row[5];
  std::vector<double> qpos(dataset.qpos.begin() + row * dataset.nq,
                           dataset.qpos.begin() + (row + 1) * dataset.nq);
  std::vector<double> qvel(dataset.qvel.begin() + row * dataset.nv,
                           dataset.qvel.begin() + (row + 1) * dataset.nv);
  gym->SetPhysicsState(qpos, qvel);
  EXPECT_EQ(env->Render(24, 16).rgb, a[1].rgb);
  // A task without a physics state restore is refused, naming the flag.
  auto sokoban = MakeEnv("sokoban-push-5x5-1");
  try {
    RenderDatasetSegment(dataset, view, *sokoban, 0, 3, 8, 8);
    ADD_FAILURE() << "rendered a dataset on Sokoban";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--task"), std::string::npos) << e.what();
  }
}

TEST(LabelDataset, APersonsAnswersBecomeTheOfflineLabelFile) {
  const fs::path dir = TempDir("answers");
  const LabelDatasetOptions o = Options(dir);
  std::vector<std::string> said;
  std::thread person(Answer, (dir / "labels.sqlite").string());
  const int rc = LabelDatasetCommand(o, nullptr, [&](const std::string& l) { said.push_back(l); });
  person.join();
  ASSERT_EQ(rc, 0);
  // The file `seer offline labels=FILE` reads, checked against its dataset.
  const auto dataset = data::ReadD4rl(o.dataset);
  const auto view = data::QLearningView(dataset);
  const std::string out = (dir / "offline_labels.txt").string();
  const data::OfflineLabels labels = data::ReadLabels(out, dataset, view);
  EXPECT_EQ(labels.source, "human");
  EXPECT_EQ(labels.segment, 3);
  EXPECT_EQ(labels.stats.asked, 6);
  EXPECT_EQ(labels.stats.skipped, 1);
  // Exactly the store's decisive answers, in pair order, with the swap undone; the pairs are
  // those `seer dataset labels --seed 2` draws.
  LabelStore store = LabelStore::Open((dir / "labels.sqlite").string());
  const auto session = *store.SessionAtStep(0);
  const auto pairs = store.SessionPairs(session);
  const auto stored = store.SessionLabels(session);
  ASSERT_EQ(labels.pairs.size(), 5u);
  data::ScriptedLabelOptions draw;
  draw.pairs = 6;
  draw.seed = 2;
  draw.segment = 3;
  const auto scripted = data::MakeScriptedLabels(dataset, view, o.dataset, draw);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(labels.pairs[i].start_1, pairs[i + 1].spec.first.start);
    EXPECT_EQ(labels.pairs[i].start_2, pairs[i + 1].spec.second.start);
    EXPECT_EQ(labels.pairs[i].start_1, scripted.pairs[i + 1].start_1);
    EXPECT_STREQ(LabelName(labels.pairs[i].label), ToString(stored[i + 1].preference));
  }
  // Each clip holds one frame per transition of its segment.
  EXPECT_EQ(store.PairClip(pairs[0].id, false)->frames, 3);
  EXPECT_EQ(store.PairClip(pairs[0].id, true)->width, 32);
  // Running the command again takes the closed session up and writes the same file.
  const std::string first = ReadTextFile(out);
  fs::remove(out);
  ASSERT_EQ(LabelDatasetCommand(o, nullptr, [](const std::string&) {}), 0);
  EXPECT_EQ(ReadTextFile(out), first);
  EXPECT_EQ(store.Sessions().size(), 1u);
  // Other pairs in the same directory are refused.
  LabelDatasetOptions other = o;
  other.seed = 3;
  try {
    LabelDatasetCommand(other, nullptr, [](const std::string&) {});
    ADD_FAILURE() << "a labelling of other pairs was mixed into the store";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("other pairs"), std::string::npos) << e.what();
  }
}

TEST(LabelDataset, AStopLeavesTheSessionOpenAndTheTimeoutWithdraws) {
  const fs::path dir = TempDir("stop");
  LabelDatasetOptions o = Options(dir);
  // Stopped before anyone answers: no file, the session stays open.
  EXPECT_EQ(LabelDatasetCommand(o, [] { return false; }, [](const std::string&) {}), 130);
  EXPECT_FALSE(fs::exists(dir / "offline_labels.txt"));
  LabelStore store = LabelStore::Open((dir / "labels.sqlite").string());
  const auto session = *store.SessionAtStep(0);
  EXPECT_TRUE(store.SessionOpen(session));
  // Two answers, then the timeout: the rest are withdrawn and left out of the file.
  const auto pairs = store.SessionPairs(session);
  store.AddLabel(pairs[0].id, "web-test", ScreenChoice::kLeft, 1, 2);
  store.AddLabel(pairs[3].id, "web-test", ScreenChoice::kEqual, 1, 2);
  o.timeout_s = 0.2;
  ASSERT_EQ(LabelDatasetCommand(o, nullptr, [](const std::string&) {}), 0);
  const auto dataset = data::ReadD4rl(o.dataset);
  const auto labels =
      data::ReadLabels((dir / "offline_labels.txt").string(), dataset, data::QLearningView(dataset));
  ASSERT_EQ(labels.pairs.size(), 2u);
  EXPECT_EQ(labels.pairs[1].label, Label::kEqual);
  EXPECT_EQ(store.SessionProgress(session).withdrawn, 4);
}

}  // namespace
}  // namespace seer
