// Non-Markovian preference reward models: the Preference Transformer (PT; Kim et al., "Preference
// Transformer: Modeling Human Preferences using Transformers for RL", ICLR 2023) and PT's LSTM
// baseline. Torch stays behind this header. docs/algorithms/pt.md has the numbered details and
// every deviation from PT's paper and reference code.
//
// PT (paper §4, Fig. 2). A segment σ = (s_1, a_1, …, s_H, a_H) becomes 2H tokens, per step the
// action token then the state token, each a linear embedding plus a learned embedding of the
// step's timestep (PT's rule: its 1-based place in the segment or window); a causal GPT-2
// transformer maps them to outputs, and step t's output x_t is its state token's. The
// preference-attention layer (paper §4) projects x_t to a query q_t, a key k_t and a scalar
// value r̂_t (the non-Markovian reward), and with weights over the segment's real steps
//     α_{i,t} = softmax_t(⟨q_i, k_t⟩)            z_i = Σ_t α_{i,t} r̂_t
// the segment score is S(σ) = (1/H) Σ_i z_i = Σ_t w_t r̂_t, w_t = (1/H) Σ_i α_{i,t} (weights that
// sum to 1), and P[σ1 ≻ σ0] = exp S(σ1) / (exp S(σ0) + exp S(σ1)) (the paper's weighted-sum
// preference predictor; the equations are written out here because the paper is not in
// shared/reference and its equation numbers could not be checked). As in PT's code, this
// attention is not causal (only padding is masked), its scores are divided by the square root of
// the value's width, 1 (PT's attention op scales by √(value width), not √D), and the reward a
// step is relabelled with is its value r̂_t.
// `weighted_sum = false` (PT's README run, use_weighted_sum False) drops the preference
// attention: an MLP head (E → E/2 → ReLU → 1) gives y_t from x_t and S(σ) = (1/H) Σ_t y_t (PT's
// train_type "mean").
//
// LSTM (PT's non-Markovian baseline, its LSTMRewardModel): per step an MLP encoder e_t of
// [s_t, a_t] (E, E/2, E/2, ReLU), an LSTM of E/2 over e_t, and an MLP head y_t of [e_t, h_t]
// (E/2, E/4, E/4, ReLU, then 1); S(σ) = Σ_t y_t.
//
// Steps carry a mask (1 real, 0 padding). Padding is only before a segment's first real step (the
// windows of relabelling at a trajectory's start); a padded step never influences a real step's
// output (attention masks, and an LSTM state held at zero through the padding).
//
// Training (both models): AdamW on PT's warm-up-cosine schedule (the LSTM's preset: Adam at a
// constant rate, PT's NMR), the soft cross-entropy on the two scores (equal labels → (0.5, 0.5)),
// minibatches of a seeded permutation per epoch, and an epoch cap. `keep` says which parameters
// are kept: "best_loss", those of the epoch with the best validation loss (the soft cross-entropy
// over the held-out pairs, equal ones included: PT's criterion, eval_trans_loss, where "better"
// is lower by more than min_delta), training stopping after `patience` epochs without one; or
// "last", every epoch run and the last one's parameters kept (what PT's run does in effect: its
// evaluation pairs are among its training pairs and early_stop is off, so its best evaluation
// loss comes late). Initialisation is Flax's defaults, as PT's modules have them
// (sequence_reward.cc). Every random draw
// (initialisation, permutations, dropout) comes from seer::Rng streams or torch generators seeded
// from them: the same seed gives the same bits.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "seer/core/rng.h"
#include "seer/pref/label.h"

namespace at {
class Tensor;
}  // namespace at

