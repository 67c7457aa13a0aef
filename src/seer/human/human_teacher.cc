#include "seer/human/human_teacher.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <thread>

#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/envs/registry.h"
#include "seer/human/clip.h"
#include "seer/human/feedback_session.h"

namespace seer {

namespace {

constexpr const char* kSegmentFormat = "seer-segment-1";

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g s", s);
  return buf;
}

SegmentRef Ref(const Segment& s) {
  return {static_cast<int64_t>(s.episode_id), s.start, s.length};
}

}  // namespace

std::pair<int, int> FrameSize(const EnvSpec& spec, int requested) {
  const auto& shape = spec.observation.shape();
  if (shape.size() == 3 && shape[2] == 3 && spec.observation.dtype() == DType::kUint8) {
    return {static_cast<int>(shape[1]), static_cast<int>(shape[0])};
  }
  const int side = requested > 0 ? requested : 128;
  return {side, side};
}

std::vector<uint8_t> EncodeSegment(const Segment& s) {
  ByteWriter w;
  w.PutString(kSegmentFormat);
  w.Put<uint64_t>(s.episode_id);
  w.Put<int64_t>(s.start);
  w.Put<int64_t>(s.length);
  w.PutVector(s.obs);
  w.PutVector(s.act);
  w.PutVector(s.reward);
  w.PutVector(s.mask);
  return w.Take();
}

Segment DecodeSegment(std::span<const uint8_t> data, const std::string& what) {
  ByteReader r(data, what);
  if (r.GetString() != kSegmentFormat) throw Error(what + ": not a " + kSegmentFormat + " record");
  Segment s;
  s.episode_id = r.Get<uint64_t>();
  s.start = r.Get<int64_t>();
  s.length = r.Get<int64_t>();
  s.obs = r.GetVector<uint8_t>();
  s.act = r.GetVector<float>();
  s.reward = r.GetVector<float>();
  s.mask = r.GetVector<float>();
  r.ExpectEnd();
  if (s.length <= 0 || static_cast<int64_t>(s.mask.size()) != s.length ||
      static_cast<int64_t>(s.reward.size()) != s.length) {
    throw Error(what + ": segment of length " + std::to_string(s.length) + " holds " +
                std::to_string(s.mask.size()) + " steps");
  }
  return s;
}

std::vector<Image> RenderSegment(Env& env, const Episode& episode, const Segment& segment,
                                 int width, int height) {
  // The episode from its start state, its actions replayed up to the segment and through it.
  const int64_t valid = segment.valid_steps();
  SEER_CHECK(segment.start >= 0 && segment.start + valid <= episode.length)
      << "RenderSegment: segment outside its episode";
  const bool discrete = std::holds_alternative<Discrete>(env.spec().action);
  const int64_t as = episode.length > 0 ? static_cast<int64_t>(episode.act.size()) / episode.length : 0;
  const int64_t ob = episode.length > 0 ? static_cast<int64_t>(episode.obs.size()) / episode.length : 0;
  const auto action = [&](int64_t t) {
    const float* a = episode.act.data() + t * as;
    return discrete ? Action::Discrete(static_cast<int64_t>(a[0]))
                    : Action::Continuous(std::span<const float>(a, as));
  };
  TimeStep ts = env.Restore(episode.start_state);
  for (int64_t t = 0; t < segment.start; ++t) ts = env.Step(action(t));
  std::vector<Image> frames;
  frames.reserve(valid + 1);
  for (int64_t k = 0; k < valid; ++k) {
    const int64_t t = segment.start + k;
    // The clip must show what the reward model learns on.
    const auto bytes = ts.observation.bytes();
    if (static_cast<int64_t>(bytes.size()) != ob ||
        std::memcmp(bytes.data(), episode.obs.data() + t * ob, ob) != 0) {
      throw Error("rendering episode " + std::to_string(episode.id) + " (seed " +
                  std::to_string(episode.episode_seed) + ") of task '" + env.spec().name +
                  "': replaying its actions does not reproduce its stored observation at step " +
                  std::to_string(t));
    }
    frames.push_back(env.Render(width, height));
    ts = env.Step(action(t));
  }
  frames.push_back(env.Render(width, height));
  return frames;
}

