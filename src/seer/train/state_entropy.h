// PEBBLE's unsupervised pre-training reward: kNN state entropy (torch-free header).
//
// B-Pref rewards the agent, during its unsupervised steps, with a particle estimate of the state
// entropy: r_int(s) = distance from s to its k-th nearest neighbour among all observations in the
// replay buffer (k = 5, Euclidean), divided by a running standard deviation of r_int. Because s
// itself is in the buffer, B-Pref takes the (k+1)-th smallest distance; KnnDistance keeps exactly
// that semantics (see KnnDistance::Compute).
//
// Matrices are float32 row-major with a row stride (`ld`, in floats, >= cols), so a prefix or a
// column range of a preallocated torch tensor can be passed without a copy: for a contiguous
// tensor `t` of shape [capacity, width] holding `n` rows whose first `d` columns are the
// observation, pass MatrixView{t.data_ptr<float>(), n, d, t.stride(0)}.
#pragma once

#include <cstdint>
#include <memory>

namespace seer {

// A read-only float32 matrix: rows × cols, row i starting at data + i * ld.
struct MatrixView {
  const float* data = nullptr;
  int64_t rows = 0;
  int64_t cols = 0;
  int64_t ld = 0;  // row stride in floats; 0 means cols (densely packed)

  int64_t stride() const { return ld == 0 ? cols : ld; }
};

struct KnnOptions {
  int k = 5;                    // B-Pref's topK: neighbours other than the point itself
  int64_t query_block = 256;    // queries per distance block
  int64_t stored_block = 8192;  // stored rows per distance block (larger: fewer topk calls)
};

// Distance from each query row to its k-th nearest neighbour among the stored rows.
//
// Squared distances come from matrix products ‖q‖² − 2 q·x + ‖x‖² (clamped at 0) over blocks of
// query_block × stored_block, each reduced at once to its k+1 smallest entries (torch::topk) and
// merged into a running top-(k+1) per query; the buffers are allocated once and reused, so a call
// allocates nothing large. The winners' distances are then recomputed exactly (in double) from
// the rows themselves, so the cancellation error of the matrix-product form (≈1e-3 for duplicate
// points) does not reach the result.
class KnnDistance {
 public:
  explicit KnnDistance(KnnOptions options = {});
  ~KnnDistance();
  KnnDistance(KnnDistance&&) noexcept;
  KnnDistance& operator=(KnnDistance&&) noexcept;

  // out[i] = the (k+1)-th smallest of the Euclidean distances ‖queries[i] − stored[j]‖ over all
  // j < stored.rows, counted with multiplicity (1-based order statistic). A query that is itself
  // one of the stored rows contributes its own distance 0, so the result is then the distance to
  // its k-th nearest *other* stored row (B-Pref's semantics); duplicates count separately, so a
  // point stored k+1 times gets 0. A query not in the stored set gets the distance to its
  // (k+1)-th nearest stored row. Requires stored.rows >= k + 1 and equal column counts.
  void Compute(const MatrixView& queries, const MatrixView& stored, float* out);

  const KnnOptions& options() const { return options_; }

 private:
  struct Buffers;
  KnnOptions options_;
  std::unique_ptr<Buffers> buffers_;
};

// Running mean and (population) variance of a stream of scalars, updated a batch at a time with
// the parallel combination of Chan, Golub & LeVeque: for the batch's count n_b, mean m_b and
// variance v_b, with δ = m_b − m and N' = N + n_b,
//   m  ← m + δ · n_b / N'
//   v  ← (v·N + v_b·n_b + δ² · N · n_b / N') / N'
// B-Pref's version adds δ + n_b/N' to the mean instead of δ·n_b/N' (a bug); only its std is
// used. B-Pref also starts from a pseudo-count of 1e-4 with variance 1; this one starts empty, so
// its statistics are exactly those of the data seen (count 0: mean 0, var 0).
class RunningMeanStd {
 public:
  struct State {
    double mean = 0;
    double var = 0;  // population variance (divisor N)
    double count = 0;
  };

  void Update(const float* values, int64_t n);
  // Combines a batch given by its own statistics.
  void UpdateFromMoments(double batch_mean, double batch_var, double batch_count);

  double mean() const { return s_.mean; }
  double var() const { return s_.var; }
  double std() const;
  double count() const { return s_.count; }

  // State as plain numbers, for checkpoints.
  const State& state() const { return s_; }
  void set_state(const State& s);

 private:
  State s_;
};

// r_int for a batch of states: KnnDistance, then normalised as B-Pref does — the running
// statistics are first updated with this batch's raw distances, then each distance is divided by
// the updated running std (+ 1e-8, so a batch of identical distances cannot divide by zero; B-Pref
// divides by the bare std, which its variance prior of 1 keeps away from zero).
class StateEntropyReward {
 public:
  static constexpr double kStdEpsilon = 1e-8;

  explicit StateEntropyReward(KnnOptions options = {});

  // out[i] = r_int(queries[i]) against the stored rows; updates the running stats.
  void Compute(const MatrixView& queries, const MatrixView& stored, float* out);

  const RunningMeanStd& stats() const { return stats_; }
  RunningMeanStd& stats() { return stats_; }

 private:
  KnnDistance knn_;
  RunningMeanStd stats_;
};

}  // namespace seer
