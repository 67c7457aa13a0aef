// Tests for train/state_entropy: kNN distances against a brute-force reference, the running
// statistics against two-pass moments, and the normalised reward on a hand-made example.
#include "seer/train/state_entropy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "seer/core/error.h"
#include "seer/core/rng.h"

namespace seer {
namespace {

// Reference: every distance in double, fully sorted, the (k+1)-th smallest (1-based).
std::vector<double> BruteForce(const std::vector<float>& q, int64_t b, const std::vector<float>& x,
                               int64_t n, int64_t d, int k) {
  std::vector<double> out(b), dist(n);
  for (int64_t i = 0; i < b; ++i) {
    for (int64_t j = 0; j < n; ++j) {
      double s = 0;
      for (int64_t c = 0; c < d; ++c) {
        const double diff = static_cast<double>(q[i * d + c]) - x[j * d + c];
        s += diff * diff;
      }
      dist[j] = std::sqrt(s);
    }
    std::sort(dist.begin(), dist.end());
    out[i] = dist[k];
  }
  return out;
}

std::vector<float> RandomRows(int64_t rows, int64_t d, Rng& rng, double offset = 0) {
  std::vector<float> v(rows * d);
  for (auto& x : v) x = static_cast<float>(offset + rng.Normal());
  return v;
}

struct Case {
  int64_t b, n, d;
  int k;
  KnnOptions blocks;  // small blocks exercise the block merge and a last block narrower than k+1
};

class KnnVsBruteForce : public testing::TestWithParam<Case> {};

TEST_P(KnnVsBruteForce, MatchesReference) {
  const Case c = GetParam();
  Rng rng(c.b * 1000 + c.n + c.d);
  std::vector<float> x = RandomRows(c.n, c.d, rng, 0.5);
  // Duplicates: a few stored rows copied onto others.
  for (int64_t j = 1; j < c.n; j += 7) {
    std::copy_n(x.begin() + (j - 1) * c.d, c.d, x.begin() + j * c.d);
  }
  // Queries: half are stored rows (so they find themselves), half are fresh points.
  std::vector<float> q = RandomRows(c.b, c.d, rng, 0.5);
  for (int64_t i = 0; i < c.b; i += 2) {
    const int64_t j = static_cast<int64_t>(rng.Below(c.n));
    std::copy_n(x.begin() + j * c.d, c.d, q.begin() + i * c.d);
  }
  KnnOptions o = c.blocks;
  o.k = c.k;
  KnnDistance knn(o);
  std::vector<float> out(c.b);
  const MatrixView qv{q.data(), c.b, c.d}, xv{x.data(), c.n, c.d};
  const auto ref = BruteForce(q, c.b, x, c.n, c.d, c.k);
  // Twice: the second call reuses the buffers and must give the same answer.
  for (int rep = 0; rep < 2; ++rep) {
    knn.Compute(qv, xv, out.data());
    for (int64_t i = 0; i < c.b; ++i) {
      ASSERT_NEAR(out[i], ref[i], 1e-5 * (1 + ref[i])) << "query " << i << " rep " << rep;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, KnnVsBruteForce,
    testing::Values(Case{1, 6, 1, 5, {}}, Case{7, 50, 3, 5, {}}, Case{64, 500, 17, 5, {}},
                    Case{100, 1000, 24, 5, {.query_block = 32, .stored_block = 128}},
                    Case{33, 131, 5, 5, {.query_block = 8, .stored_block = 16}},  // last block: 3
                    Case{20, 40, 4, 0, {.query_block = 7, .stored_block = 9}},
                    Case{50, 300, 6, 10, {.query_block = 16, .stored_block = 64}},
                    Case{300, 3000, 17, 1, {}}));

TEST(KnnDistance, QueryInStoredSetCountsItself) {
  // Points on a line at 0, 1, 2, ..., 9. For the query 0 (stored), k = 2: distances sorted
  // 0 (itself), 1, 2, ... → the 3rd smallest is 2, the distance to its 2nd nearest other point.
  std::vector<float> x(10);
  for (int j = 0; j < 10; ++j) x[j] = static_cast<float>(j);
  const std::vector<float> q = {0.0f, 0.5f};
  KnnDistance knn({.k = 2});
  std::vector<float> out(2);
  knn.Compute({q.data(), 2, 1}, {x.data(), 10, 1}, out.data());
  EXPECT_FLOAT_EQ(out[0], 2.0f);
  // 0.5 is not stored: distances 0.5, 0.5, 1.5, ... → the 3rd smallest is 1.5.
  EXPECT_FLOAT_EQ(out[1], 1.5f);
}

TEST(KnnDistance, DuplicatesCountSeparately) {
  // A point stored k+1 = 3 times has its (k+1)-th smallest distance 0; exactly, not ≈1e-3.
  std::vector<float> x = {100, 200, 100, 200, 100, 200, 101, 200, 0, 0};
  KnnDistance knn({.k = 2});
  float out = -1;
  knn.Compute({x.data(), 1, 2}, {x.data(), 5, 2}, &out);
  EXPECT_EQ(out, 0.0f);
}

TEST(KnnDistance, StridedViewOfALargerBuffer) {
  // Stored rows are the first 3 columns of a [capacity, 5] buffer holding 40 of 64 rows.
  Rng rng(5);
  const int64_t cap = 64, width = 5, n = 40, d = 3, b = 9;
  std::vector<float> buffer = RandomRows(cap, width, rng);
  std::vector<float> packed(n * d);
  for (int64_t j = 0; j < n; ++j) std::copy_n(&buffer[j * width], d, &packed[j * d]);
  const std::vector<float> q = RandomRows(b, d, rng);
  KnnDistance knn({.k = 5, .query_block = 4, .stored_block = 16});
  std::vector<float> out(b);
  knn.Compute({q.data(), b, d}, {buffer.data(), n, d, width}, out.data());
  const auto ref = BruteForce(q, b, packed, n, d, 5);
  for (int64_t i = 0; i < b; ++i) EXPECT_NEAR(out[i], ref[i], 1e-5 * (1 + ref[i]));
}

TEST(KnnDistance, RejectsTooFewStoredRows) {
  std::vector<float> x(5 * 2);
  float out;
  KnnDistance knn({.k = 5});
  EXPECT_THROW(knn.Compute({x.data(), 1, 2}, {x.data(), 5, 2}, &out), Error);
  EXPECT_THROW(knn.Compute({x.data(), 1, 2}, {x.data(), 2, 5}, &out), Error);
}

TEST(RunningMeanStd, EqualsTwoPassMomentsOfConcatenatedBatches) {
  Rng rng(11);
  RunningMeanStd stats;
  std::vector<double> all;
  for (int64_t size : {1, 7, 100, 3, 1000, 2}) {
    std::vector<float> batch(size);
    for (auto& v : batch) v = static_cast<float>(3.0 + 2.0 * rng.Normal());
    stats.Update(batch.data(), size);
    all.insert(all.end(), batch.begin(), batch.end());
    double mean = 0, var = 0;
    for (double v : all) mean += v;
    mean /= all.size();
    for (double v : all) var += (v - mean) * (v - mean);
    var /= all.size();
    EXPECT_EQ(stats.count(), static_cast<double>(all.size()));
    EXPECT_NEAR(stats.mean(), mean, 1e-12 * (1 + std::abs(mean)));
    EXPECT_NEAR(stats.var(), var, 1e-10 * var);
    EXPECT_NEAR(stats.std(), std::sqrt(var), 1e-10);
  }
}

TEST(RunningMeanStd, StateRoundTrips) {
  RunningMeanStd a;
  const std::vector<float> v = {1, 2, 4};
  a.Update(v.data(), 3);
  RunningMeanStd b;
  b.set_state(a.state());
  const std::vector<float> w = {8, 16};
  a.Update(w.data(), 2);
  b.Update(w.data(), 2);
  EXPECT_EQ(a.mean(), b.mean());
  EXPECT_EQ(a.var(), b.var());
  EXPECT_EQ(a.count(), 5);
  EXPECT_THROW(b.set_state({.mean = 0, .var = -1, .count = 1}), Error);
}

TEST(StateEntropyReward, NormalisesByRunningStdIncludingTheBatch) {
  // Stored: 0, 1, 3, 6 on a line; k = 1 → the 2nd smallest distance.
  //   query 0 (stored): distances 0, 1, 3, 6 → 1
  //   query 6 (stored): 0, 3, 5, 6           → 3
  // Batch {1, 3}: mean 2, population variance 1, std 1 → rewards 1/(1+1e-8), 3/(1+1e-8).
  const std::vector<float> x = {0, 1, 3, 6};
  StateEntropyReward reward({.k = 1});
  std::vector<float> q = {0, 6}, out(2);
  reward.Compute({q.data(), 2, 1}, {x.data(), 4, 1}, out.data());
  EXPECT_FLOAT_EQ(out[0], 1.0f);
  EXPECT_FLOAT_EQ(out[1], 3.0f);
  EXPECT_DOUBLE_EQ(reward.stats().mean(), 2.0);
  EXPECT_DOUBLE_EQ(reward.stats().var(), 1.0);
  // Second batch: query 3 → distances 0, 2, 3, 3 → 2. The stats now cover {1, 3, 2}:
  // mean 2, variance 2/3, so r = 2 / sqrt(2/3).
  q = {3};
  reward.Compute({q.data(), 1, 1}, {x.data(), 4, 1}, out.data());
  EXPECT_NEAR(out[0], 2.0 / std::sqrt(2.0 / 3.0), 1e-6);
  EXPECT_DOUBLE_EQ(reward.stats().count(), 3.0);
}

}  // namespace
}  // namespace seer