namespace seer {

enum class SequenceNet { kTransformer, kLstm };

SequenceNet ParseSequenceNet(const std::string& name);  // pt | lstm
const char* SequenceNetName(SequenceNet n);

struct SequenceRewardConfig {
  SequenceNet net = SequenceNet::kTransformer;  // pt (Preference Transformer) | lstm
  // ---- PT (algorithms.md §b.6: PT's README run and config defaults) ----
  int64_t embd = 256;            // token embedding width E (PT README: embd_dim 256)
  int layers = 1;                // transformer blocks (PT README: n_layer 1)
  int heads = 4;                 // attention heads per block (PT README: n_head 4)
  double dropout = 0.1;          // embedding, attention and residual dropout (PT: 0.1 each)
  int64_t n_positions = 1024;    // timestep-embedding table size; larger timesteps are clamped
                                 // (PT's table: max_episode_steps + 1 = 1001; it only ever
                                 // holds 1..segment length)
  int64_t pref_attn_embd = 256;  // D, query/key width of the preference attention (PT: 256)
  bool weighted_sum = false;     // true: S = preference-attention weighted sum (paper §4);
                                 // false: S = mean of the head's y_t (PT README: use_weighted_sum
                                 // False, train_type "mean")
  // The LSTM uses embd as PT's NMR uses embd_dim (E: encoder E, E/2, E/2; LSTM E/2; head E/2,
  // E/4, E/4; E a multiple of 4) and dropout after every hidden layer (PT: embd_pdrop 0.1).
  // ---- Training ----
  double lr = 1e-4;            // base learning rate (PT: trans_lr 1e-4)
  double peak_factor = 10;     // warm-up peak = peak_factor · lr (PT: 10 · 1e-4 = 1e-3)
  double warmup = 0.1;         // share of the planned steps spent warming up (PT: 10 %)
  double weight_decay = 1e-4;  // AdamW's decoupled decay (optax.adamw's default 1e-4, assumed)
  int64_t batch = 256;         // pairs per minibatch (PT README: batch 256)
  int max_epochs = 100;        // epoch cap; the schedule spans max_epochs epochs (PT: n_epochs)
  int patience = 10;           // stop after this many epochs without a better validation loss
                               // (PT: early_stop off by default; its best_model.pkl is the
                               // epoch of the best eval loss, which seer keeps too)
  double min_delta = 1e-3;     // a better validation loss is lower by more than this (PT's
                               // EarlyStopping min_delta 1e-3)
  std::string keep = "best_loss";  // best_loss: the best validation loss's epoch (patience and
                                   // min_delta apply); last: every epoch, the last one kept
  // ---- Inference ----
  int64_t seq_len = 25;  // relabelling window (PT's IQL relabel: seq_len 25, "last")
};

// N sequences of L steps, row-major: obs [N, L, obs_dim], act [N, L, act_dim], timestep [N, L]
// (PT's rule, which Window and the offline reward model follow: a step's 1-based place among
// its sequence's real steps, 0 for padding), mask [N, L] (1 real step, 0 padding — only before
// the first real step).
struct SequenceBatch {
  int64_t n = 0, length = 0, obs_dim = 0, act_dim = 0;
  std::vector<float> obs, act, mask;
  std::vector<int64_t> timestep;

