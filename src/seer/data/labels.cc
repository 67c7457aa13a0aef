#include "seer/data/labels.h"

#include <xxhash.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "seer/core/error.h"
#include "seer/core/fs.h"
#include "seer/core/rng.h"
#include "seer/pref/teacher.h"
#include "seer/replay/episode_store.h"

namespace seer::data {
namespace {

constexpr const char* kFormat = "seer-offline-labels 1";
constexpr const char* kContentKey = "content_xxh64";

// XXH64 of a label file's text without its content_xxh64 line, as 16 hex digits.
std::string ContentChecksum(const std::string& text_without_the_line) {
  char buf[20];
  std::snprintf(buf, sizeof(buf), "%016" PRIx64,
                static_cast<uint64_t>(
                    XXH64(text_without_the_line.data(), text_without_the_line.size(), 0)));
  return buf;
}

// The file's content_xxh64 line, if it has one: its value, its number, and the checksum of
// the rest of the file.
struct ContentCheck {
  bool present = false;
  std::string stored, actual;
  int line = 0;
};

ContentCheck FindContentCheck(const std::string& text) {
  ContentCheck c;
  const std::string prefix = std::string(kContentKey) + ":";
  size_t begin = 0;
  for (int n = 1; begin < text.size(); ++n) {
    size_t end = text.find('\n', begin);
    end = end == std::string::npos ? text.size() : end + 1;
    if (text.compare(begin, prefix.size(), prefix) == 0) {
      c.present = true;
      c.line = n;
      std::string value = text.substr(begin + prefix.size(), end - begin - prefix.size());
      while (!value.empty() && (value.front() == ' ')) value.erase(value.begin());
      while (!value.empty() && (value.back() == '\n' || value.back() == '\r')) value.pop_back();
      c.stored = value;
      c.actual = ContentChecksum(text.substr(0, begin) + text.substr(end));
      break;
    }
    begin = end;
  }
  return c;
}

void VerifyContent(const ContentCheck& c, const std::string& path) {
  if (!c.present || c.stored == c.actual) return;
  throw Error(path + " line " + std::to_string(c.line) + ": key '" + kContentKey + "': " +
              c.stored + " does not match the file's contents (" + c.actual +
              "): the file is damaged, or was edited after seer wrote it (delete this line to "
              "accept the edits)");
}

std::string Str(int64_t v) { return std::to_string(v); }

// Shortest text that reads back to the same double.
std::string Num(double v) {
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof(buf), "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

Label FromPt(int64_t v, bool* ok) {
  *ok = true;
  if (v == 0) return Label::kFirst;
  if (v == 1) return Label::kSecond;
  if (v == -1) return Label::kEqual;
  *ok = false;
  return Label::kFirst;
}

// The true return of transitions [start, start + H).
double SegmentReturn(const TransitionStore& view, int64_t start, int64_t H) {
  double r = 0;
  for (int64_t k = 0; k < H; ++k) r += view.reward(start + k);
  return r;
}

// The teacher's view of a window: rewards and a full mask (observations are not needed).
Segment MakeSegment(const TransitionStore& view, int64_t start, int64_t H) {
  Segment s;
  s.start = start;
  s.length = H;
  s.reward.resize(H);
  s.mask.assign(H, 1.0f);
  for (int64_t k = 0; k < H; ++k) s.reward[k] = view.reward(start + k);
  return s;
}

Label Oracle(double r1, double r2, bool ties_equal) {
  if (r1 == r2 && ties_equal) return Label::kEqual;
  return r1 < r2 ? Label::kSecond : Label::kFirst;
}

bool ParseInt(const std::string& text, int64_t* v) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  *v = x;
  return true;
}

bool ParseDouble(const std::string& text, double* v) {
  if (text.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(text.c_str(), &end);
  return *end == '\0' && std::isfinite(*v);
}

void CheckTies(const std::string& ties, const std::string& where) {
  if (ties != "equal" && ties != "first") {
    throw Error(where + "ties '" + ties + "' is not one of: equal, first");
  }
}

// Mean reward per transition × H: the offline stand-in for B-Pref's recent-episode margin.
double Margin(const TransitionStore& view, int64_t H) {
  if (view.size == 0) return 0.0;
  double sum = 0;
  for (int64_t i = 0; i < view.size; ++i) sum += view.reward(i);
  return sum / static_cast<double>(view.size) * static_cast<double>(H);
}

// Reads "start_1 start_2 label" lines; `line_offset` is the file line of lines[0].
std::vector<OfflinePair> ParsePairLines(const std::vector<std::string>& lines, int line_offset,
                                        const std::string& path) {
  std::vector<OfflinePair> pairs;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string where = path + " line " + std::to_string(line_offset + i) + ": ";
    std::istringstream in(lines[i]);
    std::string a, b, c, extra;
    in >> a >> b >> c;
    if (c.empty() || (in >> extra)) {
      throw Error(where + "expected 'start_1 start_2 label', got '" + lines[i] + "'");
    }
    OfflinePair p;
    int64_t l = 0;
    bool ok = false;
    if (!ParseInt(a, &p.start_1) || !ParseInt(b, &p.start_2) || !ParseInt(c, &l)) {
      throw Error(where + "expected three integers, got '" + lines[i] + "'");
    }
    p.label = FromPt(l, &ok);
    if (!ok) throw Error(where + "label " + c + " is not 0 (first), 1 (second) or -1 (equal)");
    pairs.push_back(p);
  }
  return pairs;
}

// Every pair's segments must lie in the view, each within one trajectory.
void CheckPairs(const std::vector<OfflinePair>& pairs, const std::vector<int>& lines,
                const TransitionStore& view, int64_t H, const std::string& path) {
  for (size_t i = 0; i < pairs.size(); ++i) {
    for (int which = 1; which <= 2; ++which) {
      const int64_t start = which == 1 ? pairs[i].start_1 : pairs[i].start_2;
      const std::string why = CheckSegment(view, start, H);
      if (!why.empty()) {
        throw Error(path + " line " + std::to_string(lines[i]) + ": segment " +
                    std::to_string(which) + " (start " + std::to_string(start) + "): " + why);
      }
    }
  }
}

}  // namespace

int PtLabel(Label label) {
  switch (label) {
    case Label::kFirst: return 0;
    case Label::kSecond: return 1;
    case Label::kEqual: return -1;
    case Label::kSkip: break;
  }
  throw Error("a skipped pair has no PT label");
}

std::string CheckSegment(const TransitionStore& view, int64_t start, int64_t H) {
  if (H <= 0) return "segment length " + Str(H) + " is not positive";
  if (start < 0) return "negative start";
  if (start + H > view.size) {
    return "window [" + Str(start) + ", " + Str(start + H) + ") passes the end of the " +
           Str(view.size) + " transitions of the qlearning view";
  }
  for (int64_t k = 1; k < H; ++k) {
    const int64_t t = start + k;
    if (view.done(t - 1)) {
      return "crosses a trajectory end: transition " + Str(t - 1) + " (raw row " +
             Str(view.source_row[t - 1]) + ") is a terminal";
    }
    if (view.source_row[t] != view.source_row[t - 1] + 1) {
      return "crosses a trajectory end: transitions " + Str(t - 1) + " and " + Str(t) +
             " are raw rows " + Str(view.source_row[t - 1]) + " and " +
             Str(view.source_row[t]) + " (a timeout between them)";
    }
  }
  return "";
}

namespace {
// Transition t continues into t + 1 within one trajectory: no terminal at t, consecutive raw rows.
bool JoinedToNext(const TransitionStore& view, int64_t t) {
  return t + 1 < view.size && !view.done(t) && view.source_row[t + 1] == view.source_row[t] + 1;
}
}  // namespace

std::vector<int64_t> ValidSegmentStarts(const TransitionStore& view, int64_t H) {
  // A run of transitions joined to their successors; every start with H − 1 joins after it.
  std::vector<int64_t> starts;
  if (H <= 0 || view.size < H) return starts;
  // reach[t]: consecutive transitions of one trajectory from t on, t included, counted from
  // the end (t joins t + 1 when t is no terminal and their raw rows are consecutive).
  int64_t run = 0;
  std::vector<int64_t> reach(view.size, 0);
  for (int64_t t = view.size - 1; t >= 0; --t) {
    run = JoinedToNext(view, t) ? run + 1 : 1;
    reach[t] = run;
  }
  for (int64_t t = 0; t < view.size; ++t) {
    if (reach[t] >= H) starts.push_back(t);
  }
  return starts;
}

std::vector<TrajectoryStarts> ValidStartsByTrajectory(const TransitionStore& view, int64_t H) {
  std::vector<TrajectoryStarts> out;
  if (H <= 0) return out;
  // A trajectory: a maximal run of transitions, each joined to the next (no terminal between,
  // consecutive raw rows). It holds length − H + 1 starts when that is positive.
  int64_t begin = 0;
  for (int64_t t = 0; t < view.size; ++t) {
    if (JoinedToNext(view, t)) continue;
    const int64_t length = t + 1 - begin;
    if (length >= H) out.push_back({begin, length - H + 1});
    begin = t + 1;
  }
  return out;
}

std::string DatasetChecksum(const D4rlDataset& d) {
  XXH64_state_t* state = XXH64_createState();
  SEER_CHECK(state != nullptr) << "XXH64_createState";
  XXH64_reset(state, 0);
  const int64_t sizes[3] = {d.rows, d.obs_dim, d.act_dim};
  XXH64_update(state, sizes, sizeof(sizes));
  XXH64_update(state, d.observations.data(), d.observations.size() * sizeof(float));
  XXH64_update(state, d.actions.data(), d.actions.size() * sizeof(float));
  XXH64_update(state, d.rewards.data(), d.rewards.size() * sizeof(float));
  XXH64_update(state, d.terminals.data(), d.terminals.size());
  XXH64_update(state, d.timeouts.data(), d.timeouts.size());
  const uint64_t h = XXH64_digest(state);
  XXH64_freeState(state);
  char buf[20];
  std::snprintf(buf, sizeof(buf), "%016" PRIx64, h);
  return buf;
}

void RecountStats(const TransitionStore& view, OfflineLabels& labels) {
  OfflineLabelStats& s = labels.stats;
  const int64_t asked = s.asked, skipped = s.skipped;
  s = OfflineLabelStats{};
  s.asked = asked;
  s.skipped = skipped;
  const bool ties_equal = labels.ties == "equal";
  for (const auto& p : labels.pairs) {
    const double r1 = SegmentReturn(view, p.start_1, labels.segment);
    const double r2 = SegmentReturn(view, p.start_2, labels.segment);
    const Label oracle = Oracle(r1, r2, ties_equal);
    if (p.label == Label::kFirst) ++s.first;
    if (p.label == Label::kSecond) ++s.second;
    if (p.label == Label::kEqual) ++s.equal;
    if (p.label == oracle) ++s.oracle_agree;
    if (p.label != Label::kEqual) {
      ++s.strict;
      if (p.label == oracle) ++s.strict_agree;
    }
  }
}

double EqualShareThreshold(std::vector<double> gaps, double share) {
  const auto n = static_cast<int64_t>(gaps.size());
  const int64_t k = std::clamp<int64_t>(std::llround(share * static_cast<double>(n)), 0, n);
  if (k == 0 || n == 0) return 0.0;
  std::sort(gaps.begin(), gaps.end());
  if (k == n) return gaps.back() + 1.0;
  return 0.5 * (gaps[k - 1] + gaps[k]);
}

std::vector<int64_t> RoundSizes(int64_t pairs, int64_t rounds) {
  std::vector<int64_t> sizes(rounds, pairs / rounds);
  for (int64_t r = 0; r < pairs % rounds; ++r) ++sizes[r];
  return sizes;
}

OfflineLabels MakeScriptedLabels(const D4rlDataset& dataset, const TransitionStore& view,
                                 const std::string& dataset_name,
                                 const ScriptedLabelOptions& options,
                                 const CandidateScorer& scorer) {
  CheckTies(options.ties, "--ties: ");
  if (options.pairs <= 0) throw Error("--pairs: " + Str(options.pairs) + " is not positive");
  const bool disagreement = options.sampling == "disagreement";
  if (!disagreement && options.sampling != "uniform") {
    throw Error("--sampling: '" + options.sampling + "' (uniform, disagreement)");
  }
  if (options.rounds < 1 || options.rounds > options.pairs) {
    throw Error("--rounds: " + Str(options.rounds) + " (1.." + Str(options.pairs) +
                ", at most one round per pair)");
  }
  if (disagreement && options.rounds < 2) {
    throw Error("--rounds: disagreement needs at least 2 rounds (the first is uniform)");
  }
  if (options.multiplier < 1) {
    throw Error("--multiplier: " + Str(options.multiplier) + " is not positive");
  }
  if (disagreement && !scorer) throw Error("--sampling disagreement: no reward model to score with");
  if (!(options.equal_share >= 0 && options.equal_share < 1)) {
    throw Error("--equal-share: " + Num(options.equal_share) + " (a share in [0, 1); 0: off)");
  }
  if (options.equal_share > 0 && disagreement) {
    throw Error("--equal-share: needs --sampling uniform (every pair is drawn before labelling)");
  }
  const bool by_trajectory = options.draw == "trajectory";
  if (!by_trajectory && options.draw != "start") {
    throw Error("--draw: '" + options.draw + "' (trajectory, start)");
  }
  const int64_t H = options.segment;
  const std::vector<int64_t> starts = ValidSegmentStarts(view, H);
  const std::vector<TrajectoryStarts> trajectories = ValidStartsByTrajectory(view, H);
  if (starts.empty()) {
    throw Error(dataset_name + ": no trajectory of the qlearning view holds a segment of " +
                Str(H) + " transitions");
  }
  OfflineLabels out;
  out.dataset = dataset_name;
  out.dataset_checksum = DatasetChecksum(dataset);
  out.transitions = view.size;
  out.segment = H;
  out.source = "teacher";
  out.teacher = options.teacher;
  out.ties = options.ties;
  out.seed = options.seed;
  out.draw = options.draw;
  out.sampling = options.sampling;
  out.rounds = disagreement ? options.rounds : 1;
  out.multiplier = options.multiplier;
  out.equal_share_target = options.equal_share;

  // The teacher with thresholds from the dataset's returns (see labels.h).
  TeacherConfig tc = TeacherPreset(options.teacher);
  tc.ties_equal = options.ties == "equal";
  ScriptedTeacher teacher(tc);
  out.margin = Margin(view, H);
  teacher.SetThresholds(out.margin, H, H);
  out.thres_skip = teacher.thres_skip();
  out.thres_equal = teacher.thres_equal();

  // Pairs: both starts drawn independently from the valid ones, then labelled in the order
  // asked. Uniform draws the same sequence whatever the rounds.
  Rng root(options.seed);
  Rng draw = root.Derive("offline_pairs"), label_rng = root.Derive("offline_teacher");
  const uint64_t n = starts.size(), m = trajectories.size();
  const auto draw_start = [&]() {
    if (!by_trajectory) return starts[draw.Below(n)];
    const TrajectoryStarts& j = trajectories[draw.Below(m)];
    return j.first + static_cast<int64_t>(draw.Below(static_cast<uint64_t>(j.count)));
  };
  const auto ask = [&](const OfflinePair& c) {
    SegmentPair pair;
    pair.first = MakeSegment(view, c.start_1, H);
    pair.second = MakeSegment(view, c.start_2, H);
    const Label l = teacher.LabelOne(pair, label_rng);
    if (l == Label::kSkip) {
      ++out.stats.skipped;
      return;
    }
    out.pairs.push_back({c.start_1, c.start_2, l});
  };
  // A round's candidates (the teacher draws from its own stream, so drawing a round's pairs
  // before labelling them draws what drawing them one by one would).
  const auto draw_pairs = [&](int64_t count) {
    std::vector<OfflinePair> c(count);
    for (auto& p : c) {
      p.start_1 = draw_start();
      p.start_2 = draw_start();
    }
    return c;
  };
  for (const int64_t q : RoundSizes(options.pairs, out.rounds)) {
    if (!disagreement || out.pairs.empty()) {
      const std::vector<OfflinePair> round = draw_pairs(q);
      if (options.equal_share > 0) {
        // Calibrated equal share (uniform: one round of every pair): the equal threshold from
        // the drawn pairs' return gaps.
        std::vector<double> gaps;
        for (const auto& c : round) {
          gaps.push_back(std::fabs(MakeSegment(view, c.start_1, H).TrueReturn() -
                                   MakeSegment(view, c.start_2, H).TrueReturn()));
        }
        teacher.set_thres_equal(EqualShareThreshold(gaps, options.equal_share));
        out.thres_equal = teacher.thres_equal();
      }
      for (const auto& c : round) ask(c);
      continue;
    }
    // Disagreement: multiplier × q candidates, the q with the largest score, best first.
    const std::vector<OfflinePair> candidates = draw_pairs(q * options.multiplier);
    const std::vector<double> score = scorer(out.pairs, candidates);
    SEER_CHECK(score.size() == candidates.size()) << "one score per candidate";
    std::vector<int64_t> order(candidates.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int64_t a, int64_t b) { return score[a] > score[b]; });
    for (int64_t i = 0; i < q; ++i) ask(candidates[order[i]]);
  }
  out.stats.asked = options.pairs;
  RecountStats(view, out);
  return out;
}

