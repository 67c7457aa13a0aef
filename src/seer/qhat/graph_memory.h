// Graph memory: SEER's discrete conservative estimate Q̂ (paper §3.2.1, "Discrete Setting").
//
// The replay memory as a directed graph G = (V, E). A vertex is an observation s (its bytes,
// keyed by their 128-bit XXH3 hash and compared byte for byte, so distinct observations are never
// merged) with its action set ∂A(s) and Q̂(s, a) for a ∈ ∂A(s), initialised to 0. An edge
// s --a--> s′ is keyed by (s, a, s′), never by the reward (which changes on relabeling), and
// holds the visit count N(s, a, s′) and how many of those visits ended the episode (terminal).
// r̂(s, a) is the same for every edge of (s, a) and is kept once per state-action.
//
// Q̂ follows the in-sample value iteration of eq. (value_iteration):
//   Q̂(s,a) ← Σ_{s′} p̂(s′|s,a) [ r̂(s,a) + γ (1 − terminal) max_{a′∈∂A(s′)} Q̂(s′,a′) ],
//   p̂(s′|s,a) = N(s,a,s′) / Σ_{s″} N(s,a,s″),
// whose operator is a γ-contraction (Lemma "empirical bellman contraction"), so the sweeps
// converge to a unique Q̂*; Theorem 1 (appendix "Proof of Theorem") shows Q̂* ≤ Q* on the covered
// pairs, with equality when every (s, a) is covered. A successor with ∂A(s′) empty (the last
// state of a truncated episode) bootstraps 0, as CEER's fresh nodes do; such targets are counted
// (Stats::empty_bootstrap_share). Time-limit truncation is not terminal.
//
// Schedule (decisions.md item 4): Insert() every env step; EndEpisode() updates that episode's
// states in reverse order, topped up with uniformly drawn vertices to `update_batch`; Relabel()
// after every reward-model update replaces every r̂ and sweeps the whole graph to the new fixed
// point. The graph holds the same transitions as the replay buffer: `capacity` transitions,
// first in first out; when the oldest leaves, its N(s, a, s′) drops and edges, actions and
// vertices that nothing references any more are removed.
//
// Storage: pooled vertices, state-actions and edges addressed by 32-bit indices, three
// open-addressing hash tables (linear probing, backward-shift deletion), the observation bytes of
// all vertices in one arena with a fixed stride, and a ring of the live transitions. Nothing is
// allocated per insert beyond amortised growth of these arrays.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "seer/core/rng.h"

namespace seer {

struct GraphMemoryConfig {
  // Transitions held, first in first out: the replay buffer's capacity (paper: "fixed memory
  // size"; CEER: buffer_size). Default 1e6.
  int64_t capacity = 1'000'000;
  // Discount γ of eq. (value_iteration). Default 0.99 (paper's table).
  double gamma = 0.99;
  // Minimum number of vertex updates at an episode end: the episode's states in reverse order,
  // topped up with random vertices (paper's table: "Graph update batch size" 32; CEER batch_size).
  int64_t update_batch = 32;
  // Relabel sweeps stop when the largest |ΔQ̂| of a sweep is below this. Default 1e-6.
  double tolerance = 1e-6;
  // ... or after this many sweeps (SweepResult::converged is then false). Default 2000.
  int64_t max_sweeps = 2000;
  // State-actions handed to the reward callback per call during Relabel(). Default 65536.
  int64_t relabel_batch = 65536;
  // Bytes of one observation; 0: taken from the first Insert(). All observations have this size.
  int64_t obs_bytes = 0;
};

// A 128-bit observation hash; the hasher is injectable so tests can force collisions.
struct Hash128 {
  uint64_t lo = 0, hi = 0;
};
using ObsHasher = Hash128 (*)(std::span<const uint8_t> obs);
Hash128 Xxh3ObsHash(std::span<const uint8_t> obs);

// Outcome of value-iteration sweeps (Solve() and Relabel()).
struct SweepResult {
  int64_t sweeps = 0;
  double max_change = 0;   // largest |ΔQ̂| of the last sweep
  bool converged = false;  // max_change < tolerance within max_sweeps
};

// What one EndEpisode() did.
struct EpisodeUpdate {
  int64_t episode_updates = 0;  // vertex updates of the episode's states (reverse order)
  int64_t top_up_updates = 0;   // random vertices added to reach update_batch
};

// One edge as seen from outside (tests, debugging).
struct EdgeView {
  float r_hat = 0;        // r̂(s, a)
  uint32_t n = 0;         // N(s, a, s′)
  uint32_t n_terminal = 0;  // of those, visits that ended the episode
  uint32_t n_sa = 0;      // Σ_{s″} N(s, a, s″), so p̂(s′|s,a) = n / n_sa
};

struct GraphMemoryStats {
  int64_t vertices = 0;
  int64_t state_actions = 0;  // Σ_s |∂A(s)|
  int64_t edges = 0;
  int64_t transitions = 0;    // live transitions (≤ capacity)
  int64_t bytes_used = 0;     // allocated bytes of every array and table
  int64_t bytes_vertices = 0;       // vertex pool, observation arena, vertex table, active list
  int64_t bytes_state_actions = 0;  // state-action pool and table
  int64_t bytes_edges = 0;          // edge pool and table
  int64_t bytes_ring = 0;           // live-transition ring
  int64_t vertex_updates = 0;       // vertex updates by EndEpisode (all time)
  int64_t bootstraps = 0;           // non-terminal bootstrap targets evaluated (all time)
  int64_t empty_bootstraps = 0;     // ... of which had ∂A(s′) empty and bootstrapped 0
  double empty_bootstrap_share = 0; // empty_bootstraps / bootstraps (0 when none)
  int64_t relabels = 0;
  SweepResult last_sweep;           // of the last Solve() / Relabel()
};

class GraphMemory {
 public:
  // The reward model for Relabel(): fills r_hat[i] = r̂(s_i, a_i) for the n = actions.size()
  // state-actions, whose observations are obs[i·obs_bytes, (i+1)·obs_bytes).
  using RewardFn = std::function<void(std::span<const uint8_t> obs,
                                      std::span<const int64_t> actions, std::span<float> r_hat)>;