  SequenceBatch() = default;
  SequenceBatch(int64_t n, int64_t length, int64_t obs_dim, int64_t act_dim);
  float* obs_row(int64_t i, int64_t t) { return obs.data() + (i * length + t) * obs_dim; }
  float* act_row(int64_t i, int64_t t) { return act.data() + (i * length + t) * act_dim; }
};

// Labelled pairs: sequence 2i is σ1 of pair i, sequence 2i + 1 its σ2 (all of one length).
struct SequencePairs {
  SequenceBatch segments;     // n = 2 · labels.size()
  std::vector<Label> labels;  // kFirst, kSecond or kEqual
  int64_t size() const { return static_cast<int64_t>(labels.size()); }
};

// What a forward pass (evaluation mode: no dropout) gives for each sequence.
struct SequenceOutputs {
  int64_t n = 0, length = 0;
  std::vector<float> step;    // [n, L] per-step rewards: r̂_t (weighted sum), y_t otherwise
  std::vector<float> score;   // [n] segment scores S(σ)
  std::vector<float> weight;  // [n, L] w_t: the weights of the score's sum over steps (PT)
  // PT only: the last block's token attention [n, heads, 2L, 2L] (query row, key column) and,
  // with weighted_sum, the preference attention α [n, L, L]; empty otherwise.
  std::vector<float> attention, pref_attention;
  int64_t heads = 0;
};

struct SequenceTrainStats {
  int epochs = 0;                    // epochs run
  int best_epoch = 0;                // the epoch whose parameters were kept (1-based)
  double validation_loss = NAN;      // of the kept parameters (NaN: no validation pairs)
  std::vector<double> validation_losses;  // after each epoch run (empty: no validation pairs)
  int64_t steps = 0;                 // optimizer steps taken
  double loss = 0;                   // mean training loss of the last epoch
  double train_accuracy = NAN;       // of the kept parameters, equal labels excluded
  double validation_accuracy = NAN;  // of the kept parameters (NaN: no validation pairs)
  double seconds = 0;                // wall time
  double cpu_seconds = 0;            // this process's CPU time
};

// ---- Pure functions (torch), testable on hand-made tensors ------------------------------------

// PT's learning rate at optimizer step k of `total`: linear warm-up from lr to peak_factor · lr
// over round(warmup · total) steps, then a cosine back to lr at step total (optax's
// warmup_cosine_decay_schedule with init = end = lr); lr after total.
double WarmupCosineLr(int64_t k, int64_t total, double lr, double peak_factor, double warmup);

// Allowed attention [B, T, T] (bool) for queries i and keys j: key j real and, if `causal`,
// j ≤ i; a padded query may attend only to itself (so that no row is empty).
at::Tensor AttentionMask(const at::Tensor& valid, bool causal = true);  // valid: [B, T] bool

// Softmax attention weights [B, (h,) T, T] from scores, with exactly zero weight where not allowed
// (allowed broadcast over heads); every row sums to 1.
at::Tensor MaskedSoftmax(const at::Tensor& scores, const at::Tensor& allowed);

// The score weights w_t = (1/n) Σ_{i real} α_{i,t} over the n real queries of each sequence,
// from α [B, T, T] and valid [B, T]: [B, T], summing to 1 per sequence.
at::Tensor StepWeights(const at::Tensor& alpha, const at::Tensor& valid);

// ---- The model --------------------------------------------------------------------------------

class SequenceRewardModel {
 public:
  // Initialises the parameters from `init_rng`; dropout draws from a torch generator seeded from
  // `init_rng` too (re-seeded by Train from its stream).
  SequenceRewardModel(int64_t obs_dim, int64_t act_dim, SequenceRewardConfig config, Rng& init_rng);
  ~SequenceRewardModel();
  SequenceRewardModel(const SequenceRewardModel&) = delete;
  SequenceRewardModel& operator=(const SequenceRewardModel&) = delete;

  const SequenceRewardConfig& config() const { return config_; }
  int64_t obs_dim() const { return obs_dim_; }
  int64_t act_dim() const { return act_dim_; }

  // Evaluation-mode forward pass of every sequence of `batch` (in blocks of rows).
  SequenceOutputs Evaluate(const SequenceBatch& batch) const;

  // Trains on `train` (permutations and dropout from `rng`), keeping the epoch of the best loss
  // on `validation` and stopping after `patience` epochs without a better one (`validation` may
  // be empty: then all max_epochs run and the last parameters are kept).
  SequenceTrainStats Train(const SequencePairs& train, const SequencePairs& validation, Rng& rng);

  // Preference accuracy (S(σ1) > S(σ2) against the labels; equal labels excluded); NaN when no
  // pair counts.
  double Accuracy(const SequencePairs& pairs) const;
  // Mean soft cross-entropy of the pairs (equal labels → (0.5, 0.5)); NaN without pairs.
  double Loss(const SequencePairs& pairs) const;

  // PT's windowed relabelling of one trajectory of T steps (obs [T, obs_dim], act [T, act_dim]):
  // r̂_t = the last step output of the window of seq_len steps ending at t (Window), zero-padded
  // and masked before the trajectory's start. Returns T values. PT's last block runs only at the
  // window's last state token (the one output read): equal to the full pass up to float
  // rounding, about a third of its work at PT's widths.
  std::vector<float> WindowedRewards(const float* obs, const float* act, int64_t T) const;
  // The same values with every window through the whole network (the reference; tests, bench).
  std::vector<float> FullPassRewards(const float* obs, const float* act, int64_t T) const;
  // The window of step t (one sequence of seq_len steps): zero-padded before the trajectory's
  // start, the real steps' timesteps 1, 2, … (PT's relabelling).
  SequenceBatch Window(const float* obs, const float* act, int64_t T, int64_t t) const;

  // Parameters and AdamW state (what the offline trainer checkpoints after training).
  std::vector<uint8_t> Save() const;
  void Load(std::span<const uint8_t> data);

 private:
  struct Impl;
  int64_t obs_dim_, act_dim_;
  SequenceRewardConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seer