int64_t GoldPairs(int64_t queries, double rate) {
  if (rate <= 0 || queries <= 0) return 0;
  return static_cast<int64_t>(std::llround(static_cast<double>(queries) * rate / (1.0 - rate)));
}

HumanTeacher::HumanTeacher(HumanTeacherConfig config, const EpisodeStore* episodes,
                           std::function<void(const std::string&)> say)
    : config_(std::move(config)),
      episodes_(episodes),
      say_(std::move(say)),
      store_(LabelStore::Open(config_.store_path)),
      render_env_(MakeEnv(config_.task)) {
  if (config_.gold_rate < 0 || config_.gold_rate > 0.5) {
    throw Error("config key 'pref.human_gold_rate': " + std::to_string(config_.gold_rate) +
                " is not in [0, 0.5]");
  }
}

HumanTeacher::~HumanTeacher() = default;

std::vector<PairSpec> HumanTeacher::Publishable(const FeedbackQueries& queries) {
  // Swaps and gold draws from a stream of this session's step: nothing to checkpoint.
  Rng rng = Rng(config_.seed).Derive("human@" + std::to_string(queries.step));
  // Plain ints, not a structured binding: the lambda below captures them (clang 14 cannot).
  const std::pair<int, int> size = FrameSize(render_env_->spec(), config_.frame_size);
  const int w = size.first, h = size.second;
  const uint64_t first_id = episodes_->size() > 0 ? episodes_->episode(0).id : 0;
  const auto clip = [&](const Segment& s) {
    const uint64_t i = s.episode_id - first_id;
    SEER_CHECK(s.episode_id >= first_id && i < static_cast<uint64_t>(episodes_->size()))
        << "episode " << s.episode_id << " of a query is not in the episode store";
    return MakeClip(RenderSegment(*render_env_, episodes_->episode(static_cast<int>(i)), s, w, h));
  };
  std::vector<PairSpec> specs;
  for (size_t i = 0; i < queries.pairs.size(); ++i) {
    const SegmentPair& q = queries.pairs[i];
    PairSpec p;
    p.first = Ref(q.first);
    p.second = Ref(q.second);
    p.swapped = rng.Below(2) == 1;
    if (i < queries.model_p.size()) p.model_p = queries.model_p[i];
    p.first_clip = clip(q.first);
    p.second_clip = clip(q.second);
    p.first_data = EncodeSegment(q.first);
    p.second_data = EncodeSegment(q.second);
    specs.push_back(std::move(p));
  }
  // Gold pairs: earlier pairs answered decisively, drawn without replacement, shown again with a
  // fresh swap at random positions. Their clips and records are the original's.
  std::vector<int64_t> candidates;
  for (const auto& row : store_.AllLabels()) {
    if (!row.pair.spec.gold_of && row.label.preference != Preference::kSkip) {
      candidates.push_back(row.pair.id);
    }
  }
  const int64_t gold = std::min<int64_t>(
      GoldPairs(static_cast<int64_t>(queries.pairs.size()), config_.gold_rate),
      static_cast<int64_t>(candidates.size()));
  for (int64_t g = 0; g < gold; ++g) {
    std::swap(candidates[g], candidates[g + rng.Below(candidates.size() - g)]);
    const int64_t id = candidates[g];
    const auto original = store_.Pair(id);
    PairSpec p;
    p.first = original->spec.first;
    p.second = original->spec.second;
    p.swapped = rng.Below(2) == 1;
    p.gold_of = id;
    p.first_clip = store_.PairClip(id, false);
    p.second_clip = store_.PairClip(id, true);
    p.first_data = store_.PairSegmentData(id, false);
    p.second_data = store_.PairSegmentData(id, true);
    specs.insert(specs.begin() + static_cast<int64_t>(rng.Below(specs.size() + 1)), std::move(p));
  }
  return specs;
}

