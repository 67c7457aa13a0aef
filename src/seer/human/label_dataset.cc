#include "seer/human/label_dataset.h"

#include <chrono>
#include <filesystem>
#include <map>
#include <thread>

#include "seer/core/error.h"
#include "seer/envs/mujoco/gym_mujoco.h"
#include "seer/envs/registry.h"
#include "seer/human/clip.h"
#include "seer/human/feedback_session.h"
#include "seer/replay/episode_store.h"

namespace fs = std::filesystem;

namespace seer {

namespace {

// The one session of a dataset labelling, at "step" 0 of its store.
constexpr int64_t kSessionStep = 0;

}  // namespace

std::vector<Image> RenderDatasetSegment(const data::D4rlDataset& dataset,
                                        const data::TransitionStore& view, Env& env,
                                        int64_t start, int64_t H, int width, int height) {
  auto* gym = dynamic_cast<GymMujocoEnv*>(&env);
  if (!gym) {
    throw Error("--task: '" + env.spec().name +
                "' cannot set a physics state from qpos and qvel (gym-hopper, gym-walker2d can)");
  }
  const int nq = gym->model()->nq, nv = gym->model()->nv;
  if (dataset.nq != nq || dataset.nv != nv || dataset.qpos.empty() || dataset.qvel.empty()) {
    throw Error("dataset: infos/qpos, infos/qvel of sizes " + std::to_string(dataset.nq) + ", " +
                std::to_string(dataset.nv) + " (" +
                (dataset.qpos.empty() ? "absent" : "present") + "); task '" + env.spec().name +
                "' needs " + std::to_string(nq) + ", " + std::to_string(nv));
  }
  SEER_CHECK(start >= 0 && start + H <= view.size) << "segment outside the qlearning view";
  std::vector<double> qpos(nq), qvel(nv);
  std::vector<Image> frames;
  frames.reserve(H);
  for (int64_t k = 0; k < H; ++k) {
    const int64_t row = view.source_row[start + k];
    for (int i = 0; i < nq; ++i) qpos[i] = dataset.qpos[row * nq + i];
    for (int i = 0; i < nv; ++i) qvel[i] = dataset.qvel[row * nv + i];
    gym->SetPhysicsState(qpos, qvel);
    frames.push_back(env.Render(width, height));
  }
  return frames;
}

std::vector<PairSpec> DatasetPairSpecs(const data::D4rlDataset& dataset,
                                       const data::TransitionStore& view,
                                       const data::OfflineLabels& drawn,
                                       const LabelDatasetOptions& o) {
  auto env = MakeEnv(o.task);
  Rng swaps = Rng(o.seed).Derive("label-dataset-swaps");
  const int64_t H = drawn.segment;
  std::vector<PairSpec> specs;
  for (const auto& p : drawn.pairs) {
    PairSpec s;
    s.first = {0, p.start_1, H};
    s.second = {0, p.start_2, H};
    s.swapped = swaps.Below(2) == 1;
    const int size = o.frame_size;
    s.first_clip = MakeClip(RenderDatasetSegment(dataset, view, *env, p.start_1, H, size, size));
    s.second_clip = MakeClip(RenderDatasetSegment(dataset, view, *env, p.start_2, H, size, size));
    specs.push_back(std::move(s));
  }
  return specs;
}

data::OfflineLabels LabelsFromSession(const LabelStore& store, int64_t session_id,
                                      const data::TransitionStore& view,
                                      const data::OfflineLabels& drawn) {
  data::OfflineLabels out = drawn;
  out.source = "human";
  out.teacher = "label store session " + std::to_string(session_id);
  out.pairs.clear();
  out.stats = {};
  std::map<int64_t, Preference> label;
  for (const auto& l : store.SessionLabels(session_id)) label[l.pair_id] = l.preference;
  for (const auto& p : store.SessionPairs(session_id)) {
    const auto it = label.find(p.id);
    if (it == label.end()) continue;  // withdrawn: not asked of anyone
    ++out.stats.asked;
    if (it->second == Preference::kSkip) {
      ++out.stats.skipped;
      continue;
    }
    out.pairs.push_back({p.spec.first.start, p.spec.second.start, ToLabel(it->second)});
  }
  data::RecountStats(view, out);
  return out;
}

int LabelDatasetCommand(const LabelDatasetOptions& o,
                        const std::function<bool()>& keep_waiting,
                        const std::function<void(const std::string&)>& say) {
  if (o.dir.empty()) throw Error("--dir: the store's directory is required");
  if (o.frame_size < 8 || o.frame_size > 2048) {
    throw Error("--size: " + std::to_string(o.frame_size) + " is not in [8, 2048]");
  }
  // The dataset, checked against the task, and the pairs `seer dataset labels` would draw (the
  // oracle's labels are dropped: the person's replace them).
  const data::D4rlDataset dataset = data::ReadD4rl(o.dataset);
  {
    const StepLayout layout = StepLayout::FromSpec(MakeEnv(o.task)->spec());
    data::ExpectDimensions(dataset, static_cast<int>(layout.obs_size),
                           static_cast<int>(layout.act_size), o.dataset, o.task);
  }
  const data::TransitionStore view = data::QLearningView(dataset);
  data::ScriptedLabelOptions draw;
  draw.pairs = o.pairs;
  draw.seed = o.seed;
  draw.segment = o.segment;
  const data::OfflineLabels drawn = data::MakeScriptedLabels(dataset, view, o.dataset, draw);

  fs::create_directories(o.dir);
  const std::string store_path = (fs::path(o.dir) / "labels.sqlite").string();
  const std::string out = o.out.empty() ? (fs::path(o.dir) / "offline_labels.txt").string() : o.out;
  LabelStore store = LabelStore::Open(store_path);
  // The session of these pairs, published now or by an earlier run of this command.
  int64_t session = 0;
  if (const auto id = store.SessionAtStep(kSessionStep)) {
    const auto pairs = store.SessionPairs(*id);
    bool same = pairs.size() == drawn.pairs.size();
    for (size_t i = 0; same && i < pairs.size(); ++i) {
      same = pairs[i].spec.first.start == drawn.pairs[i].start_1 &&
             pairs[i].spec.second.start == drawn.pairs[i].start_2 &&
             pairs[i].spec.first.length == drawn.segment;
    }
    if (!same) {
      throw Error("--dir: " + store_path + " holds a labelling of other pairs (another dataset, "
                  "--pairs, --segment or --seed); choose another directory");
    }
    session = *id;
    say("taking up session " + std::to_string(session) + " of " + store_path + " (" +
        (store.SessionOpen(session) ? "open" : "closed") + ")");
  } else {
    session = store.PublishSession(kSessionStep, DatasetPairSpecs(dataset, view, drawn, o),
                                   WallClock());
    say("published " + std::to_string(drawn.pairs.size()) + " pairs of " +
        std::to_string(drawn.segment) + " transitions of " + o.dataset + " to " + store_path);
  }
  say("label them with: seer label serve " + o.dir);
  // Wait for the answers; a stop leaves the session open for the next run of this command.
  const double deadline = o.timeout_s > 0 ? WallClock() + o.timeout_s : 0;
  std::optional<CollectedSession> done;
  while (!(done = PollSession(store, session, deadline))) {
    if (keep_waiting && !keep_waiting()) {
      say("stopped; the session stays open: run the same command again to continue");
      return 130;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  const data::OfflineLabels labels = LabelsFromSession(store, session, view, drawn);
  data::WriteLabels(out, labels);
  const auto& st = labels.stats;
  say("wrote " + out + ": " + std::to_string(st.labelled()) + " labels of " +
      std::to_string(st.asked) + " answers (" + std::to_string(st.skipped) + " skipped, " +
      std::to_string(done->withdrawn) + " pairs withdrawn unanswered); read it with seer offline "
      "... labels=" + out);
  return 0;
}

}  // namespace seer
