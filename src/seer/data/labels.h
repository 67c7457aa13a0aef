// Offline preference labels: pairs of segments of a D4RL-layout dataset, labelled by B-Pref's
// scripted teachers on the true reward, or imported from Preference Transformer's human-label
// files (environments.md §7.4, algorithms.md §c.9). Torch-free; the format is docs/formats.md's
// "Offline label file".
//
// A segment is a window of H consecutive transitions of the qlearning view (QLearningView):
// transitions [start, start + H), the unit PT's indices use. A window is valid when it lies in
// one trajectory: its raw rows are consecutive (a dropped timeout row makes a gap) and no
// transition but the last one is a terminal (the row after a terminal starts another episode).
//
// Offline there are no "last training episodes" for B-Pref's thresholds, so the margin is the
// dataset's mean reward per transition of the qlearning view times H, which is B-Pref's
// mean-return × H / max_episode_steps when every episode runs to the time limit; thres_skip =
// margin · ε_skip, thres_equal = margin · ε_equal (one session: no ε² quirk).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "seer/data/d4rl.h"
#include "seer/pref/label.h"

namespace seer::data {

inline constexpr int64_t kOfflineSegmentLength = 100;  // PT's D4RL segments

// Empty when transitions [start, start + H) of `view` lie in one trajectory; otherwise why not
// (past the data, or where the window crosses a trajectory end).
std::string CheckSegment(const TransitionStore& view, int64_t start, int64_t H);
// Every valid start, increasing.
std::vector<int64_t> ValidSegmentStarts(const TransitionStore& view, int64_t H);

// The valid starts grouped by trajectory: each trajectory of the view that holds a segment, as
// its first valid start and how many follow it (its length − H + 1), in view order.
struct TrajectoryStarts {
  int64_t first = 0, count = 0;
};
std::vector<TrajectoryStarts> ValidStartsByTrajectory(const TransitionStore& view, int64_t H);

// XXH64 of the dataset's content (sizes, then the float32 observations, actions and rewards,
// then terminals and timeouts) as 16 hex digits: the same for a float32 and a float64 file of
// the same values and for any compression.
std::string DatasetChecksum(const D4rlDataset& dataset);

struct OfflinePair {
  int64_t start_1 = 0;  // σ1: transitions [start_1, start_1 + H) of the qlearning view
  int64_t start_2 = 0;  // σ2
  Label label = Label::kFirst;  // kFirst, kSecond or kEqual (skipped pairs are not stored)
};

// Counts over the labelled pairs; agreement is with the rational oracle on the true returns
// (exact ties: equal with ties "equal", σ1 with ties "first").
struct OfflineLabelStats {
  int64_t asked = 0;     // pairs drawn (or read)
  int64_t skipped = 0;   // the skip teacher's no-answers (not stored)
  int64_t first = 0, second = 0, equal = 0;
  int64_t oracle_agree = 0;   // labels equal to the oracle's
  int64_t strict = 0;         // labels that are not equal
  int64_t strict_agree = 0;   // of those, equal to the oracle's
  int64_t labelled() const { return first + second + equal; }
  double equal_share() const { return labelled() > 0 ? double(equal) / labelled() : 0.0; }
  double oracle_agreement() const {
    return labelled() > 0 ? double(oracle_agree) / labelled() : 0.0;
  }
  double strict_agreement() const { return strict > 0 ? double(strict_agree) / strict : 0.0; }
};

struct OfflineLabels {
  std::string dataset;           // the dataset file as named when the labels were made
  std::string dataset_checksum;  // DatasetChecksum of it
  int64_t transitions = 0;       // size of its qlearning view
  int64_t segment = kOfflineSegmentLength;  // H
  std::string source;            // "teacher" or "pt-human"
  std::string teacher;           // teacher preset, or PT's label file for pt-human
  std::string ties = "equal";    // equal | first: the label of exactly equal returns
  uint64_t seed = 0;             // seed of the pair draws and the teacher (teacher)
  std::string draw = "start";    // how a segment's start is drawn: trajectory | start (a
                                 // file without the key: start, the only rule before it)
  std::string sampling = "uniform";  // uniform | disagreement (the file's keys only when not
  int64_t rounds = 1;                // uniform, so that uniform files read as before)
  int64_t multiplier = 10;
  double equal_share_target = 0;  // > 0: thres_equal was calibrated to this share (the file's
                                  // key only then)
  double margin = 0;             // H × mean reward per transition
  double thres_skip = 0, thres_equal = 0;
  OfflineLabelStats stats;
  std::vector<OfflinePair> pairs;  // in file order
};

struct ScriptedLabelOptions {
  int64_t pairs = 500;                     // pairs drawn
  std::string teacher = "oracle";          // B-Pref preset (TeacherPresetNames)
  std::string ties = "equal";              // equal | first (B-Pref)
  uint64_t seed = 1;
  int64_t segment = kOfflineSegmentLength;
  std::string draw = "trajectory";         // trajectory: a trajectory uniformly among those that
                                           // hold a segment, then a start uniformly in it (PT's
                                           // get_queries_from_multi); start: a start uniformly
                                           // over every valid start (long trajectories weigh by
                                           // their length)
  std::string sampling = "uniform";        // uniform | disagreement (B-Pref's, in rounds)
  int64_t rounds = 1;                      // disagreement: rounds of pairs / rounds queries each
  int64_t multiplier = 10;                 // disagreement: candidates per query (B-Pref: 10)
  double equal_share = 0;                  // > 0: the equal threshold is set so that this share
                                           // of the drawn pairs is labelled equal (uniform
                                           // sampling; 0: the teacher's own threshold)
};

// The equal threshold that labels `share` of pairs with these return gaps |R1 − R2| equal under
// the teacher's strict rule |R1 − R2| < thres: with k = round(share · n) and d sorted, the
// midpoint of d[k − 1] and d[k] (0 for k = 0; past the largest gap for k = n). Ties at the cut
// move the share by the tied count (the file's equal_share says what it became).
double EqualShareThreshold(std::vector<double> gaps, double share);

// The pairs of each round: `pairs` split into `rounds` parts as even as can be, the larger
// parts first (7 in 3: 3, 2, 2).
std::vector<int64_t> RoundSizes(int64_t pairs, int64_t rounds);

// Disagreement's score of candidate pairs given the pairs labelled so far (larger: asked
// first). seer dataset labels builds it on the MLP reward ensemble (torch, train/offline_reward.h):
// trained on `labelled`, it scores each candidate by the std across members of P(σ1 ≻ σ2).
using CandidateScorer = std::function<std::vector<double>(
    const std::vector<OfflinePair>& labelled, const std::vector<OfflinePair>& candidates)>;

// Draws `pairs` pairs of segments and labels them with the scripted teacher on the true reward.
// uniform: each segment's start drawn independently by `draw`. disagreement: in
// `rounds` rounds (RoundSizes); the first is uniform, each later one draws multiplier × its
// size candidates as uniform does, scores them with `scorer` on every label so far, and asks the
// best (ties: the earlier candidate), best first; a round that finds no label yet (all skipped)
// is uniform. The file lists the pairs in the order asked. Deterministic in the seed (and the
// scorer). Throws seer::Error when the dataset has no valid segment or an option is bad.
OfflineLabels MakeScriptedLabels(const D4rlDataset& dataset, const TransitionStore& view,
                                 const std::string& dataset_name,
                                 const ScriptedLabelOptions& options,
                                 const CandidateScorer& scorer = {});

// Reads the text that scripts/pt_labels.py writes from PT's pickles (`# ...` comments, then one
// "start_1 start_2 label" line per pair with PT's 0 / 1 / −1) and checks every pair against the
// dataset; errors name `pt_path` and the line.
OfflineLabels ImportPtLabels(const std::string& pt_path, const D4rlDataset& dataset,
                             const TransitionStore& view, const std::string& dataset_name,
                             int64_t segment = kOfflineSegmentLength,
                             const std::string& ties = "equal");

// Recounts `labels.stats` (keeps asked and skipped) against the oracle on `view`'s rewards.
void RecountStats(const TransitionStore& view, OfflineLabels& labels);

// The file's text and an atomic write of it.
std::string FormatLabels(const OfflineLabels& labels);
void WriteLabels(const std::string& path, const OfflineLabels& labels);

// Reads a label file and checks it against the dataset it is used with: the checksum, the
// transitions, and every pair's segments (in the view, within one trajectory), then the file's
// own content_xxh64 line, when it has one (seer writes it; a file written by hand may leave it
// out). Errors name `path` and the key or line.
OfflineLabels ReadLabels(const std::string& path, const D4rlDataset& dataset,
                         const TransitionStore& view);
// Only the format and content_xxh64 (no dataset checks).
OfflineLabels ParseLabels(const std::string& path);

// The last `n` pairs (all when n ≤ 0 or n ≥ the count), PT's rule for a smaller label budget.
std::vector<OfflinePair> LastPairs(const OfflineLabels& labels, int64_t n);

// PT's integer for a label: 0 first, 1 second, −1 equal.
int PtLabel(Label label);

}  // namespace seer::data
