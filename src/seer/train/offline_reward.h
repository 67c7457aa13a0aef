// The learned reward of the offline `mr` method (and the backbone of learned-reward offline
// methods): the preference core's Markovian reward ensemble (pref/reward_model.h: members of
// 3 × 256 LeakyReLU → tanh, B-Pref's training) trained once on an offline label file's pairs, a
// seeded share of the pairs held out to measure preference accuracy, and every transition of
// the qlearning view relabelled with the ensemble-mean r̂.
//
// Segments are windows of H transitions of the view (data/labels.h); a segment's observations
// and actions are the view's rows, its true rewards the view's rewards (kept for the report's
// correlation, never seen by the model). Equal labels are (0.5, 0.5) targets (pref's loss).
// Torch stays behind this header. docs/algorithms/offline.md, "MR", has the details.
//
// The methods pt and lstm use a sequence model instead (pref/sequence_reward.h, docs/algorithms/
// pt.md): the same pairs, held-out share and streams; the held-out pairs are also its
// early-stopping set; the timestep of a transition is its index in its trajectory of the view
// (offline_data.h's rule); every transition is relabelled by PT's windowed inference.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "seer/data/d4rl.h"
#include "seer/data/labels.h"
#include "seer/pref/reward_model.h"
#include "seer/pref/sequence_reward.h"

namespace seer {

struct OfflineRewardConfig {
  int members = 3;              // ensemble size (B-Pref, seer's online default: 3)
  int64_t hidden = 256;         // hidden width (B-Pref: 256)
  int depth = 3;                // hidden layers (B-Pref: 3)
  double lr = 3e-4;             // Adam (B-Pref, PT's MR: 3e-4)
  int64_t batch = 128;          // pairs per minibatch (B-Pref: 128)
  int epochs = 200;             // passes at most (B-Pref's reward_update: 200)
  double stop_accuracy = 0.97;  // early stop on the mean training accuracy (B-Pref)
  double label_smoothing = 0;   // λ (MR, PEBBLE: 0; SEER: 0.05)
  double heldout = 0.1;         // share of the pairs held out for the accuracy (seeded)
  int64_t queries = 0;          // labels used: the file's last `queries` (PT's rule); 0: all
};

// What training found (reward_model.csv, log.txt, the checkpoint).
struct OfflineRewardReport {
  int64_t pairs = 0;  // labelled pairs used
  int64_t train_pairs = 0;
  int64_t heldout_pairs = 0;
  int64_t heldout_decisive = 0;  // held-out pairs not labelled equal (the accuracy's count)
  int64_t equal_labels = 0;      // of all pairs used
  int epochs = 0;
  double loss = 0;                     // mean loss of the last epoch (per member)
  double train_accuracy = 0;           // members' mean training accuracy of the last epoch
  double train_accuracy_mean = 0;      // the ensemble mean's accuracy on the training pairs
  double heldout_accuracy = NAN;       // the ensemble mean's accuracy on the held-out pairs
  double correlation = NAN;            // Pearson of r̂ with the true reward over the view
  double rhat_mean = 0, rhat_std = 0;  // of r̂ over the view (before normalisation)
  int best_epoch = 0;                  // the epoch whose parameters were kept (PT, LSTM: the best
                                       // held-out loss; the ensemble keeps its last)
  double heldout_loss = NAN;  // PT, LSTM: the kept parameters' held-out loss (NaN: ensemble)
  double seconds = 0;         // not saved: wall time differs between runs

  std::vector<uint8_t> Serialize() const;
  static OfflineRewardReport Deserialize(std::span<const uint8_t> data, const std::string& what);
  // reward_model.csv: a header and one row (no wall time, so that reruns are byte-identical).
  std::string Csv() const;
  std::string Line() const;  // one log line
};

// Pearson's correlation of two equally long series (accumulated in double); NaN when either is
// constant or they are shorter than 2.
double PearsonCorrelation(std::span<const float> a, std::span<const float> b);

// Which of n labelled pairs are held out (1) from training: the first round(share · n), at most
// n − 1, of a permutation drawn from the stream "reward-split" of `seed`. Every label-using
// method of a run (mr, pt, lstm, seer, ipl) holds out the same pairs, so that they train on the
// same labels.
std::vector<uint8_t> HeldOutPairs(int64_t n, double share, uint64_t seed);

class OfflineRewardModel {
 public:
  // Builds the segments of `pairs` (windows of H transitions of `view`, already checked by
  // data::ReadLabels), holds out round(heldout · n) of them (at most n − 1) by a permutation
  // from the stream "reward-split" of `seed`, and initialises the ensemble from "reward-init".
  // `layout` is the task's (float32 vector observations). Throws seer::Error for no pairs.
  // `sequence` (may be null: the MLP ensemble) selects a sequence model of that configuration;
  // config.heldout and config.queries still apply.
  OfflineRewardModel(const data::TransitionStore& view, const std::vector<data::OfflinePair>& pairs,
                     int64_t H, const StepLayout& layout, const OfflineRewardConfig& config,
                     uint64_t seed, const SequenceRewardConfig* sequence = nullptr);
  ~OfflineRewardModel();

  // B-Pref's training on the training pairs (permutations from "reward-train" of the seed), then
  // the accuracies and, over the view's transitions, r̂'s correlation with the true reward; the
  // ensemble-mean r̂ of every transition goes to `rhat` (Predict's values).
  OfflineRewardReport Train(const data::TransitionStore& view, std::vector<float>* rhat);
  // The training and the accuracies alone (Train without the pass over the view: the report's
  // correlation and r̂ statistics stay unset). Disagreement sampling needs only the model.
  OfflineRewardReport Fit();
  // Ensemble-mean r̂ of every transition of the view (a sequence model: windowed r̂).
  std::vector<float> Predict(const data::TransitionStore& view) const;
  // The ensemble's disagreement on segment pairs of the view (windows of H): the std across
  // members of P(σ1 ≻ σ2), B-Pref's disagreement score (pref/query.h). The MLP ensemble only.
  std::vector<double> Disagreement(const data::TransitionStore& view,
                                   const std::vector<data::OfflinePair>& pairs) const;

  bool is_sequence() const { return sequence_ != nullptr; }
  const RewardEnsemble& ensemble() const { return *ensemble_; }  // mr, seer only
  std::vector<uint8_t> Save() const;
  void Load(std::span<const uint8_t> data);

 private:
  StepLayout layout_;
  OfflineRewardConfig config_;
  uint64_t seed_;
  int64_t H_;
  std::unique_ptr<RewardEnsemble> ensemble_;       // mr, seer
  std::unique_ptr<SequenceRewardModel> sequence_;  // pt, lstm
  SequencePairs seq_train_, seq_heldout_;
  std::unique_ptr<PreferenceDataset> train_;
  std::vector<SegmentPair> train_pairs_, heldout_pairs_;
  std::vector<Label> train_labels_, heldout_labels_;
  int64_t equal_labels_ = 0;
};

// The trajectories of the view (offline_data.h's rule) as [begin, end) transition ranges.
std::vector<std::pair<int64_t, int64_t>> ViewTrajectories(const data::TransitionStore& view);

// Replaces the reward of every transition of `view` by `rewards` (one per transition).
void SetViewRewards(data::TransitionStore& view, std::span<const float> rewards);

}  // namespace seer