OfflineLabels ImportPtLabels(const std::string& pt_path, const D4rlDataset& dataset,
                             const TransitionStore& view, const std::string& dataset_name,
                             int64_t segment, const std::string& ties) {
  CheckTies(ties, "--ties: ");
  std::ifstream in(pt_path);
  if (!in) throw Error(pt_path + ": cannot open");
  std::vector<OfflinePair> pairs;
  std::vector<int> numbers;
  std::string line;
  std::string origin;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.rfind("# source:", 0) == 0) origin = line.substr(9);
    if (line.empty() || line[0] == '#') continue;
    pairs.push_back(ParsePairLines({line}, n, pt_path)[0]);  // errors carry the line
    numbers.push_back(n);
  }
  if (pairs.empty()) throw Error(pt_path + ": no label lines");
  CheckPairs(pairs, numbers, view, segment, pt_path);
  OfflineLabels out;
  out.dataset = dataset_name;
  out.dataset_checksum = DatasetChecksum(dataset);
  out.transitions = view.size;
  out.segment = segment;
  out.source = "pt-human";
  while (!origin.empty() && origin.front() == ' ') origin.erase(origin.begin());
  out.teacher = origin.empty() ? pt_path : origin;
  out.ties = ties;
  out.margin = Margin(view, segment);
  out.pairs = std::move(pairs);
  out.stats.asked = static_cast<int64_t>(out.pairs.size());
  RecountStats(view, out);
  return out;
}

