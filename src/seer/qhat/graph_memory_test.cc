// Tests for qhat/graph_memory: Theorem 1 on random MDPs, counts under eviction, relabeling,
// terminal edges, distinct observations, the episode-end schedule and checkpoints.
#include "seer/qhat/graph_memory.h"

#include <gtest/gtest.h>
#include <xxhash.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <map>
#include <set>
#include <tuple>

#include "seer/core/error.h"

namespace seer {
namespace {

using Bytes = std::vector<uint8_t>;

// Observation of state `id`: its four bytes, then a constant filler.
Bytes Obs(int id, size_t size = 16) {
  Bytes b(size);
  for (size_t i = 0; i < size; ++i) b[i] = i < 4 ? (id >> (8 * i)) & 0xff : 0xa0 + i;
  return b;
}
int IdOf(std::span<const uint8_t> obs) {
  int id = 0;
  for (int i = 0; i < 4; ++i) id |= obs[i] << (8 * i);
  return id;
}

// Q̂(s, a) read through Lookup (nan when s or a is absent).
double QOf(const GraphMemory& g, int s, int a) {
  std::vector<int64_t> actions;
  std::vector<float> q;
  if (!g.Lookup(Obs(s), &actions, &q)) return std::nan("");
  for (size_t i = 0; i < actions.size(); ++i) {
    if (actions[i] == a) return q[i];
  }
  return std::nan("");
}

// A finite MDP: P[s][a] maps s′ to an integer weight (probability weight / total), terminal
// flags per (s, a, s′), rewards per (s, a).
struct Mdp {
  int S = 0, A = 0;
  std::vector<std::vector<std::map<int, int>>> P;
  std::vector<std::vector<std::set<int>>> terminal;
  std::vector<std::vector<double>> r;
};

Mdp RandomMdp(Rng& rng, int S, int A, bool stochastic, bool non_negative) {
  Mdp m;
  m.S = S;
  m.A = A;
  m.P.assign(S, std::vector<std::map<int, int>>(A));
  m.terminal.assign(S, std::vector<std::set<int>>(A));
  m.r.assign(S, std::vector<double>(A));
  for (int s = 0; s < S; ++s) {
    for (int a = 0; a < A; ++a) {
      // Deterministic: one successor; stochastic: weights out of 4 over up to 3 successors.
      int left = stochastic ? 4 : 1;
      while (left > 0) {
        const int w = stochastic ? static_cast<int>(rng.IntInclusive(1, left)) : 1;
        m.P[s][a][static_cast<int>(rng.Below(S))] += w;
        left -= w;
      }
      for (const auto& [s2, w] : m.P[s][a]) {
        if (rng.Bernoulli(0.1)) m.terminal[s][a].insert(s2);
      }
      m.r[s][a] = non_negative ? rng.Uniform() : rng.Uniform(-1, 1);
    }
  }
  return m;
}

// Value iteration over `allowed` (s, a) pairs:
//   Q(s,a) = Σ p (r + γ (1−t) max_{allowed a′} Q(s′,a′)),
// a successor without allowed actions bootstrapping 0. With every pair allowed it is Q*.
std::vector<std::vector<double>> ValueIteration(const Mdp& m,
                                                const std::vector<std::vector<bool>>& allowed,
                                                double gamma) {
  std::vector<std::vector<double>> q(m.S, std::vector<double>(m.A, 0.0));
  for (int it = 0; it < 100000; ++it) {
    std::vector<double> v(m.S, 0.0);
    for (int s = 0; s < m.S; ++s) {
      double best = -INFINITY;
      for (int a = 0; a < m.A; ++a) {
        if (allowed[s][a]) best = std::max(best, q[s][a]);
      }
      v[s] = std::isfinite(best) ? best : 0.0;
    }
    double change = 0;
    for (int s = 0; s < m.S; ++s) {
      for (int a = 0; a < m.A; ++a) {
        int total = 0;
        double boot = 0;
        for (const auto& [s2, w] : m.P[s][a]) {
          total += w;
          if (!m.terminal[s][a].count(s2)) boot += w * v[s2];
        }
        const double nq = m.r[s][a] + gamma * boot / total;
        change = std::max(change, std::abs(nq - q[s][a]));
        q[s][a] = nq;
      }
    }
    if (change < 1e-13) break;
  }
  return q;
}

// Inserts the covered pairs' transitions with counts equal to the MDP's weights, so that
// p̂ = P exactly.
void InsertCovered(GraphMemory& g, const Mdp& m, const std::vector<std::vector<bool>>& covered) {
  for (int s = 0; s < m.S; ++s) {
    for (int a = 0; a < m.A; ++a) {
      if (!covered[s][a]) continue;
      for (const auto& [s2, w] : m.P[s][a]) {
        for (int k = 0; k < w; ++k) {
          g.Insert(Obs(s), a, static_cast<float>(m.r[s][a]), Obs(s2),
                   m.terminal[s][a].count(s2) > 0);
        }
      }
    }
  }
}

GraphMemoryConfig TightConfig(double gamma) {
  GraphMemoryConfig c;
  c.gamma = gamma;
  c.tolerance = 1e-12;
  c.max_sweeps = 100000;
  return c;
}

// ---- (1) Theorem 1 ----
//
// The theorem's in-sample operator bootstraps max over covered actions of s′. The graph's
// 0-bootstrap of an empty ∂A(s′) agrees with it only under one of two assumptions, used below:
//   (a) every state has at least one covered action (so every successor in the graph has
//       ∂A(s′) non-empty), with rewards of either sign; or
//   (b) rewards are non-negative (then Q* ≥ 0, and bootstrapping 0 stays below it).
// Rewards are stored as float in the graph, so the MDP's rewards are rounded to float first.

void RoundRewards(Mdp& m) {
  for (auto& row : m.r) {
    for (double& x : row) x = static_cast<float>(x);
  }
}

void ExpectTheorem(bool stochastic, bool non_negative, bool full_coverage, uint64_t seed) {
  Rng rng(seed);
  const double gamma = 0.9;
  for (int trial = 0; trial < 40; ++trial) {
    const int S = static_cast<int>(rng.IntInclusive(2, 9));
    const int A = static_cast<int>(rng.IntInclusive(1, 4));
    Mdp m = RandomMdp(rng, S, A, stochastic, non_negative);
    RoundRewards(m);
    std::vector<std::vector<bool>> all(S, std::vector<bool>(A, true));
    std::vector<std::vector<bool>> covered = all;
    if (!full_coverage) {
      for (int s = 0; s < S; ++s) {
        for (int a = 0; a < A; ++a) covered[s][a] = rng.Bernoulli(0.5);
        // Assumption (a) when rewards may be negative: one covered action per state.
        if (!non_negative) covered[s][rng.Below(A)] = true;
      }
    }
    GraphMemory g(TightConfig(gamma));
    InsertCovered(g, m, covered);
    const SweepResult res = g.Solve();
    ASSERT_TRUE(res.converged) << "trial " << trial;

    const auto q_star = ValueIteration(m, all, gamma);
    // Independent in-sample fixed point on the covered pairs (p̂ = P).
    const auto q_hat_star = ValueIteration(m, covered, gamma);
    for (int s = 0; s < S; ++s) {
      for (int a = 0; a < A; ++a) {
        if (!covered[s][a]) {
          EXPECT_TRUE(std::isnan(QOf(g, s, a)));
          continue;
        }
        const double q = QOf(g, s, a);
        EXPECT_NEAR(q, q_hat_star[s][a], 1e-5) << "trial " << trial << " s " << s << " a " << a;
        EXPECT_LE(q, q_star[s][a] + 1e-5) << "trial " << trial << " s " << s << " a " << a;
        if (full_coverage) { EXPECT_NEAR(q, q_star[s][a], 1e-5); }
      }
    }
  }
}

TEST(GraphMemoryTheorem, LowerBoundsQStarWithDeterministicTransitions) {
  ExpectTheorem(/*stochastic=*/false, /*non_negative=*/false, /*full=*/false, 1);
}
TEST(GraphMemoryTheorem, LowerBoundsQStarWithStochasticTransitions) {
  ExpectTheorem(/*stochastic=*/true, /*non_negative=*/false, /*full=*/false, 2);
}
TEST(GraphMemoryTheorem, LowerBoundsQStarWithNonNegativeRewardsAndEmptyActionSets) {
  ExpectTheorem(/*stochastic=*/true, /*non_negative=*/true, /*full=*/false, 3);
}
TEST(GraphMemoryTheorem, EqualsQStarWhenEveryPairIsCovered) {
  ExpectTheorem(/*stochastic=*/false, /*non_negative=*/false, /*full=*/true, 4);
  ExpectTheorem(/*stochastic=*/true, /*non_negative=*/false, /*full=*/true, 5);
}

// Lemma 2: the sampled schedule (episode-end updates with random top-ups) reaches the same Q̂*.
TEST(GraphMemoryTheorem, EpisodeEndUpdatesConvergeToTheSweepFixedPoint) {
  Rng rng(7);
  const Mdp m = [&] {
    Mdp x = RandomMdp(rng, 8, 3, /*stochastic=*/true, /*non_negative=*/false);
    RoundRewards(x);
    return x;
  }();
  std::vector<std::vector<bool>> covered(8, std::vector<bool>(3, true));
  covered[2][1] = covered[5][0] = covered[5][2] = false;
  GraphMemoryConfig c = TightConfig(0.9);
  c.update_batch = 16;
  GraphMemory sampled(c), swept(c);
  InsertCovered(sampled, m, covered);
  InsertCovered(swept, m, covered);
  swept.Solve();
  Rng draws(11);
  for (int i = 0; i < 5000; ++i) sampled.EndEpisode(draws);
  for (int s = 0; s < 8; ++s) {
    for (int a = 0; a < 3; ++a) {
      if (covered[s][a]) { EXPECT_NEAR(QOf(sampled, s, a), QOf(swept, s, a), 1e-5); }
    }
  }
}

// ---- (2) counts, p̂ and eviction ----

TEST(GraphMemoryCounts, RepeatedTransitionsCountAndEvictionsDecrement) {
  GraphMemoryConfig c;
  c.capacity = 4;
  GraphMemory g(c);
  const Bytes A = Obs(1), B = Obs(2), C = Obs(3);
  for (int i = 0; i < 3; ++i) g.Insert(A, 0, 0.5f, B, false);
  g.Insert(A, 0, 0.5f, C, false);
  auto ab = g.FindEdge(A, 0, B);
  ASSERT_TRUE(ab.has_value());
  EXPECT_EQ(ab->n, 3u);
  EXPECT_EQ(ab->n_sa, 4u);  // p̂(B|A,0) = 3/4
  EXPECT_EQ(g.FindEdge(A, 0, C)->n, 1u);
  EXPECT_EQ(g.Stats().transitions, 4);

  // Full: each insertion evicts the oldest (A,0,B) first.
  g.Insert(A, 1, 0.5f, B, false);
  EXPECT_EQ(g.FindEdge(A, 0, B)->n, 2u);
  EXPECT_EQ(g.FindEdge(A, 0, B)->n_sa, 3u);
  g.Insert(B, 0, 0.5f, C, false);
  g.Insert(B, 0, 0.5f, C, false);
  EXPECT_FALSE(g.FindEdge(A, 0, B).has_value());
  EXPECT_EQ(g.FindEdge(A, 0, C)->n_sa, 1u);
  g.Insert(B, 0, 0.5f, C, false);  // evicts (A,0,C): a = 0 leaves ∂A(A)
  std::vector<int64_t> actions;
  ASSERT_TRUE(g.Lookup(A, &actions, nullptr));
  EXPECT_EQ(actions, (std::vector<int64_t>{1}));
  g.Insert(B, 0, 0.5f, C, false);  // evicts (A,1,B): A is referenced by nothing
  EXPECT_FALSE(g.HasVertex(A));
  EXPECT_TRUE(g.HasVertex(C));
  EXPECT_FALSE(g.Lookup(C, nullptr, nullptr));  // a vertex, but ∂A(C) is empty
  const GraphMemoryStats st = g.Stats();
  EXPECT_EQ(st.vertices, 2);
  EXPECT_EQ(st.state_actions, 1);
  EXPECT_EQ(st.edges, 1);
  EXPECT_EQ(st.transitions, 4);
  EXPECT_EQ(g.FindEdge(B, 0, C)->n, 4u);
}

// Random traffic through a small graph: the graph always equals the counts of the last
// `capacity` transitions.
TEST(GraphMemoryCounts, StayConsistentWithTheLiveWindowUnderRandomTraffic) {
  GraphMemoryConfig c;
  c.capacity = 37;
  GraphMemory g(c);
  Rng rng(3);
  std::deque<std::tuple<int, int, int, bool>> window;
  for (int step = 0; step < 20000; ++step) {
    const int s = static_cast<int>(rng.Below(12)), a = static_cast<int>(rng.Below(3));
    const int s2 = static_cast<int>(rng.Below(12));
    const bool t = rng.Bernoulli(0.2);
    g.Insert(Obs(s), a, 0.0f, Obs(s2), t);
    window.emplace_back(s, a, s2, t);
    if (window.size() > 37) window.pop_front();
    if (step % 97 != 0) continue;
    std::map<std::tuple<int, int, int>, std::pair<uint32_t, uint32_t>> expect;
    std::map<std::pair<int, int>, uint32_t> expect_sa;
    std::set<int> expect_vertices;
    for (const auto& [ws, wa, ws2, wt] : window) {
      auto& [n, nt] = expect[{ws, wa, ws2}];
      ++n;
      nt += wt;
      ++expect_sa[{ws, wa}];
      expect_vertices.insert(ws);
      expect_vertices.insert(ws2);
    }
    std::map<std::tuple<int, int, int>, std::pair<uint32_t, uint32_t>> got;
    g.ForEachEdge([&](std::span<const uint8_t> s0, int64_t a0, std::span<const uint8_t> s1,
                      const EdgeView& e) {
      got[{IdOf(s0), static_cast<int>(a0), IdOf(s1)}] = {e.n, e.n_terminal};
      EXPECT_EQ(e.n_sa, (expect_sa[{IdOf(s0), static_cast<int>(a0)}]));
    });
    ASSERT_EQ(got, expect) << "step " << step;
    const GraphMemoryStats st = g.Stats();
    EXPECT_EQ(st.vertices, static_cast<int64_t>(expect_vertices.size()));
    EXPECT_EQ(st.state_actions, static_cast<int64_t>(expect_sa.size()));
    EXPECT_EQ(st.edges, static_cast<int64_t>(expect.size()));
    EXPECT_EQ(st.transitions, static_cast<int64_t>(window.size()));
  }
}

// ---- (3) relabeling ----

TEST(GraphMemoryRelabel, ReplacesEveryRewardAndSweepsToTheNewFixedPoint) {
  Rng rng(9);
  Mdp m = RandomMdp(rng, 9, 3, /*stochastic=*/true, /*non_negative=*/false);
  RoundRewards(m);
  std::vector<std::vector<bool>> covered(9, std::vector<bool>(3, true));
  covered[0][0] = covered[4][2] = false;
  GraphMemoryConfig c = TightConfig(0.95);
  c.relabel_batch = 4;  // several callback calls
  GraphMemory g(c);
  InsertCovered(g, m, covered);
  g.Solve();

  // The new reward model: a function of the observation bytes and the action.
  auto r2 = [](int s, int a) { return static_cast<float>(0.25 * s - 0.5 * a + 0.125); };
  std::multiset<std::pair<int, int>> asked;
  const SweepResult res = g.Relabel(
      [&](std::span<const uint8_t> obs, std::span<const int64_t> actions, std::span<float> out) {
        ASSERT_LE(actions.size(), 4u);
        ASSERT_EQ(obs.size(), actions.size() * 16);
        for (size_t i = 0; i < actions.size(); ++i) {
          const int s = IdOf(obs.subspan(i * 16, 16));
          asked.emplace(s, static_cast<int>(actions[i]));
          out[i] = r2(s, static_cast<int>(actions[i]));
        }
      });
  EXPECT_TRUE(res.converged);
  EXPECT_GT(res.sweeps, 1);
  EXPECT_LT(res.max_change, 1e-12);
  EXPECT_EQ(g.Stats().last_sweep.sweeps, res.sweeps);
  EXPECT_EQ(g.Stats().relabels, 1);

  // Each distinct (s, a) asked exactly once, and every edge now carries the new r̂.
  std::multiset<std::pair<int, int>> expect_asked;
  for (int s = 0; s < 9; ++s) {
    for (int a = 0; a < 3; ++a) {
      if (covered[s][a]) {
        expect_asked.emplace(s, a);
        m.r[s][a] = r2(s, a);
      }
    }
  }
  EXPECT_EQ(asked, expect_asked);
  int edges = 0;
  g.ForEachEdge([&](std::span<const uint8_t> s0, int64_t a0, std::span<const uint8_t>,
                    const EdgeView& e) {
    EXPECT_EQ(e.r_hat, r2(IdOf(s0), static_cast<int>(a0)));
    ++edges;
  });
  EXPECT_EQ(edges, g.Stats().edges);
  const auto expect = ValueIteration(m, covered, 0.95);
  for (int s = 0; s < 9; ++s) {
    for (int a = 0; a < 3; ++a) {
      if (covered[s][a]) { EXPECT_NEAR(QOf(g, s, a), expect[s][a], 2e-5); }
    }
  }
}

TEST(GraphMemoryRelabel, ReportsNonConvergenceAtTheSweepLimit) {
  GraphMemoryConfig c;
  c.gamma = 0.99;
  c.max_sweeps = 3;
  GraphMemory g(c);
  g.Insert(Obs(0), 0, 1.0f, Obs(0), false);  // a self-loop: Q̂ → 100 slowly
  const SweepResult res = g.Relabel([](auto, auto, std::span<float> out) { out[0] = 1.0f; });
  EXPECT_EQ(res.sweeps, 3);
  EXPECT_FALSE(res.converged);
  EXPECT_GT(res.max_change, 0.9);
}

// ---- (4) terminal edges ----

TEST(GraphMemoryTerminal, TerminalEdgesDoNotBootstrapAndTruncationBootstrapsZero) {
  GraphMemoryConfig c = TightConfig(0.5);
  GraphMemory g(c);
  g.Insert(Obs(1), 0, 5.0f, Obs(1), false);  // Q̂(1,0) = 5 / (1 − 0.5) = 10
  g.Insert(Obs(0), 0, 1.0f, Obs(1), true);   // terminal: Q̂(0,0) = 1, not 1 + 0.5·10
  g.Insert(Obs(2), 0, 1.0f, Obs(1), true);   // half the visits terminal:
  g.Insert(Obs(2), 0, 1.0f, Obs(1), false);  //   Q̂(2,0) = 1 + 0.5·(1/2)·10 = 3.5
  g.Insert(Obs(3), 0, 2.0f, Obs(4), false);  // time limit at 4 (∂A(4) empty): Q̂ = 2
  ASSERT_TRUE(g.Solve().converged);
  EXPECT_NEAR(QOf(g, 1, 0), 10.0, 1e-6);
  EXPECT_NEAR(QOf(g, 0, 0), 1.0, 1e-6);
  EXPECT_NEAR(QOf(g, 2, 0), 3.5, 1e-6);
  EXPECT_NEAR(QOf(g, 3, 0), 2.0, 1e-6);
  const auto e = g.FindEdge(Obs(2), 0, Obs(1));
  EXPECT_EQ(e->n, 2u);
  EXPECT_EQ(e->n_terminal, 1u);
  // Bootstraps per sweep: (1→1), (2→1 non-terminal part), (3→4 empty): one in three is empty.
  const GraphMemoryStats st = g.Stats();
  EXPECT_GT(st.empty_bootstraps, 0);
  EXPECT_NEAR(st.empty_bootstrap_share, 1.0 / 3.0, 1e-12);
}

// ---- (5) distinct observations are never merged ----

TEST(GraphMemoryKeys, NearIdenticalObservationsStayDistinct) {
  // 147-byte observations (7×7×3): all zeros, and every one-byte change of it.
  constexpr size_t kSize = 147;
  auto make = [&](int k) {
    Bytes b(kSize, 0);
    if (k > 0) b[(k - 1) / 255] = static_cast<uint8_t>(1 + (k - 1) % 255);
    return b;
  };
  const int count = 1 + 147 * 255;
  GraphMemoryConfig c;
  c.gamma = 0.5;
  GraphMemory g(c);
  const Bytes zero = make(0);
  for (int k = 1; k < count; ++k) g.Insert(make(k), 0, static_cast<float>(k), zero, true);
  g.Solve();
  EXPECT_EQ(g.Stats().vertices, count);
  for (int k = 1; k < count; ++k) {
    std::vector<float> q;
    ASSERT_TRUE(g.Lookup(make(k), nullptr, &q));
    ASSERT_EQ(q, (std::vector<float>{static_cast<float>(k)})) << k;
  }
  EXPECT_FALSE(g.Lookup(zero, nullptr, nullptr));
}

Hash128 ConstantHash(std::span<const uint8_t>) { return Hash128{42, 42}; }
Hash128 FirstByteHash(std::span<const uint8_t> obs) { return Hash128{obs[0], 0}; }

// Forced collisions: every observation (or every one with the same first byte) has the same
// hash; lookups, insertions and evictions must still keep them apart.
void ExpectCollisionsSeparated(ObsHasher hasher) {
  GraphMemoryConfig c;
  c.capacity = 150;
  c.gamma = 0.5;
  GraphMemory g(c, hasher);
  const Bytes sink = Obs(100000);
  for (int k = 0; k < 600; ++k) g.Insert(Obs(k), 0, static_cast<float>(k), sink, true);
  g.Solve();
  EXPECT_EQ(g.Stats().vertices, 151);
  for (int k = 0; k < 600; ++k) {
    std::vector<float> q;
    const bool found = g.Lookup(Obs(k), nullptr, &q);
    ASSERT_EQ(found, k >= 450) << k;
    if (found) { ASSERT_EQ(q, (std::vector<float>{static_cast<float>(k)})) << k; }
  }
  // The checkpoint, reloaded with the same hasher, keeps them apart too.
  GraphMemory h(GraphMemoryConfig{}, hasher);
  h.Load(g.Save());
  EXPECT_EQ(h.Save(), g.Save());
  EXPECT_NEAR(QOf(h, 500, 0), 500.0, 1e-6);
}

TEST(GraphMemoryKeys, ForcedHashCollisionsNeverMergeObservations) {
  ExpectCollisionsSeparated(&ConstantHash);
  ExpectCollisionsSeparated(&FirstByteHash);
}

TEST(GraphMemoryKeys, BatchedLookupMasksTheRecordedActions) {
  GraphMemory g(TightConfig(0.5));
  g.Insert(Obs(0), 2, 1.0f, Obs(1), true);
  g.Insert(Obs(0), 0, 3.0f, Obs(1), true);
  g.Solve();
  Bytes batch = Obs(0);
  for (int id : {1, 7, 0}) {
    const Bytes o = Obs(id);
    batch.insert(batch.end(), o.begin(), o.end());
  }
  std::vector<uint8_t> found, mask;
  std::vector<float> q;
  EXPECT_EQ(g.LookupBatch(batch, 4, 3, &found, &mask, &q), 2);
  EXPECT_EQ(found, (std::vector<uint8_t>{1, 0, 0, 1}));
  EXPECT_EQ(mask, (std::vector<uint8_t>{1, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 1}));
  EXPECT_EQ(q, (std::vector<float>{3, 0, 1, 0, 0, 0, 0, 0, 0, 3, 0, 1}));
  EXPECT_THROW(g.LookupBatch(batch, 4, 2, &found, &mask, &q), Error);  // action 2 ≥ 2
}

// Lookups by ring slot give what lookups by observation give, for a window that has wrapped
// around the capacity many times, and after a checkpoint round trip: slot k holds the transition
// inserted k, k + capacity, k + 2·capacity, ... steps in (as a replay buffer's row k does).
TEST(GraphMemoryKeys, SlotLookupsEqualObservationLookups) {
  GraphMemoryConfig c;
  c.capacity = 37;
  GraphMemory g(c);
  Rng rng(5);
  std::vector<int> first_state(c.capacity, -1);  // the replay's view: row → s
  for (int step = 0; step < 3000; ++step) {
    const int s = static_cast<int>(rng.Below(12)), a = static_cast<int>(rng.Below(3));
    g.Insert(Obs(s), a, 0.1f * a, Obs(static_cast<int>(rng.Below(12))), rng.Bernoulli(0.2));
    first_state[step % c.capacity] = s;
    if (step % 50 == 0) g.EndEpisode(rng);
    if (step % 211 != 0 && step != 2999) continue;
    const int64_t live = std::min<int64_t>(step + 1, c.capacity);
    ASSERT_EQ(g.transitions(), live);
    std::vector<int64_t> slots;
    Bytes batch;
    for (int k = 0; k < 20; ++k) {
      slots.push_back(static_cast<int64_t>(rng.Below(static_cast<uint64_t>(live))));
      const Bytes o = Obs(first_state[slots.back()]);
      batch.insert(batch.end(), o.begin(), o.end());
    }
    std::vector<uint8_t> found, mask;
    std::vector<float> q;
    const int64_t hits = g.LookupBatch(batch, 20, 3, &found, &mask, &q);
    bool found2[20], mask2[60];
    float q2[60];
    EXPECT_EQ(g.LookupSlots(slots, 3, found2, mask2, q2), hits);
    for (int i = 0; i < 20; ++i) EXPECT_EQ(found2[i], found[i] != 0);
    for (int i = 0; i < 60; ++i) {
      EXPECT_EQ(mask2[i], mask[i] != 0);
      EXPECT_EQ(q2[i], q[i]);
    }
  }
  GraphMemory h(c);
  h.Load(g.Save());
  std::vector<int64_t> all(c.capacity);
  for (int64_t k = 0; k < c.capacity; ++k) all[k] = k;
  bool f1[37], f2[37], m1[111], m2[111];
  float q1[111], q2[111];
  g.LookupSlots(all, 3, f1, m1, q1);
  h.LookupSlots(all, 3, f2, m2, q2);
  EXPECT_TRUE(std::equal(f1, f1 + 37, f2) && std::equal(m1, m1 + 111, m2) &&
              std::equal(q1, q1 + 111, q2));
  const std::vector<int64_t> bad = {c.capacity};
  EXPECT_THROW(g.LookupSlots(bad, 3, f1, m1, q1), Error);
}

// ---- (6) the episode-end schedule ----

TEST(GraphMemoryEpisode, UpdatesTheEpisodeInReverseOrder) {
  // A 40-step chain with its only reward on the last step, truncated at s40 (∂A empty). One
  // reverse pass carries the reward to the start: Q̂(s_i) = γ^(39−i). A forward pass would leave
  // all but the last state at 0.
  GraphMemoryConfig c;
  c.gamma = 0.9;
  GraphMemory g(c);
  for (int i = 0; i < 40; ++i) g.Insert(Obs(i), 0, i == 39 ? 1.0f : 0.0f, Obs(i + 1), false);
  Rng rng(1);
  const EpisodeUpdate u = g.EndEpisode(rng);
  EXPECT_EQ(u.episode_updates, 40);
  EXPECT_EQ(u.top_up_updates, 0);
  for (int i = 0; i < 40; ++i) EXPECT_NEAR(QOf(g, i, 0), std::pow(0.9, 39 - i), 1e-6) << i;
}

TEST(GraphMemoryEpisode, TopsUpShortEpisodesToTheUpdateBatch) {
  GraphMemoryConfig c;
  c.update_batch = 32;
  GraphMemory g(c);
  Rng rng(2);
  EXPECT_EQ(g.EndEpisode(rng).top_up_updates, 0);  // nothing to update yet
  for (int i = 0; i < 5; ++i) g.Insert(Obs(i), 0, 1.0f, Obs(i + 1), false);
  EpisodeUpdate u = g.EndEpisode(rng);
  EXPECT_EQ(u.episode_updates, 5);
  EXPECT_EQ(u.top_up_updates, 27);
  // The next episode counts only its own transitions, repeats included.
  for (int i = 0; i < 3; ++i) g.Insert(Obs(0), 1, 1.0f, Obs(0), false);
  u = g.EndEpisode(rng);
  EXPECT_EQ(u.episode_updates, 3);
  EXPECT_EQ(u.top_up_updates, 29);
  EXPECT_EQ(g.Stats().vertex_updates, 64);
}

TEST(GraphMemoryEpisode, SkipsTransitionsAlreadyEvicted) {
  GraphMemoryConfig c;
  c.capacity = 10;
  GraphMemory g(c);
  for (int i = 0; i < 40; ++i) g.Insert(Obs(i), 0, 1.0f, Obs(i + 1), false);
  Rng rng(3);
  const EpisodeUpdate u = g.EndEpisode(rng);
  EXPECT_EQ(u.episode_updates, 10);
  EXPECT_EQ(u.top_up_updates, 22);
}

TEST(GraphMemoryEpisode, TopUpDrawsComeOnlyFromTheGivenRng) {
  auto run = [](uint64_t seed) {
    GraphMemory g;
    Rng rng(seed);
    for (int e = 0; e < 20; ++e) {
      for (int t = 0; t < 6; ++t) {
        g.Insert(Obs(e * 3 + t), t % 2, static_cast<float>(t), Obs(e * 3 + t + 1), t == 5);
      }
      g.EndEpisode(rng);
    }
    return g.Save();
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

// ---- (7) checkpoints ----

// A graph with evictions, repeats, terminal and truncated episodes, and a partial episode.
void Drive(GraphMemory& g, Rng& rng, int episodes) {
  for (int e = 0; e < episodes; ++e) {
    int s = static_cast<int>(rng.Below(50));
    const int len = static_cast<int>(rng.IntInclusive(1, 25));
    for (int t = 0; t < len; ++t) {
      const int a = static_cast<int>(rng.Below(4));
      const int s2 = static_cast<int>((s * 7 + a * 3 + rng.Below(2)) % 60);
      const bool terminal = s2 >= 57;
      g.Insert(Obs(s), a, static_cast<float>(rng.Uniform(-1, 1)), Obs(s2), terminal);
      if (terminal) break;
      s = s2;
    }
    g.EndEpisode(rng);
  }
  g.Insert(Obs(3), 1, 0.5f, Obs(4), false);  // an episode in progress
}

float RewardOf(std::span<const uint8_t> obs, int64_t a) {
  return static_cast<float>(std::sin(IdOf(obs) + 0.3 * a));
}
void Relabel(GraphMemory& g) {
  g.Relabel([](std::span<const uint8_t> obs, std::span<const int64_t> actions,
               std::span<float> out) {
    for (size_t i = 0; i < actions.size(); ++i) {
      out[i] = RewardOf(obs.subspan(i * 16, 16), actions[i]);
    }
  });
}

TEST(GraphMemoryCheckpoint, RoundTripIsBitExactAndBehavesTheSame) {
  GraphMemoryConfig c;
  c.capacity = 200;
  c.gamma = 0.95;
  GraphMemory g(c);
  Rng rng(12);
  Drive(g, rng, 60);
  Relabel(g);
  Drive(g, rng, 5);
  const Bytes saved = g.Save();

  GraphMemory h;  // default config: Load restores the saved one
  h.Load(saved);
  EXPECT_EQ(h.Save(), saved);
  EXPECT_EQ(h.config().capacity, 200);
  EXPECT_EQ(h.config().gamma, 0.95);
  const GraphMemoryStats a = g.Stats(), b = h.Stats();
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.transitions, b.transitions);
  EXPECT_EQ(a.empty_bootstraps, b.empty_bootstraps);
  for (int s = 0; s < 60; ++s) {
    std::vector<int64_t> ga, ha;
    std::vector<float> gq, hq;
    EXPECT_EQ(g.Lookup(Obs(s), &ga, &gq), h.Lookup(Obs(s), &ha, &hq));
    EXPECT_EQ(ga, ha);
    EXPECT_EQ(gq, hq);
  }
  // The same future gives the same graph, to the bit.
  Rng r1(99), r2(99);
  Drive(g, r1, 30);
  Drive(h, r2, 30);
  Relabel(g);
  Relabel(h);
  EXPECT_EQ(g.Save(), h.Save());
}

TEST(GraphMemoryCheckpoint, RejectsCorruptDataAndStaysUnchanged) {
  GraphMemoryConfig c;
  c.capacity = 100;
  GraphMemory g(c);
  Rng rng(4);
  Drive(g, rng, 20);
  const Bytes saved = g.Save();
  GraphMemory h;
  Drive(h, rng, 3);
  const Bytes before = h.Save();

  // Truncated at every length, and every byte flipped: the checksum catches them.
  for (size_t n = 0; n < saved.size(); ++n) {
    EXPECT_THROW(h.Load(std::span<const uint8_t>(saved).first(n)), Error) << n;
  }
  for (size_t i = 0; i < saved.size(); i += 3) {
    Bytes bad = saved;
    bad[i] ^= 0x10;
    EXPECT_THROW(h.Load(bad), Error) << i;
  }
  Bytes longer = saved;
  longer.push_back(0);
  EXPECT_THROW(h.Load(longer), Error);

  // Consistent checksums over inconsistent content: the structural checks catch them.
  auto reseal = [](Bytes b) {
    const uint64_t sum = XXH3_64bits(b.data(), b.size() - 8);
    std::memcpy(b.data() + b.size() - 8, &sum, 8);
    return b;
  };
  Bytes bad_gamma = saved;
  const double gamma = 1.5;
  std::memcpy(bad_gamma.data() + 8 + 4 + 8, &gamma, 8);  // after magic, version, capacity
  EXPECT_THROW(h.Load(reseal(bad_gamma)), Error);
  Bytes bad_edge = saved;
  const uint32_t missing = 0x7fffffff;
  std::memcpy(bad_edge.data() + bad_edge.size() - 12, &missing, 4);  // the newest transition
  EXPECT_THROW(h.Load(reseal(bad_edge)), Error);
  Bytes trailing = saved;
  trailing.insert(trailing.end() - 8, 0);
  EXPECT_THROW(h.Load(reseal(trailing)), Error);

  EXPECT_EQ(h.Save(), before);
  h.Load(saved);
  EXPECT_EQ(h.Save(), saved);
}

TEST(GraphMemoryCheckpoint, RejectsObservationsOfAnotherSize) {
  GraphMemory g;
  g.Insert(Obs(0), 0, 0.0f, Obs(1), false);
  EXPECT_THROW(g.Insert(Obs(0, 8), 0, 0.0f, Obs(1, 8), false), Error);
  EXPECT_THROW(g.Insert(Obs(0), -1, 0.0f, Obs(1), false), Error);
  EXPECT_THROW(GraphMemory(GraphMemoryConfig{.gamma = 1.0}), Error);
}

}  // namespace
}  // namespace seer
