// Scripted teachers with B-Pref's parameters (Lee et al., 2021, "B-Pref"; algorithms.md §c.4).
//
// The rules apply in B-Pref's order to each pair of segments with true returns R1, R2 (sums over
// real steps; padded steps count for nothing):
//   1. skip:    max(R1, R2) ≤ thres_skip (when ε_skip > 0)           → Label::kSkip
//   2. equal:   |R1 − R2| < thres_equal (undiscounted sums)          → Label::kEqual at the end
//   3. myopic:  step k of a segment with L real steps weighs γ^(L−1−k) (the last real step 1)
//   4. label:   rational (β ≤ 0): σ2 preferred iff R1 < R2 (ties prefer σ1, as B-Pref);
//               Bradley–Terry (β > 0): P(σ2 ≻ σ1) = exp(βR2) / (exp(βR1) + exp(βR2))
//   5. mistake: each label flipped with probability ε_mistake
// Thresholds come from recent behaviour: mean true return of the last 10 training episodes ×
// (H / max_episode_steps) × ε (SetThresholds). B-Pref accidentally squares ε after the first
// session; `square_eps_after_first` reproduces that quirk (off by default, decisions.md item 10).
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "seer/core/rng.h"
#include "seer/pref/label.h"
#include "seer/replay/episode_store.h"

namespace seer {

struct TeacherConfig {
  double beta = -1.0;          // β: rationality of the Bradley–Terry teacher; ≤ 0: rational (oracle)
  double gamma = 1.0;          // γ: myopic discount (1: not myopic)
  double eps_mistake = 0.0;    // ε: probability of flipping a label
  double eps_skip = 0.0;       // ε_skip: skip threshold factor (0: never skip)
  double eps_equal = 0.0;      // ε_equal: equal threshold factor (0: never equal)
  bool square_eps_after_first = false;  // B-Pref's ε² quirk in later sessions
  bool ties_equal = false;     // exact ties of R1, R2 labelled equal (B-Pref: σ1 preferred)
};

// B-Pref's named teachers: oracle, noisy (β = 1), myopic (γ = 0.9), mistake (ε = 0.1),
// skip (ε_skip = 0.1), equal (ε_equal = 0.1). Throws seer::Error naming the valid presets.
TeacherConfig TeacherPreset(const std::string& name);
std::vector<std::string> TeacherPresetNames();

class ScriptedTeacher {
 public:
  explicit ScriptedTeacher(TeacherConfig config);

  // Sets the skip and equal thresholds before a session from the mean true return of recent
  // episodes (B-Pref: the last 10), scaled by H / max_episode_steps.
  void SetThresholds(double mean_recent_return, int64_t segment_length, int64_t max_episode_steps);

  // Labels each pair; every random draw comes from `rng`.
  std::vector<seer::Label> LabelPairs(const std::vector<SegmentPair>& pairs, Rng& rng) const;
  seer::Label LabelOne(const SegmentPair& pair, Rng& rng) const;

  // The myopic (γ-weighted) return of a segment.
  double WeightedReturn(const Segment& s) const;

  const TeacherConfig& config() const { return config_; }
  double thres_skip() const { return thres_skip_; }
  double thres_equal() const { return thres_equal_; }
  int sessions() const { return sessions_; }
  void set_sessions(int n) { sessions_ = n; }  // resume
  // Replaces the equal threshold (offline labels calibrated to an equal share, data/labels.h).
  void set_thres_equal(double t) { thres_equal_ = t; }

 private:
  TeacherConfig config_;
  double thres_skip_ = 0.0, thres_equal_ = 0.0;
  int sessions_ = 0;
};

// Where a feedback session's labels come from (DESIGN §3). The trainer asks a session's queries
// and later takes its answers; it never knows whether a script, a file or a person answered.
struct FeedbackQueries {
  int64_t step = 0;                 // environment step of the session: its identity
  std::vector<SegmentPair> pairs;   // the selected queries
  std::vector<double> model_p;      // the reward model's P(σ1 ≻ σ2) per query (empty: none yet)
};

struct FeedbackAnswers {
  // The pairs answered (labels and skips), in order: they count toward the budget. A teacher
  // may answer other pairs than those asked (a person's session published before a restart).
  std::vector<SegmentPair> pairs;
  std::vector<seer::Label> labels;
  int64_t withdrawn = 0;  // asked but never answered: not counted toward the budget
  int64_t gold = 0;       // repeat pairs answered (consistency only; never in `pairs`)
};

class Teacher {
 public:
  virtual ~Teacher() = default;
  // Before a session: the mean true return of recent episodes (scripted thresholds).
  virtual void BeginSession(double mean_recent_return, int64_t segment_length,
                            int64_t max_episode_steps) {}
  // Asks for the labels of a session; at most one session is pending at a time.
  virtual void Ask(const FeedbackQueries& queries) = 0;
  // The answers of the pending session once it is over. `wait` false: nullopt while it is still
  // being answered; true: blocks until it is over or `keep_waiting` returns false (nullopt).
  virtual std::optional<FeedbackAnswers> Answers(bool wait,
                                                 const std::function<bool()>& keep_waiting) = 0;
  virtual bool pending() const = 0;
  // A pending session survives a checkpoint (empty: nothing to keep).
  virtual std::vector<uint8_t> SaveState() const { return {}; }
  virtual void LoadState(std::span<const uint8_t> state, const std::string& what) {}
  // Sessions begun (resume).
  virtual void set_sessions(int n) {}
};

// A scripted teacher behind the Teacher interface: it answers every query at once, drawing from
// `rng` (the run's teacher stream), so the draws are those of ScriptedTeacher::LabelPairs.
class ScriptedSessions : public Teacher {
 public:
  ScriptedSessions(TeacherConfig config, Rng* rng) : teacher_(config), rng_(rng) {}
  void BeginSession(double mean_recent_return, int64_t segment_length,
                    int64_t max_episode_steps) override {
    teacher_.SetThresholds(mean_recent_return, segment_length, max_episode_steps);
  }
  void Ask(const FeedbackQueries& queries) override;
  std::optional<FeedbackAnswers> Answers(bool wait,
                                         const std::function<bool()>& keep_waiting) override;
  bool pending() const override { return answers_.has_value(); }
  void set_sessions(int n) override { teacher_.set_sessions(n); }
  const ScriptedTeacher& teacher() const { return teacher_; }

 private:
  ScriptedTeacher teacher_;
  Rng* rng_;
  std::optional<FeedbackAnswers> answers_;
};

}  // namespace seer
