// A person as the trainer's teacher (pref.teacher=human; DESIGN §1b, docs/human.md). Torch-free.
//
// Asking a session renders each query's two segments on a render env of its own (the episode's
// start state restored, its stored actions replayed, one frame per step), publishes the pairs to
// the run's label store with the reward model's P(σ1 ≻ σ2), a random left/right swap and a share
// of repeat (gold) pairs, and returns. The answers are read from the store once the session has
// closed (every pair answered, or the timeout): withdrawn pairs are not answers, gold answers
// only measure consistency. A session is identified by its environment step: asking at a step
// where the store already holds a session (a restarted trainer) reuses it, and its pairs are
// rebuilt from the segment records stored with them, never from the new queries.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "seer/core/env.h"
#include "seer/human/label_store.h"
#include "seer/pref/teacher.h"
#include "seer/replay/episode_store.h"

namespace seer {

struct HumanTeacherConfig {
  std::string store_path;  // RUN_DIR/labels.sqlite (seer label serve RUN_DIR serves it)
  std::string task;        // registered task: the render env
  uint64_t seed = 0;       // swaps and gold draws: a stream per session step, nothing kept
  double timeout_s = 900;  // pref.human_timeout: seconds a session stays open (≤ 0: no limit)
  double gold_rate = 0.1;  // pref.human_gold_rate: share of a session's pairs that are repeats
  int frame_size = 0;      // pref.human_frame_size: frame width and height (0: see FrameSize)
  double poll_s = 0.2;     // seconds between looks at the store while blocking
};

// The frame size of a task's clips: image observations (Sokoban) at their own size, as they
// are; anything else `requested`, or 128 when that is 0.
std::pair<int, int> FrameSize(const EnvSpec& spec, int requested);

// The segment record stored with a published pair, and back (throws seer::Error naming `what`).
std::vector<uint8_t> EncodeSegment(const Segment& s);
Segment DecodeSegment(std::span<const uint8_t> data, const std::string& what);

// The frames of `segment` of `episode`: its start state restored on `env`, its actions replayed;
// the state before each real step, then the state after the last one. Throws seer::Error when
// the replay does not reproduce the stored observations.
std::vector<Image> RenderSegment(Env& env, const Episode& episode, const Segment& segment,
                                 int width, int height);

// The number of gold pairs added to a session of `queries` queries at `rate` (rate / (1 − rate)
// per query, rounded, so that gold pairs are `rate` of the session).
int64_t GoldPairs(int64_t queries, double rate);

class HumanTeacher : public Teacher {
 public:
  // `episodes` is the trainer's episode store, from which the queries come (for rendering).
  HumanTeacher(HumanTeacherConfig config, const EpisodeStore* episodes,
               std::function<void(const std::string&)> say);
  ~HumanTeacher() override;

  void Ask(const FeedbackQueries& queries) override;
  std::optional<FeedbackAnswers> Answers(bool wait,
                                         const std::function<bool()>& keep_waiting) override;
  bool pending() const override { return pending_.has_value(); }
  std::vector<uint8_t> SaveState() const override;
  void LoadState(std::span<const uint8_t> state, const std::string& what) override;

  LabelStore& store() { return store_; }

 private:
  struct Pending {
    int64_t session_id = 0, step = 0;
    double deadline = 0;  // seconds since the epoch; 0: none
  };
  std::vector<PairSpec> Publishable(const FeedbackQueries& queries);
  void Wait(int64_t session_id, int64_t step, const char* how);
  FeedbackAnswers Read(int64_t session_id) const;

  HumanTeacherConfig config_;
  const EpisodeStore* episodes_;
  std::function<void(const std::string&)> say_;
  LabelStore store_;
  std::unique_ptr<Env> render_env_;
  std::optional<Pending> pending_;
};

}  // namespace seer
