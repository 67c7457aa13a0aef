#include "seer/train/state_entropy.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "seer/core/error.h"

namespace seer {

// Buffers reused from call to call: one distance block and its top-(k+1), and the running
// top-(k+1) of every query (values and stored-row indices). Everything is allocated once per size
// and only grows.
struct KnnDistance::Buffers {
  torch::Tensor block;     // [query_block, stored_block] partial squared distances
  torch::Tensor norms;     // [stored_block] ‖x‖² of the current stored block
  torch::Tensor top_vals;  // [query_block, k+1]
  torch::Tensor top_idx;   // [query_block, k+1] (int64)
  std::vector<float> best_vals;
  std::vector<int64_t> best_idx;
};

namespace {

// A torch view of rows [row0, row0 + rows) of `m`, without copying.
torch::Tensor Rows(const MatrixView& m, int64_t row0, int64_t rows) {
  return torch::from_blob(const_cast<float*>(m.data + row0 * m.stride()), {rows, m.cols},
                          {m.stride(), 1}, torch::kFloat32);
}

// Offers (value, index) to the unsorted top list of size `n`: replaces its largest entry when the
// value is smaller.
inline void Offer(float* vals, int64_t* idx, int n, float v, int64_t j) {
  int worst = 0;
  for (int t = 1; t < n; ++t) {
    if (vals[t] > vals[worst]) worst = t;
  }
  if (v < vals[worst]) vals[worst] = v, idx[worst] = j;
}

}  // namespace

KnnDistance::KnnDistance(KnnOptions options)
    : options_(options), buffers_(std::make_unique<Buffers>()) {
  SEER_CHECK(options_.k >= 0) << "kNN k must be >= 0, got " << options_.k;
  SEER_CHECK(options_.query_block >= 1 && options_.stored_block >= 1)
      << "kNN block sizes must be >= 1";
}
KnnDistance::~KnnDistance() = default;
KnnDistance::KnnDistance(KnnDistance&&) noexcept = default;
KnnDistance& KnnDistance::operator=(KnnDistance&&) noexcept = default;

void KnnDistance::Compute(const MatrixView& queries, const MatrixView& stored, float* out) {
  const int kk = options_.k + 1;  // the order statistic taken (B-Pref's k + 1)
  const int64_t b = queries.rows, n = stored.rows, d = queries.cols;
  SEER_CHECK(stored.cols == d) << "kNN: queries have " << d << " columns, stored rows "
                               << stored.cols;
  SEER_CHECK(n >= kk) << "kNN: the (k+1)-th nearest neighbour (k = " << options_.k
                      << ") needs at least " << kk << " stored rows, got " << n;
  SEER_CHECK(queries.stride() >= d && stored.stride() >= d) << "kNN: row stride below columns";
  if (b == 0) return;
  c10::InferenceMode guard;

  // Buffers sized for this call's blocks (allocated on first use only).
  Buffers& buf = *buffers_;
  const int64_t qb = std::min(options_.query_block, b), sb = std::min(options_.stored_block, n);
  if (!buf.block.defined() || buf.block.size(0) < qb || buf.block.size(1) < sb) {
    const int64_t rows = buf.block.defined() ? std::max(qb, buf.block.size(0)) : qb;
    const int64_t cols = buf.block.defined() ? std::max(sb, buf.block.size(1)) : sb;
    buf.block = torch::empty({rows, cols});
    buf.norms = torch::empty({cols});
  }
  if (!buf.top_vals.defined() || buf.top_vals.size(0) < qb || buf.top_vals.size(1) != kk) {
    const int64_t rows = buf.top_vals.defined() && buf.top_vals.size(1) == kk
                             ? std::max(qb, buf.top_vals.size(0))
                             : qb;
    buf.top_vals = torch::empty({rows, kk});
    buf.top_idx = torch::empty({rows, kk}, torch::kInt64);
  }
  buf.best_vals.assign(b * kk, std::numeric_limits<float>::infinity());
  buf.best_idx.assign(b * kk, -1);

  // Stored blocks outside, query blocks inside: each block's norms are computed once. For ranking
  // the stored rows of one query, ‖q‖² is a constant, so the block holds ‖x‖² − 2 q·x only.
  for (int64_t j0 = 0; j0 < n; j0 += sb) {
    const int64_t m = std::min(sb, n - j0);
    const torch::Tensor x = Rows(stored, j0, m);
    torch::Tensor norms = buf.norms.narrow(0, 0, m);
    float* nx = norms.data_ptr<float>();
    for (int64_t j = 0; j < m; ++j) {
      const float* row = stored.data + (j0 + j) * stored.stride();
      float s = 0;
      for (int64_t c = 0; c < d; ++c) s += row[c] * row[c];
      nx[j] = s;
    }
    for (int64_t i0 = 0; i0 < b; i0 += qb) {
      const int64_t r = std::min(qb, b - i0);
      torch::Tensor block = buf.block.narrow(0, 0, r).narrow(1, 0, m);
      torch::addmm_out(block, norms, Rows(queries, i0, r), x.t(), /*beta=*/1, /*alpha=*/-2);
      float* best_v = buf.best_vals.data() + i0 * kk;
      int64_t* best_i = buf.best_idx.data() + i0 * kk;
      if (m >= kk) {
        // The block's k+1 smallest per query, merged into the running top-(k+1).
        torch::Tensor tv = buf.top_vals.narrow(0, 0, r), ti = buf.top_idx.narrow(0, 0, r);
        torch::topk_out(tv, ti, block, kk, /*dim=*/1, /*largest=*/false, /*sorted=*/false);
        const float* v = tv.data_ptr<float>();
        const int64_t* ix = ti.data_ptr<int64_t>();
        for (int64_t i = 0; i < r; ++i) {
          for (int t = 0; t < kk; ++t) {
            Offer(best_v + i * kk, best_i + i * kk, kk, v[i * kk + t], j0 + ix[i * kk + t]);
          }
        }
      } else {
        // A last block narrower than k+1: offer every entry.
        const float* v = block.data_ptr<float>();
        const int64_t ld = block.stride(0);
        for (int64_t i = 0; i < r; ++i) {
          for (int64_t j = 0; j < m; ++j) {
            Offer(best_v + i * kk, best_i + i * kk, kk, v[i * ld + j], j0 + j);
          }
        }
      }
    }
  }

  // The winners' exact distances (double, from the rows): the largest is the (k+1)-th smallest.
  const int64_t lq = queries.stride(), lx = stored.stride();
  for (int64_t i = 0; i < b; ++i) {
    const float* q = queries.data + i * lq;
    double worst = 0;
    for (int t = 0; t < kk; ++t) {
      const float* x = stored.data + buf.best_idx[i * kk + t] * lx;
      double s = 0;
      for (int64_t c = 0; c < d; ++c) {
        const double diff = static_cast<double>(q[c]) - x[c];
        s += diff * diff;
      }
      worst = std::max(worst, s);
    }
    out[i] = static_cast<float>(std::sqrt(worst));
  }
}

void RunningMeanStd::Update(const float* values, int64_t n) {
  if (n <= 0) return;
  // The batch's own moments, two-pass in double.
  double mean = 0;
  for (int64_t i = 0; i < n; ++i) mean += values[i];
  mean /= static_cast<double>(n);
  double var = 0;
  for (int64_t i = 0; i < n; ++i) var += (values[i] - mean) * (values[i] - mean);
  var /= static_cast<double>(n);
  UpdateFromMoments(mean, var, static_cast<double>(n));
}

void RunningMeanStd::UpdateFromMoments(double batch_mean, double batch_var, double batch_count) {
  SEER_CHECK(batch_count >= 0 && batch_var >= 0) << "RunningMeanStd: bad batch moments";
  if (batch_count == 0) return;
  const double total = s_.count + batch_count;
  const double delta = batch_mean - s_.mean;
  const double m2 =
      s_.var * s_.count + batch_var * batch_count + delta * delta * s_.count * batch_count / total;
  s_.mean += delta * batch_count / total;
  s_.var = m2 / total;
  s_.count = total;
}

double RunningMeanStd::std() const { return std::sqrt(s_.var); }

void RunningMeanStd::set_state(const State& s) {
  SEER_CHECK(s.count >= 0 && s.var >= 0 && std::isfinite(s.mean))
      << "RunningMeanStd: invalid state (count " << s.count << ", var " << s.var << ")";
  s_ = s;
}

StateEntropyReward::StateEntropyReward(KnnOptions options) : knn_(options) {}

void StateEntropyReward::Compute(const MatrixView& queries, const MatrixView& stored, float* out) {
  knn_.Compute(queries, stored, out);
  // B-Pref's order: update the stats with this batch, then divide by the updated std.
  stats_.Update(out, queries.rows);
  const double scale = 1.0 / (stats_.std() + kStdEpsilon);
  for (int64_t i = 0; i < queries.rows; ++i) out[i] = static_cast<float>(out[i] * scale);
}

}  // namespace seer