void HumanTeacher::Ask(const FeedbackQueries& queries) {
  SEER_CHECK(!pending_) << "HumanTeacher: a session is already pending";
  const double now = WallClock();
  const double deadline = config_.timeout_s > 0 ? now + config_.timeout_s : 0;
  // A session already published at this step (the trainer was stopped after publishing): the
  // person's answers belong to its pairs, so it is reused, never published twice.
  if (const auto id = store_.SessionAtStep(queries.step)) {
    pending_ = Pending{*id, queries.step, deadline};
    say_("feedback session at step " + std::to_string(queries.step) + ": the label store " +
         config_.store_path + " already holds it (session " + std::to_string(*id) + ", " +
         (store_.SessionOpen(*id) ? "open" : "closed") + "); reusing it");
    return;
  }
  const auto specs = Publishable(queries);
  const int64_t id = store_.PublishSession(queries.step, specs, now);
  pending_ = Pending{id, queries.step, deadline};
  int64_t gold = 0;
  for (const auto& p : specs) gold += p.gold_of.has_value();
  say_("feedback session at step " + std::to_string(queries.step) + ": published " +
       std::to_string(specs.size()) + " pairs (" + std::to_string(gold) +
       " repeats) as session " + std::to_string(id) + " of " + config_.store_path +
       "; open for answers " +
       (config_.timeout_s > 0 ? "for up to " + Seconds(config_.timeout_s)
                              : std::string("without a time limit")) +
       " (seer label serve on the run directory)");
}

std::optional<FeedbackAnswers> HumanTeacher::Answers(bool wait,
                                                     const std::function<bool()>& keep_waiting) {
  if (!pending_) return std::nullopt;
  for (;;) {
    if (const auto done = PollSession(store_, pending_->session_id, pending_->deadline)) {
      FeedbackAnswers a = Read(done->session_id);
      a.withdrawn = done->withdrawn;
      if (done->timed_out) {
        say_("feedback session at step " + std::to_string(pending_->step) + " timed out: " +
             std::to_string(done->withdrawn) + " unanswered pairs withdrawn (not counted)");
      }
      pending_.reset();
      return a;
    }
    if (!wait || (keep_waiting && !keep_waiting())) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::duration<double>(config_.poll_s));
  }
}

FeedbackAnswers HumanTeacher::Read(int64_t session_id) const {
  // The closed session's labels in pair order, each pair rebuilt from its stored records.
  std::map<int64_t, Preference> label;
  for (const auto& l : store_.SessionLabels(session_id)) label[l.pair_id] = l.preference;
  FeedbackAnswers a;
  for (const auto& p : store_.SessionPairs(session_id)) {
    const auto it = label.find(p.id);
    if (it == label.end()) continue;  // withdrawn
    if (p.spec.gold_of) {             // consistency only
      ++a.gold;
      continue;
    }
    const std::string what = "label store '" + config_.store_path + "' pair " +
                             std::to_string(p.id);
    const auto d1 = store_.PairSegmentData(p.id, false), d2 = store_.PairSegmentData(p.id, true);
    if (!d1 || !d2) throw Error(what + ": no segment record (not published by seer train)");
    SegmentPair pair{DecodeSegment(*d1, what + " segment 1"),
                     DecodeSegment(*d2, what + " segment 2")};
    a.pairs.push_back(std::move(pair));
    a.labels.push_back(ToLabel(it->second));
  }
  return a;
}

std::vector<uint8_t> HumanTeacher::SaveState() const {
  ByteWriter w;
  w.Put<uint8_t>(pending_.has_value());
  w.Put<int64_t>(pending_ ? pending_->session_id : 0);
  w.Put<int64_t>(pending_ ? pending_->step : 0);
  return w.Take();
}

void HumanTeacher::LoadState(std::span<const uint8_t> state, const std::string& what) {
  ByteReader r(state, what);
  const bool has = r.Get<uint8_t>() != 0;
  const int64_t id = r.Get<int64_t>(), step = r.Get<int64_t>();
  r.ExpectEnd();
  pending_.reset();
  if (!has) return;
  // The session the checkpoint waited for; the timeout starts again from the restart.
  if (store_.SessionAtStep(step) != id) {
    throw Error(what + ": session " + std::to_string(id) + " (step " + std::to_string(step) +
                ") was pending, but the label store '" + config_.store_path +
                "' does not hold it");
  }
  pending_ = Pending{id, step,
                     config_.timeout_s > 0 ? WallClock() + config_.timeout_s : 0.0};
}

}  // namespace seer
