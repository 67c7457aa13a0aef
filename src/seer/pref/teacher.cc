#include "seer/pref/teacher.h"

#include <cmath>

#include "seer/core/error.h"
#include "seer/core/strings.h"

namespace seer {

const char* LabelName(Label l) {
  switch (l) {
    case Label::kFirst: return "first";
    case Label::kSecond: return "second";
    case Label::kEqual: return "equal";
    case Label::kSkip: return "skip";
  }
  return "?";
}

std::vector<std::string> TeacherPresetNames() {
  return {"oracle", "noisy", "myopic", "mistake", "skip", "equal"};
}

TeacherConfig TeacherPreset(const std::string& name) {
  TeacherConfig c;
  if (name == "oracle") return c;
  if (name == "noisy") c.beta = 1.0;
  else if (name == "myopic") c.gamma = 0.9;
  else if (name == "mistake") c.eps_mistake = 0.1;
  else if (name == "skip") c.eps_skip = 0.1;
  else if (name == "equal") c.eps_equal = 0.1;
  else {
    const auto names = TeacherPresetNames();
    throw Error("unknown teacher '" + name + "' (did you mean '" + NearestMatch(name, names) +
                "'?); teachers: " + Join(names));
  }
  return c;
}

ScriptedTeacher::ScriptedTeacher(TeacherConfig config) : config_(config) {
  SEER_CHECK(config.gamma > 0 && config.gamma <= 1) << "teacher gamma must be in (0, 1]";
  SEER_CHECK(config.eps_mistake >= 0 && config.eps_mistake <= 1) << "eps_mistake in [0, 1]";
}

void ScriptedTeacher::SetThresholds(double mean_recent_return, int64_t segment_length,
                                    int64_t max_episode_steps) {
  const double margin = mean_recent_return * static_cast<double>(segment_length) /
                        static_cast<double>(max_episode_steps);
  const bool squared = config_.square_eps_after_first && sessions_ > 0;
  const double skip = squared ? config_.eps_skip * config_.eps_skip : config_.eps_skip;
  const double equal = squared ? config_.eps_equal * config_.eps_equal : config_.eps_equal;
  thres_skip_ = margin * skip;
  thres_equal_ = margin * equal;
  ++sessions_;
}

double ScriptedTeacher::WeightedReturn(const Segment& s) const {
  if (config_.gamma == 1.0) return s.TrueReturn();
  const int64_t L = s.valid_steps();
  double r = 0, w = 1;
  // Real steps are a prefix of the segment; the last real one weighs 1.
  for (int64_t k = L - 1; k >= 0; --k) {
    r += w * s.reward[k];
    w *= config_.gamma;
  }
  return r;
}

Label ScriptedTeacher::LabelOne(const SegmentPair& p, Rng& rng) const {
  const double r1 = p.first.TrueReturn(), r2 = p.second.TrueReturn();
  // 1. skip pairs where neither segment is good enough (only when ε_skip > 0).
  if (config_.eps_skip > 0 && std::max(r1, r2) <= thres_skip_) return Label::kSkip;
  // 2. the equal mask uses the undiscounted returns.
  const bool equal = std::fabs(r1 - r2) < thres_equal_ || (config_.ties_equal && r1 == r2);
  // 3. myopic weighting.
  const double w1 = WeightedReturn(p.first), w2 = WeightedReturn(p.second);
  // 4. rational or Bradley–Terry label.
  Label l;
  if (config_.beta > 0) {
    const double p2 = 1.0 / (1.0 + std::exp(-config_.beta * (w2 - w1)));
    l = rng.Uniform() < p2 ? Label::kSecond : Label::kFirst;
  } else {
    l = w1 < w2 ? Label::kSecond : Label::kFirst;
  }
  // 5. mistakes flip the label (drawn for every pair, as B-Pref does).
  if (config_.eps_mistake > 0 && rng.Uniform() < config_.eps_mistake) {
    l = l == Label::kFirst ? Label::kSecond : Label::kFirst;
  }
  return equal ? Label::kEqual : l;
}

std::vector<Label> ScriptedTeacher::LabelPairs(const std::vector<SegmentPair>& pairs, Rng& rng) const {
  std::vector<seer::Label> out;
  out.reserve(pairs.size());
  for (const auto& p : pairs) out.push_back(LabelOne(p, rng));
  return out;
}

void ScriptedSessions::Ask(const FeedbackQueries& queries) {
  SEER_CHECK(!answers_) << "ScriptedSessions: a session is already pending";
  FeedbackAnswers a;
  a.labels = teacher_.LabelPairs(queries.pairs, *rng_);
  a.pairs = queries.pairs;
  answers_ = std::move(a);
}

std::optional<FeedbackAnswers> ScriptedSessions::Answers(bool,
                                                         const std::function<bool()>&) {
  std::optional<FeedbackAnswers> out = std::move(answers_);
  answers_.reset();
  return out;
}

}  // namespace seer