std::string FormatLabels(const OfflineLabels& l) {
  std::ostringstream o;
  o << "# seer offline preference labels (docs/formats.md, \"Offline label file\")\n";
  o << "format: " << kFormat << "\n";
  o << "dataset: " << l.dataset << "\n";
  o << "dataset_xxh64: " << l.dataset_checksum << "\n";
  o << "transitions: " << l.transitions << "\n";
  o << "segment: " << l.segment << "\n";
  o << "index: qlearning\n";
  o << "source: " << l.source << "\n";
  o << "teacher: " << l.teacher << "\n";
  o << "ties: " << l.ties << "\n";
  o << "seed: " << l.seed << "\n";
  if (l.draw != "start") o << "draw: " << l.draw << "\n";
  if (l.sampling != "uniform") {
    o << "sampling: " << l.sampling << "\n";
    o << "rounds: " << l.rounds << "\n";
    o << "multiplier: " << l.multiplier << "\n";
  }
  if (l.equal_share_target > 0) o << "equal_share_target: " << Num(l.equal_share_target) << "\n";
  o << "margin: " << Num(l.margin) << "\n";
  o << "thres_skip: " << Num(l.thres_skip) << "\n";
  o << "thres_equal: " << Num(l.thres_equal) << "\n";
  const auto& s = l.stats;
  o << "asked: " << s.asked << "\n";
  o << "skipped: " << s.skipped << "\n";
  o << "labels: " << s.labelled() << "\n";
  o << "first: " << s.first << "\n";
  o << "second: " << s.second << "\n";
  o << "equal: " << s.equal << "\n";
  o << "equal_share: " << Num(s.equal_share()) << "\n";
  o << "oracle_agreement: " << Num(s.oracle_agreement()) << "\n";
  o << "oracle_agreement_strict: " << Num(s.strict_agreement()) << "\n";
  o << "pairs: start_1 start_2 label\n";
  for (const auto& p : l.pairs) {
    o << p.start_1 << " " << p.start_2 << " " << PtLabel(p.label) << "\n";
  }
  // The checksum of every other byte, on the line after "format:", so that damage anywhere
  // (a flipped digit of a start or a label, a cut) is an error, not other labels.
  std::string text = o.str();
  const size_t after_format = text.find('\n', text.find("format: ")) + 1;
  text.insert(after_format, std::string(kContentKey) + ": " + ContentChecksum(text) + "\n");
  return text;
}