  explicit GraphMemory(GraphMemoryConfig config = {}, ObsHasher hasher = &Xxh3ObsHash);

  // Records the transition (s, a, r̂(s,a), s′): adds missing vertices, a ∈ ∂A(s) with Q̂ = 0, the
  // edge with N = 0; then N(s,a,s′) += 1 and r̂(s,a) = r_hat. `terminal`: the episode ended at s′
  // (not a time limit). The oldest transition leaves when capacity is exceeded. Returns the id
  // of (s, a), for SetReward.
  uint32_t Insert(std::span<const uint8_t> s, int64_t a, float r_hat,
                  std::span<const uint8_t> s_next, bool terminal);
  // r̂(s, a) = r_hat for an (s, a) returned by Insert since which fewer than capacity transitions
  // were inserted (so it is still live): the trainer inserts a new transition before its r̂ is
  // computed (late, in blocks) and sets it before the next EndEpisode, sweep or relabel.
  void SetReward(uint32_t state_action, float r_hat);
  // Episode end: updates the states of the transitions inserted since the last EndEpisode() in
  // reverse order (all their actions), then vertices drawn uniformly (from those with ∂A
  // non-empty) until update_batch updates were made.
  EpisodeUpdate EndEpisode(Rng& rng);
  // Replaces r̂ of every (s, a) by reward_fn's values, then Solve().
  SweepResult Relabel(const RewardFn& reward_fn);
  // Gauss–Seidel value-iteration sweeps over the whole graph until the largest change is below
  // tolerance or max_sweeps were run.
  SweepResult Solve();

  // ∂A(s) (ascending) and Q̂(s, ·) when s is a vertex with ∂A(s) non-empty; false otherwise.
  bool Lookup(std::span<const uint8_t> s, std::vector<int64_t>* actions,
              std::vector<float>* q_hat) const;
  // A minibatch of n observations (obs: n × obs_bytes) for an env with num_actions actions:
  // found[i] = 1 when s_i is in the graph with ∂A non-empty; action_mask[i·A + a] = 1 for
  // a ∈ ∂A(s_i) (actions ≥ num_actions are an error); q_hat[i·A + a] = Q̂(s_i, a), 0 where masked.
  // Returns the number found.
  int64_t LookupBatch(std::span<const uint8_t> obs, int64_t n, int64_t num_actions,
                      std::vector<uint8_t>* found, std::vector<uint8_t>* action_mask,
                      std::vector<float>* q_hat) const;
  // LookupBatch for live transitions named by their ring slot instead of their observation: the
  // slot of a transition is its insertion count mod capacity, which is the replay buffer's row
  // when the buffer has held the same transitions in the same order (the trainer inserts every
  // step into both). s_i is the slot's transition's first state; no hashing. found [n],
  // action_mask and q_hat [n × num_actions]: written whole. A slot that holds no live transition
  // is an error.
  int64_t LookupSlots(std::span<const int64_t> slots, int64_t num_actions, bool* found,
                      bool* action_mask, float* q_hat) const;
  // Live transitions (≤ capacity).
  int64_t transitions() const { return static_cast<int64_t>(next_seq_ - oldest_seq_); }
  // The edge (s, a, s′), if present.
  std::optional<EdgeView> FindEdge(std::span<const uint8_t> s, int64_t a,
                                   std::span<const uint8_t> s_next) const;
  bool HasVertex(std::span<const uint8_t> s) const;
  // Every edge, in storage order (tests, debugging).
  void ForEachEdge(const std::function<void(std::span<const uint8_t> s, int64_t a,
                                            std::span<const uint8_t> s_next,
                                            const EdgeView& edge)>& fn) const;

  GraphMemoryStats Stats() const;
  const GraphMemoryConfig& config() const { return config_; }
  int64_t obs_bytes() const { return stride_; }

