// Tests for pref/query: selection on a rigged ensemble, cached scoring.
#include "seer/pref/query.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace seer {
namespace {

TEST(Query, DisagreementPicksMostDisputedPairs) {
  // Three members, six pairs; pairs 4 and 1 are the most disputed, 2 next, the rest agreed on.
  PairProbabilities p{3, 6, {}};
  const float rows[3][6] = {{0.5f, 0.1f, 0.4f, 0.9f, 0.0f, 0.7f},
                            {0.5f, 0.9f, 0.6f, 0.9f, 1.0f, 0.7f},
                            {0.5f, 0.5f, 0.5f, 0.9f, 0.5f, 0.7f}};
  for (auto& r : rows) p.p.insert(p.p.end(), r, r + 6);
  EXPECT_EQ(TopDisagreement(p, 2), (std::vector<int64_t>{4, 1}));
  EXPECT_EQ(TopDisagreement(p, 3), (std::vector<int64_t>{4, 1, 2}));
  // Entropy prefers pairs near 0.5 for every member: pair 0 first, then 2.
  EXPECT_EQ(TopEntropy(p, 2), (std::vector<int64_t>{0, 2}));
}

TEST(Query, SelectionReturnsBatchAndUsesScorer) {
  EpisodeStore store(StepLayout{.obs_size = 1, .act_size = 1}, 100);
  for (int e = 0; e < 20; ++e) {
    store.BeginEpisode(e, {});
    for (int t = 0; t < 30; ++t) {
      const float o[1] = {float(e)}, a[1] = {0};
      store.AddStep(ObsView{DType::kFloat32, o, nullptr, 1}, Action::Continuous(a), e);
    }
    store.EndEpisode();
  }
  // Cache rigged member predictions: member 0 says r̂ = episode id, member 1 says −id, so pairs
  // of distant episodes are the most disputed.
  for (int e = 0; e < store.size(); ++e) {
    auto& ep = store.mutable_episode(e);
    ep.r_hat.resize(ep.length * 2);
    for (int64_t t = 0; t < ep.length; ++t) {
      ep.r_hat[t * 2] = 0.01f * e;
      ep.r_hat[t * 2 + 1] = -0.01f * e;
    }
  }
  QueryConfig c{QuerySampling::kDisagreement, 8, 10, 10};
  Rng rng(4);
  const auto picked = SelectQueries(store, c, rng, CachedScorer(store, 2));
  ASSERT_EQ(picked.size(), 8u);
  // Compare with the median gap among random candidates.
  Rng rng2(5);
  const auto random = DrawCandidates(store, 80, 10, rng2);
  std::vector<double> gaps;
  for (const auto& p : random) gaps.push_back(std::abs(double(p.first.episode_id) - double(p.second.episode_id)));
  std::sort(gaps.begin(), gaps.end());
  for (const auto& p : picked) {
    EXPECT_GT(std::abs(double(p.first.episode_id) - double(p.second.episode_id)), gaps[40]);
  }
  c.sampling = QuerySampling::kUniform;
  EXPECT_EQ(SelectQueries(store, c, rng, nullptr).size(), 8u);
}

}  // namespace
}  // namespace seer