void WriteLabels(const std::string& path, const OfflineLabels& labels) {
  WriteFileAtomic(path, FormatLabels(labels));
}

namespace {

// ParseLabels without the content check (ReadLabels checks the dataset first, so that a file
// edited into a wrong one gets the specific error).
OfflineLabels ParseLabelsUnverified(const std::string& path, ContentCheck* check) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(path + ": no such file or not readable");
  std::stringstream in;
  in << file.rdbuf();
  *check = FindContentCheck(in.str());
  // Header "key: value" lines up to "pairs:", then one pair per line.
  std::map<std::string, std::pair<std::string, int>> header;
  std::vector<std::string> pair_lines;
  std::vector<int> pair_numbers;
  bool in_pairs = false;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    if (in_pairs) {
      pair_lines.push_back(line);
      pair_numbers.push_back(n);
      continue;
    }
    const size_t colon = line.find(':');
    if (colon == std::string::npos) {
      throw Error(path + " line " + std::to_string(n) + ": expected 'key: value', got '" + line +
                  "'");
    }
    std::string key = line.substr(0, colon), value = line.substr(colon + 1);
    while (!value.empty() && value.front() == ' ') value.erase(value.begin());
    if (key == "pairs") {
      in_pairs = true;
      continue;
    }
    // Strict: a key seer does not write is a damaged or foreign file, and a repeated key would
    // make one of its values silently win.
    static const std::set<std::string> kKeys = {"format",
                                                "dataset",
                                                "dataset_xxh64",
                                                "transitions",
                                                "segment",
                                                "index",
                                                "source",
                                                "teacher",
                                                "ties",
                                                "seed",
                                                "draw",
                                                "sampling",
                                                "rounds",
                                                "multiplier",
                                                "equal_share_target",
                                                "margin",
                                                "thres_skip",
                                                "thres_equal",
                                                "asked",
                                                "skipped",
                                                "labels",
                                                "first",
                                                "second",
                                                "equal",
                                                "equal_share",
                                                "oracle_agreement",
                                                "oracle_agreement_strict",
                                                kContentKey};
    if (!kKeys.count(key)) {
      throw Error(path + " line " + std::to_string(n) + ": unknown key '" + key + "'");
    }
    if (header.count(key)) {
      throw Error(path + " line " + std::to_string(n) + ": key '" + key + "' given twice (first "
                  "on line " + std::to_string(header[key].second) + ")");
    }
    header[key] = {value, n};
  }
  const auto get = [&](const std::string& key) -> const std::string& {
    auto it = header.find(key);
    if (it == header.end()) throw Error(path + ": missing key '" + key + "'");
    return it->second.first;
  };
  const auto get_int = [&](const std::string& key) {
    int64_t v = 0;
    if (!ParseInt(get(key), &v)) {
      throw Error(path + " line " + std::to_string(header[key].second) + ": key '" + key +
                  "': '" + get(key) + "' is not an integer");
    }
    return v;
  };
  const auto get_double = [&](const std::string& key) {
    double v = 0;
    if (!ParseDouble(get(key), &v)) {
      throw Error(path + " line " + std::to_string(header[key].second) + ": key '" + key +
                  "': '" + get(key) + "' is not a number");
    }
    return v;
  };
  if (get("format") != kFormat) {
    throw Error(path + ": key 'format': '" + get("format") + "', expected '" + kFormat + "'");
  }
  if (!in_pairs) throw Error(path + ": missing key 'pairs' (the line before the pairs)");
  if (get("index") != "qlearning") {
    throw Error(path + ": key 'index': '" + get("index") + "', expected 'qlearning'");
  }
  OfflineLabels l;
  l.dataset = get("dataset");
  l.dataset_checksum = get("dataset_xxh64");
  l.transitions = get_int("transitions");
  l.segment = get_int("segment");
  if (l.segment <= 0) throw Error(path + ": key 'segment': " + Str(l.segment) + " is not positive");
  l.source = get("source");
  l.teacher = get("teacher");
  l.ties = get("ties");
  CheckTies(l.ties, path + ": key 'ties': ");
  const std::string& seed_text = get("seed");
  if (seed_text.empty() || seed_text.find_first_not_of("0123456789") != std::string::npos ||
      seed_text.size() > 20) {
    throw Error(path + " line " + std::to_string(header["seed"].second) + ": key 'seed': '" +
                seed_text + "' is not a non-negative integer");
  }
  try {
    l.seed = std::stoull(seed_text);
  } catch (const std::exception&) {
    throw Error(path + " line " + std::to_string(header["seed"].second) + ": key 'seed': '" +
                seed_text + "' is out of range");
  }
  if (header.count("draw")) {
    l.draw = get("draw");
    if (l.draw != "trajectory") {
      throw Error(path + " line " + std::to_string(header["draw"].second) + ": key 'draw': '" +
                  l.draw + "' (trajectory; files drawn by start omit it)");
    }
  }
  if (!header.count("sampling") && (header.count("rounds") || header.count("multiplier"))) {
    throw Error(path + ": keys 'rounds' and 'multiplier' belong to 'sampling: disagreement', "
                "which is missing");
  }
  if (header.count("sampling")) {
    l.sampling = get("sampling");
    if (l.sampling != "disagreement") {
      throw Error(path + " line " + std::to_string(header["sampling"].second) +
                  ": key 'sampling': '" + l.sampling + "' (disagreement; uniform files omit it)");
    }
    l.rounds = get_int("rounds");
    l.multiplier = get_int("multiplier");
  }
  if (header.count("equal_share_target")) l.equal_share_target = get_double("equal_share_target");
  l.margin = get_double("margin");
  l.thres_skip = get_double("thres_skip");
  l.thres_equal = get_double("thres_equal");
  l.stats.asked = get_int("asked");
  l.stats.skipped = get_int("skipped");
  for (size_t i = 0; i < pair_lines.size(); ++i) {
    l.pairs.push_back(ParsePairLines({pair_lines[i]}, pair_numbers[i], path)[0]);
  }
  if (get_int("labels") != static_cast<int64_t>(l.pairs.size())) {
    throw Error(path + ": key 'labels' says " + get("labels") + " pairs, the file holds " +
                Str(static_cast<int64_t>(l.pairs.size())) + " (truncated?)");
  }
  return l;
}

}  // namespace

