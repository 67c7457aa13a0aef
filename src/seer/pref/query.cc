#include "seer/pref/query.h"

#include <algorithm>
#include <numeric>

#include "seer/core/error.h"

namespace seer {

QuerySampling ParseQuerySampling(const std::string& name) {
  if (name == "uniform") return QuerySampling::kUniform;
  if (name == "disagreement") return QuerySampling::kDisagreement;
  if (name == "entropy") return QuerySampling::kEntropy;
  throw Error("unknown query sampling '" + name + "'; choose uniform, disagreement or entropy");
}

const char* QuerySamplingName(QuerySampling s) {
  switch (s) {
    case QuerySampling::kUniform: return "uniform";
    case QuerySampling::kDisagreement: return "disagreement";
    case QuerySampling::kEntropy: return "entropy";
  }
  return "?";
}

namespace {
std::vector<int64_t> TopK(const std::vector<double>& score, int64_t k) {
  std::vector<int64_t> idx(score.size());
  std::iota(idx.begin(), idx.end(), 0);
  k = std::min<int64_t>(k, static_cast<int64_t>(idx.size()));
  std::partial_sort(idx.begin(), idx.begin() + k, idx.end(), [&](int64_t a, int64_t b) {
    return score[a] > score[b] || (score[a] == score[b] && a < b);
  });
  idx.resize(k);
  return idx;
}
}  // namespace

std::vector<double> PairDisagreement(const PairProbabilities& probs) {
  std::vector<double> score(probs.pairs);
  for (int64_t i = 0; i < probs.pairs; ++i) {
    double mean = 0;
    for (int m = 0; m < probs.members; ++m) mean += probs.at(m, i);
    mean /= probs.members;
    double var = 0;
    for (int m = 0; m < probs.members; ++m) var += (probs.at(m, i) - mean) * (probs.at(m, i) - mean);
    score[i] = std::sqrt(var / probs.members);  // numpy's std (ddof 0), as B-Pref
  }
  return score;
}

std::vector<int64_t> TopDisagreement(const PairProbabilities& probs, int64_t k) {
  return TopK(PairDisagreement(probs), k);
}

std::vector<int64_t> TopEntropy(const PairProbabilities& probs, int64_t k) {
  std::vector<double> score(probs.pairs);
  for (int64_t i = 0; i < probs.pairs; ++i) {
    double h = 0;
    for (int m = 0; m < probs.members; ++m) {
      const double p = std::clamp<double>(probs.at(m, i), 1e-12, 1 - 1e-12);
      h += -(p * std::log(p) + (1 - p) * std::log(1 - p));
    }
    score[i] = h / probs.members;
  }
  return TopK(score, k);
}

std::vector<SegmentPair> DrawCandidates(const EpisodeStore& store, int64_t n, int64_t H, Rng& rng) {
  // σ1 and σ2 are drawn independently, as B-Pref's get_queries does.
  std::vector<SegmentPair> pairs(n);
  for (auto& p : pairs) p.first = store.Sample(rng, H);
  for (auto& p : pairs) p.second = store.Sample(rng, H);
  return pairs;
}

std::vector<SegmentPair> SelectQueries(const EpisodeStore& store, const QueryConfig& config,
                                       Rng& rng, const PairScorer& scorer) {
  if (config.sampling == QuerySampling::kUniform) {
    return DrawCandidates(store, config.batch, config.segment_length, rng);
  }
  auto candidates =
      DrawCandidates(store, config.batch * config.multiplier, config.segment_length, rng);
  const PairProbabilities probs = scorer(candidates);
  SEER_CHECK(probs.pairs == static_cast<int64_t>(candidates.size())) << "scorer size mismatch";
  const auto keep = config.sampling == QuerySampling::kDisagreement
                        ? TopDisagreement(probs, config.batch)
                        : TopEntropy(probs, config.batch);
  std::vector<SegmentPair> out;
  out.reserve(keep.size());
  for (int64_t i : keep) out.push_back(std::move(candidates[i]));
  return out;
}

PairScorer CachedScorer(const EpisodeStore& store, int members) {
  return [&store, members](const std::vector<SegmentPair>& pairs) {
    PairProbabilities out{members, static_cast<int64_t>(pairs.size()), {}};
    out.p.resize(members * pairs.size());
    const uint64_t first_id = store.size() > 0 ? store.episode(0).id : 0;
    auto sums = [&](const Segment& s, std::vector<double>& acc) {
      const Episode& e = store.episode(static_cast<int>(s.episode_id - first_id));
      SEER_CHECK(e.id == s.episode_id) << "segment's episode left the store";
      SEER_CHECK(static_cast<int64_t>(e.r_hat.size()) == e.length * members)
          << "episode " << e.id << " has no cached predictions; relabel the store first";
      std::fill(acc.begin(), acc.end(), 0.0);
      const int64_t end = std::min(e.length, s.start + s.length);
      for (int64_t t = s.start; t < end; ++t) {
        for (int m = 0; m < members; ++m) acc[m] += e.r_hat[t * members + m];
      }
    };
    std::vector<double> a(members), b(members);
    for (size_t i = 0; i < pairs.size(); ++i) {
      sums(pairs[i].first, a);
      sums(pairs[i].second, b);
      for (int m = 0; m < members; ++m) out.p[m * pairs.size() + i] = PreferProbability(a[m], b[m]);
    }
    return out;
  };
}

}  // namespace seer
