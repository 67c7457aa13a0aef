// Query selection (B-Pref's sampling schemes; algorithms.md §c.3).
//
// Candidates are pairs of segments drawn from the episode store (episodes uniformly with
// replacement, a uniform start in each). Uniform keeps `batch` candidates as drawn; disagreement
// draws `multiplier` × batch candidates and keeps the `batch` with the largest standard deviation
// across ensemble members of P(σ1 ≻ σ2); entropy keeps the largest mean binary entropy.
// The scoring functions are pure (member probabilities in, indices out) so they can be tested on
// a rigged ensemble.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "seer/core/rng.h"
#include "seer/replay/episode_store.h"

namespace seer {

enum class QuerySampling { kUniform, kDisagreement, kEntropy };

QuerySampling ParseQuerySampling(const std::string& name);  // uniform | disagreement | entropy
const char* QuerySamplingName(QuerySampling s);

struct QueryConfig {
  QuerySampling sampling = QuerySampling::kDisagreement;
  int64_t batch = 128;           // queries per session (B-Pref reward_batch)
  int64_t multiplier = 10;       // candidates per query for uncertainty sampling (large_batch)
  int64_t segment_length = 50;   // H
};

// Member probabilities P(σ1 ≻ σ2) for each pair, row-major [members × pairs].
struct PairProbabilities {
  int members = 0;
  int64_t pairs = 0;
  std::vector<float> p;
  float at(int m, int64_t i) const { return p[m * pairs + i]; }
};

using PairScorer = std::function<PairProbabilities(const std::vector<SegmentPair>&)>;

// The std across members of P(σ1 ≻ σ2) of each pair (numpy's, ddof 0, as B-Pref).
std::vector<double> PairDisagreement(const PairProbabilities& probs);
// Indices of the k pairs with the largest std across members (ties: lower index first).
std::vector<int64_t> TopDisagreement(const PairProbabilities& probs, int64_t k);
// Indices of the k pairs with the largest mean binary entropy across members.
std::vector<int64_t> TopEntropy(const PairProbabilities& probs, int64_t k);

// Draws n candidate pairs from the store.
std::vector<SegmentPair> DrawCandidates(const EpisodeStore& store, int64_t n, int64_t H, Rng& rng);

// The queries of one session. `scorer` is used only by the uncertainty schemes.
std::vector<SegmentPair> SelectQueries(const EpisodeStore& store, const QueryConfig& config,
                                       Rng& rng, const PairScorer& scorer);

// A scorer that reads each member's r̂ cached in the store's episodes (Episode::r_hat, filled when
// the buffer is relabeled), so selection costs sums instead of network passes.
PairScorer CachedScorer(const EpisodeStore& store, int members);

// P(σ1 ≻ σ2) from two segment sums: softmax over the two logits.
inline double PreferProbability(double sum1, double sum2) {
  return 1.0 / (1.0 + std::exp(sum2 - sum1));
}

}  // namespace seer