  // Checkpoints: a canonical encoding (Save(Load(b)) == b) with a checksum. Load throws
  // seer::Error on corrupt or inconsistent data and then leaves this object unchanged; it
  // restores the config as saved and keeps this object's hasher.
  std::vector<uint8_t> Save() const;
  void Load(std::span<const uint8_t> data);

 private:
  static constexpr uint32_t kNone = 0xffffffffu;

  // fn(a, Q̂(s, a)) for each a ∈ ∂A(s) of vertex v (ascending); an action ≥ num_actions is an
  // error. The batched lookups' shared inner loop.
  template <class Fn>
  void ForEachAction(uint32_t v, int64_t num_actions, Fn fn) const;

  struct Vertex {
    uint64_t hash_lo = 0, hash_hi = 0;
    double value = 0;              // max_{a∈∂A(s)} Q̂(s, a); 0 when ∂A(s) is empty
    uint32_t first_sa = kNone;     // ∂A(s), a list sorted by action
    uint32_t num_actions = 0;
    uint32_t in_edges = 0;         // edges whose successor is this vertex
    uint32_t active_pos = kNone;   // position in active_ (kNone when ∂A(s) is empty)
  };
  struct StateAction {
    double q_hat = 0;
    uint32_t vertex = kNone;
    uint32_t next = kNone;         // next of ∂A(s)
    uint32_t first_edge = kNone;   // edges (s, a, ·), newest first
    uint32_t total_n = 0;          // Σ_{s′} N(s, a, s′)
    int32_t action = 0;
    float r_hat = 0;
  };
  struct Edge {
    uint32_t sa = kNone;
    uint32_t next = kNone;         // next edge of the same (s, a)
    uint32_t successor = kNone;
    uint32_t n = 0;
    uint32_t n_terminal = 0;
  };

  // Open-addressing table of pool indices. Each slot keeps 32 bits of the key's hash, which
  // give the home slot and a quick reject; the caller's predicate compares the real keys.
  class IndexTable {
   public:
    template <typename Eq>
    uint32_t Find(uint32_t h, Eq eq) const;
    void Insert(uint32_t h, uint32_t idx);
    void Erase(uint32_t h, uint32_t idx);
    void Clear() { slots_.clear(); size_ = 0; }
    int64_t bytes() const { return static_cast<int64_t>(slots_.capacity() * sizeof(Slot)); }

   private:
    struct Slot {
      uint32_t h;
      uint32_t idx;  // kNone: empty
    };
    void Grow();
    std::vector<Slot> slots_;
    size_t size_ = 0;
  };

  uint32_t FindVertex(std::span<const uint8_t> s, const Hash128& h) const;
  uint32_t FindVertex(std::span<const uint8_t> s) const;
  uint32_t FindOrAddVertex(std::span<const uint8_t> s);
  uint32_t FindStateAction(uint32_t v, int32_t a) const;
  uint32_t FindOrAddStateAction(uint32_t v, int32_t a);
  uint32_t FindEdgeIndex(uint32_t sa, uint32_t succ) const;
  uint32_t FindOrAddEdge(uint32_t sa, uint32_t succ);
  void Evict(uint32_t ring_entry);
  void RemoveEdge(uint32_t e);
  void RemoveStateAction(uint32_t sa);
  void MaybeRemoveVertex(uint32_t v);
  void RecomputeValue(uint32_t v);
  // Eq. (value_iteration) for every a ∈ ∂A(s); returns the largest |ΔQ̂|.
  double UpdateVertex(uint32_t v);
  std::span<const uint8_t> ObsOf(uint32_t v) const {
    return {obs_arena_.data() + static_cast<size_t>(v) * stride_, static_cast<size_t>(stride_)};
  }
  void CheckObs(std::span<const uint8_t> s) const;
  EdgeView ViewOf(uint32_t e) const;

  GraphMemoryConfig config_;
  ObsHasher hasher_;
  int64_t stride_ = 0;

  std::vector<Vertex> vertices_;
  std::vector<uint8_t> obs_arena_;  // vertex v's bytes at [v·stride, (v+1)·stride)
  std::vector<uint32_t> free_vertices_;
  std::vector<uint32_t> active_;    // vertices with ∂A(s) non-empty (updates, top-up draws)
  std::vector<StateAction> state_actions_;
  std::vector<uint32_t> free_state_actions_;
  std::vector<Edge> edges_;
  std::vector<uint32_t> free_edges_;
  IndexTable vertex_table_, sa_table_, edge_table_;
  int64_t num_vertices_ = 0, num_state_actions_ = 0, num_edges_ = 0;

  // Live transitions: sequence numbers [oldest_seq_, next_seq_), transition q at
  // ring_[q % capacity] as edge index | terminal << 31.
  std::vector<uint32_t> ring_;
  uint64_t oldest_seq_ = 0, next_seq_ = 0;
  uint64_t episode_start_seq_ = 0;  // first transition of the current episode

  int64_t vertex_updates_ = 0, bootstraps_ = 0, empty_bootstraps_ = 0, relabels_ = 0;
  SweepResult last_sweep_;
};

}  // namespace seer