OfflineLabels ParseLabels(const std::string& path) {
  ContentCheck check;
  OfflineLabels l = ParseLabelsUnverified(path, &check);
  VerifyContent(check, path);
  return l;
}

OfflineLabels ReadLabels(const std::string& path, const D4rlDataset& dataset,
                         const TransitionStore& view) {
  ContentCheck check;
  OfflineLabels l = ParseLabelsUnverified(path, &check);
  const std::string checksum = DatasetChecksum(dataset);
  if (l.dataset_checksum != checksum) {
    throw Error(path + ": key 'dataset_xxh64': the labels were made for dataset '" + l.dataset +
                "' (checksum " + l.dataset_checksum + "), not for this one (checksum " +
                checksum + ")");
  }
  if (l.transitions != view.size) {
    throw Error(path + ": key 'transitions': " + Str(l.transitions) +
                ", the dataset's qlearning view has " + Str(view.size));
  }
  // Line numbers of the pairs, for the errors of the segment checks.
  std::vector<int> numbers;
  {
    std::ifstream in(path);
    std::string line;
    bool in_pairs = false;
    for (int n = 1; std::getline(in, line); ++n) {
      if (line.empty() || line[0] == '#') continue;
      if (in_pairs) numbers.push_back(n);
      if (line.rfind("pairs:", 0) == 0) in_pairs = true;
    }
  }
  CheckPairs(l.pairs, numbers, view, l.segment, path);
  VerifyContent(check, path);
  return l;
}

std::vector<OfflinePair> LastPairs(const OfflineLabels& labels, int64_t n) {
  const int64_t size = static_cast<int64_t>(labels.pairs.size());
  if (n <= 0 || n >= size) return labels.pairs;
  return std::vector<OfflinePair>(labels.pairs.end() - n, labels.pairs.end());
}

}  // namespace seer::data
