#include "seer/qhat/graph_memory.h"

#include <xxhash.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "seer/core/bytes.h"
#include "seer/core/error.h"

namespace seer {

namespace {

constexpr uint64_t kMagic = 0x4850524752454553ull;  // "SEERGRPH"
constexpr uint32_t kVersion = 1;
constexpr uint32_t kTerminalBit = 0x80000000u;
constexpr uint32_t kEdgeMask = 0x7fffffffu;
// Pools are addressed by 32-bit indices; edges also leave one bit for the ring's terminal flag.
constexpr size_t kMaxPool = 0x7ffffff0u;

// A 64-bit finaliser (MurmurHash3's fmix64) spreading the (index, index) keys over the table.
uint32_t Mix(uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ull;
  x ^= x >> 33;
  return static_cast<uint32_t>(x);
}
uint32_t StateActionHash(uint32_t v, int32_t a) {
  return Mix((static_cast<uint64_t>(v) << 32) | static_cast<uint32_t>(a));
}
uint32_t EdgeHash(uint32_t sa, uint32_t succ) {
  return Mix(((static_cast<uint64_t>(sa) << 32) | succ) ^ 0x9e3779b97f4a7c15ull);
}

template <typename T>
uint32_t Allocate(std::vector<T>& pool, std::vector<uint32_t>& free_list, const char* what) {
  if (!free_list.empty()) {
    const uint32_t i = free_list.back();
    free_list.pop_back();
    pool[i] = T{};
    return i;
  }
  SEER_CHECK(pool.size() < kMaxPool) << "graph memory: too many " << what;
  pool.emplace_back();
  return static_cast<uint32_t>(pool.size() - 1);
}

template <typename T>
int64_t VectorBytes(const std::vector<T>& v) {
  return static_cast<int64_t>(v.capacity() * sizeof(T));
}

[[noreturn]] void Corrupt(const std::string& why) {
  throw Error("graph memory checkpoint: " + why);
}

}  // namespace

Hash128 Xxh3ObsHash(std::span<const uint8_t> obs) {
  const XXH128_hash_t h = XXH3_128bits(obs.data(), obs.size());
  return Hash128{h.low64, h.high64};
}

// ---- IndexTable: linear probing over a power-of-two array, at most 3/4 full. ----

template <typename Eq>
uint32_t GraphMemory::IndexTable::Find(uint32_t h, Eq eq) const {
  if (slots_.empty()) return kNone;
  const size_t mask = slots_.size() - 1;
  for (size_t i = h & mask;; i = (i + 1) & mask) {
    const Slot& s = slots_[i];
    if (s.idx == kNone) return kNone;
    if (s.h == h && eq(s.idx)) return s.idx;
  }
}

void GraphMemory::IndexTable::Insert(uint32_t h, uint32_t idx) {
  if ((size_ + 1) * 4 > slots_.size() * 3) Grow();
  const size_t mask = slots_.size() - 1;
  size_t i = h & mask;
  while (slots_[i].idx != kNone) i = (i + 1) & mask;
  slots_[i] = Slot{h, idx};
  ++size_;
}

void GraphMemory::IndexTable::Grow() {
  std::vector<Slot> old = std::move(slots_);
  slots_.assign(std::max<size_t>(16, old.size() * 2), Slot{0, kNone});
  const size_t mask = slots_.size() - 1;
  for (const Slot& s : old) {
    if (s.idx == kNone) continue;
    size_t i = s.h & mask;
    while (slots_[i].idx != kNone) i = (i + 1) & mask;
    slots_[i] = s;
  }
}

void GraphMemory::IndexTable::Erase(uint32_t h, uint32_t idx) {
  const size_t mask = slots_.size() - 1;
  size_t i = h & mask;
  while (slots_[i].idx != idx) i = (i + 1) & mask;
  // Backward-shift deletion: pull later entries of the probe run into the hole when their home
  // slot does not lie cyclically in (hole, their slot], so no tombstones are needed.
  for (size_t j = i;;) {
    j = (j + 1) & mask;
    if (slots_[j].idx == kNone) break;
    const size_t home = slots_[j].h & mask;
    const bool stays = (i <= j) ? (i < home && home <= j) : (i < home || home <= j);
    if (!stays) {
      slots_[i] = slots_[j];
      i = j;
    }
  }
  slots_[i].idx = kNone;
  --size_;
}

// ---- Construction and lookups of vertices, state-actions and edges. ----

GraphMemory::GraphMemory(GraphMemoryConfig config, ObsHasher hasher)
    : config_(config), hasher_(hasher), stride_(config.obs_bytes) {
  SEER_CHECK(config.capacity >= 1 && config.capacity <= static_cast<int64_t>(kMaxPool))
      << "graph memory capacity " << config.capacity;
  SEER_CHECK(config.gamma >= 0 && config.gamma < 1) << "graph memory gamma " << config.gamma;
  SEER_CHECK(config.update_batch >= 0) << "graph memory update_batch " << config.update_batch;
  SEER_CHECK(config.tolerance >= 0 && std::isfinite(config.tolerance))
      << "graph memory tolerance " << config.tolerance;
  SEER_CHECK(config.max_sweeps >= 0) << "graph memory max_sweeps " << config.max_sweeps;
  SEER_CHECK(config.relabel_batch >= 1) << "graph memory relabel_batch " << config.relabel_batch;
  SEER_CHECK(config.obs_bytes >= 0) << "graph memory obs_bytes " << config.obs_bytes;
  SEER_CHECK(hasher != nullptr) << "graph memory needs a hasher";
}

void GraphMemory::CheckObs(std::span<const uint8_t> s) const {
  SEER_CHECK(static_cast<int64_t>(s.size()) == stride_)
      << "graph memory: observation of " << s.size() << " bytes, expected " << stride_;
}

uint32_t GraphMemory::FindVertex(std::span<const uint8_t> s, const Hash128& h) const {
  return vertex_table_.Find(static_cast<uint32_t>(h.lo), [&](uint32_t v) {
    const Vertex& x = vertices_[v];
    return x.hash_lo == h.lo && x.hash_hi == h.hi &&
           std::memcmp(ObsOf(v).data(), s.data(), stride_) == 0;
  });
}

uint32_t GraphMemory::FindVertex(std::span<const uint8_t> s) const {
  if (num_vertices_ == 0) return kNone;
  CheckObs(s);
  return FindVertex(s, hasher_(s));
}

uint32_t GraphMemory::FindOrAddVertex(std::span<const uint8_t> s) {
  const Hash128 h = hasher_(s);
  if (uint32_t v = FindVertex(s, h); v != kNone) return v;
  const uint32_t v = Allocate(vertices_, free_vertices_, "vertices");
  vertices_[v].hash_lo = h.lo;
  vertices_[v].hash_hi = h.hi;
  // A fresh slot extends the arena; a reused one overwrites its old bytes.
  const size_t at = static_cast<size_t>(v) * stride_;
  if (obs_arena_.size() < at + stride_) obs_arena_.resize(at + stride_);
  if (stride_ > 0) std::memcpy(obs_arena_.data() + at, s.data(), stride_);
  vertex_table_.Insert(static_cast<uint32_t>(h.lo), v);
  ++num_vertices_;
  return v;
}

uint32_t GraphMemory::FindStateAction(uint32_t v, int32_t a) const {
  return sa_table_.Find(StateActionHash(v, a), [&](uint32_t sa) {
    return state_actions_[sa].vertex == v && state_actions_[sa].action == a;
  });
}

uint32_t GraphMemory::FindOrAddStateAction(uint32_t v, int32_t a) {
  if (uint32_t sa = FindStateAction(v, a); sa != kNone) return sa;
  const uint32_t sa = Allocate(state_actions_, free_state_actions_, "state-actions");
  StateAction& x = state_actions_[sa];
  x.vertex = v;
  x.action = a;
  // ∂A(s) stays sorted by action: insert after the last smaller one.
  Vertex& vx = vertices_[v];
  uint32_t* link = &vx.first_sa;
  while (*link != kNone && state_actions_[*link].action < a) link = &state_actions_[*link].next;
  x.next = *link;
  *link = sa;
  sa_table_.Insert(StateActionHash(v, a), sa);
  ++num_state_actions_;
  // The new Q̂(s, a) = 0 joins the max; a first action makes s updatable.
  if (++vx.num_actions == 1) {
    vx.active_pos = static_cast<uint32_t>(active_.size());
    active_.push_back(v);
    vx.value = 0;
  } else {
    vx.value = std::max(vx.value, 0.0);
  }
  return sa;
}

uint32_t GraphMemory::FindEdgeIndex(uint32_t sa, uint32_t succ) const {
  return edge_table_.Find(EdgeHash(sa, succ), [&](uint32_t e) {
    return edges_[e].sa == sa && edges_[e].successor == succ;
  });
}

uint32_t GraphMemory::FindOrAddEdge(uint32_t sa, uint32_t succ) {
  if (uint32_t e = FindEdgeIndex(sa, succ); e != kNone) return e;
  const uint32_t e = Allocate(edges_, free_edges_, "edges");
  Edge& x = edges_[e];
  x.sa = sa;
  x.successor = succ;
  x.next = state_actions_[sa].first_edge;
  state_actions_[sa].first_edge = e;
  ++vertices_[succ].in_edges;
  edge_table_.Insert(EdgeHash(sa, succ), e);
  ++num_edges_;
  return e;
}

// ---- Insertion and FIFO eviction. ----

uint32_t GraphMemory::Insert(std::span<const uint8_t> s, int64_t a, float r_hat,
                             std::span<const uint8_t> s_next, bool terminal) {
  if (stride_ == 0) {
    SEER_CHECK(!s.empty()) << "graph memory: empty observation";
    stride_ = static_cast<int64_t>(s.size());
  }
  CheckObs(s);
  CheckObs(s_next);
  SEER_CHECK(a >= 0 && a <= std::numeric_limits<int32_t>::max()) << "graph memory action " << a;
  SEER_CHECK(std::isfinite(r_hat)) << "graph memory: r_hat " << r_hat;

  // Vertices, the state-action and the edge, created as needed; then the visit.
  const uint32_t v = FindOrAddVertex(s);
  const uint32_t w = FindOrAddVertex(s_next);
  const uint32_t sa = FindOrAddStateAction(v, static_cast<int32_t>(a));
  const uint32_t e = FindOrAddEdge(sa, w);
  StateAction& x = state_actions_[sa];
  x.r_hat = r_hat;
  ++x.total_n;
  ++edges_[e].n;
  if (terminal) ++edges_[e].n_terminal;

  // The ring keeps the live transitions; at capacity the new one takes the oldest one's slot,
  // which then leaves (after the insertion, so vertices it shares with the new one stay).
  const uint32_t entry = e | (terminal ? kTerminalBit : 0u);
  const uint64_t cap = static_cast<uint64_t>(config_.capacity);
  if (next_seq_ - oldest_seq_ < cap) {
    if (ring_.size() < cap) {
      ring_.push_back(entry);
    } else {
      ring_[next_seq_ % cap] = entry;
    }
    ++next_seq_;
  } else {
    const uint32_t old = ring_[next_seq_ % cap];
    ring_[next_seq_ % cap] = entry;
    ++next_seq_;
    ++oldest_seq_;
    Evict(old);
  }
  return sa;
}

void GraphMemory::SetReward(uint32_t state_action, float r_hat) {
  SEER_CHECK(state_action < state_actions_.size() && state_actions_[state_action].total_n > 0)
      << "graph memory: SetReward of a state-action that is not live";
  SEER_CHECK(std::isfinite(r_hat)) << "graph memory: r_hat " << r_hat;
  state_actions_[state_action].r_hat = r_hat;
}

void GraphMemory::Evict(uint32_t ring_entry) {
  const uint32_t e = ring_entry & kEdgeMask;
  Edge& edge = edges_[e];
  const uint32_t sa = edge.sa;
  const uint32_t v = state_actions_[sa].vertex;
  const uint32_t w = edge.successor;
  --edge.n;
  if (ring_entry & kTerminalBit) --edge.n_terminal;
  --state_actions_[sa].total_n;
  if (edge.n > 0) return;
  // N reached 0: the edge goes, then (s, a) if it has no edge left, then unreferenced vertices.
  RemoveEdge(e);
  if (state_actions_[sa].first_edge == kNone) RemoveStateAction(sa);
  MaybeRemoveVertex(v);
  if (w != v) MaybeRemoveVertex(w);
}

void GraphMemory::RemoveEdge(uint32_t e) {
  const Edge edge = edges_[e];
  uint32_t* link = &state_actions_[edge.sa].first_edge;
  while (*link != e) link = &edges_[*link].next;
  *link = edge.next;
  edge_table_.Erase(EdgeHash(edge.sa, edge.successor), e);
  --vertices_[edge.successor].in_edges;
  edges_[e] = Edge{};
  free_edges_.push_back(e);
  --num_edges_;
}

void GraphMemory::RemoveStateAction(uint32_t sa) {
  const StateAction x = state_actions_[sa];
  Vertex& vx = vertices_[x.vertex];
  uint32_t* link = &vx.first_sa;
  while (*link != sa) link = &state_actions_[*link].next;
  *link = x.next;
  sa_table_.Erase(StateActionHash(x.vertex, x.action), sa);
  state_actions_[sa] = StateAction{};
  free_state_actions_.push_back(sa);
  --num_state_actions_;
  // The last action gone: s leaves the updatable set (swap with the last of active_).
  if (--vx.num_actions == 0) {
    const uint32_t last = active_.back();
    active_[vx.active_pos] = last;
    vertices_[last].active_pos = vx.active_pos;
    active_.pop_back();
    vx.active_pos = kNone;
  }
  RecomputeValue(x.vertex);
}

void GraphMemory::MaybeRemoveVertex(uint32_t v) {
  Vertex& vx = vertices_[v];
  if (vx.num_actions > 0 || vx.in_edges > 0) return;
  vertex_table_.Erase(static_cast<uint32_t>(vx.hash_lo), v);
  vx = Vertex{};
  free_vertices_.push_back(v);
  --num_vertices_;
}

void GraphMemory::RecomputeValue(uint32_t v) {
  Vertex& vx = vertices_[v];
  if (vx.num_actions == 0) {
    vx.value = 0;
    return;
  }
  double best = -std::numeric_limits<double>::infinity();
  for (uint32_t sa = vx.first_sa; sa != kNone; sa = state_actions_[sa].next) {
    best = std::max(best, state_actions_[sa].q_hat);
  }
  vx.value = best;
}

// ---- Value iteration, eq. (value_iteration). ----

double GraphMemory::UpdateVertex(uint32_t v) {
  const double gamma = config_.gamma;
  double max_change = 0;
  double best = -std::numeric_limits<double>::infinity();
  for (uint32_t sa = vertices_[v].first_sa; sa != kNone; sa = state_actions_[sa].next) {
    StateAction& x = state_actions_[sa];
    // Σ_{s′} (N − N_terminal)(s,a,s′) · max_{a′∈∂A(s′)} Q̂(s′,a′): terminal visits and successors
    // with ∂A(s′) empty bootstrap 0. The cached max of s itself (a self-loop) is the one from
    // before this update.
    double bootstrap = 0;
    for (uint32_t e = x.first_edge; e != kNone; e = edges_[e].next) {
      const Edge& edge = edges_[e];
      const uint32_t live = edge.n - edge.n_terminal;
      if (live == 0) continue;
      ++bootstraps_;
      const Vertex& next = vertices_[edge.successor];
      if (next.num_actions == 0) {
        ++empty_bootstraps_;
        continue;
      }
      bootstrap += static_cast<double>(live) * next.value;
    }
    const double q = static_cast<double>(x.r_hat) + gamma * bootstrap / x.total_n;
    max_change = std::max(max_change, std::abs(q - x.q_hat));
    x.q_hat = q;
    best = std::max(best, q);
  }
  vertices_[v].value = best;
  return max_change;
}

EpisodeUpdate GraphMemory::EndEpisode(Rng& rng) {
  EpisodeUpdate result;
  // The episode's states, newest transition first (transitions already evicted are skipped).
  const uint64_t cap = static_cast<uint64_t>(config_.capacity);
  const uint64_t first = std::max(episode_start_seq_, oldest_seq_);
  for (uint64_t seq = next_seq_; seq > first; --seq) {
    const uint32_t e = ring_[(seq - 1) % cap] & kEdgeMask;
    UpdateVertex(state_actions_[edges_[e].sa].vertex);
    ++result.episode_updates;
  }
  episode_start_seq_ = next_seq_;
  // Top-up: uniform draws among the vertices that have something to update.
  while (result.episode_updates + result.top_up_updates < config_.update_batch &&
         !active_.empty()) {
    UpdateVertex(active_[rng.Below(active_.size())]);
    ++result.top_up_updates;
  }
  vertex_updates_ += result.episode_updates + result.top_up_updates;
  return result;
}

SweepResult GraphMemory::Solve() {
  SweepResult result;
  // Gauss–Seidel: each vertex sees the values already updated in this sweep. active_ is roughly
  // in order of first visit, so walking it backwards follows the episodes' reverse order.
  while (result.sweeps < config_.max_sweeps) {
    double max_change = 0;
    for (size_t i = active_.size(); i > 0; --i) {
      max_change = std::max(max_change, UpdateVertex(active_[i - 1]));
    }
    ++result.sweeps;
    result.max_change = max_change;
    if (max_change < config_.tolerance) {
      result.converged = true;
      break;
    }
  }
  last_sweep_ = result;
  return result;
}

SweepResult GraphMemory::Relabel(const RewardFn& reward_fn) {
  SEER_CHECK(static_cast<bool>(reward_fn)) << "graph memory: Relabel without a reward function";
  // Every (s, a) once, in chunks of relabel_batch: gather the observations and actions, ask the
  // reward model, store r̂ (shared by all edges of (s, a)).
  const size_t chunk = static_cast<size_t>(
      std::min<int64_t>(config_.relabel_batch, std::max<int64_t>(num_state_actions_, 1)));
  std::vector<uint8_t> obs;
  std::vector<int64_t> actions;
  std::vector<float> r_hat;
  std::vector<uint32_t> targets;
  obs.reserve(chunk * stride_);
  actions.reserve(chunk);
  targets.reserve(chunk);
  auto flush = [&] {
    if (targets.empty()) return;
    r_hat.assign(targets.size(), std::numeric_limits<float>::quiet_NaN());
    reward_fn(obs, actions, r_hat);
    for (float r : r_hat) SEER_CHECK(std::isfinite(r)) << "graph memory: relabel r_hat " << r;
    for (size_t i = 0; i < targets.size(); ++i) state_actions_[targets[i]].r_hat = r_hat[i];
    obs.clear();
    actions.clear();
    targets.clear();
  };
  for (const uint32_t v : active_) {
    const auto bytes = ObsOf(v);
    for (uint32_t sa = vertices_[v].first_sa; sa != kNone; sa = state_actions_[sa].next) {
      obs.insert(obs.end(), bytes.begin(), bytes.end());
      actions.push_back(state_actions_[sa].action);
      targets.push_back(sa);
      if (targets.size() == chunk) flush();
    }
  }
  flush();
  ++relabels_;
  return Solve();
}

// ---- Queries. ----

bool GraphMemory::HasVertex(std::span<const uint8_t> s) const { return FindVertex(s) != kNone; }

bool GraphMemory::Lookup(std::span<const uint8_t> s, std::vector<int64_t>* actions,
                         std::vector<float>* q_hat) const {
  if (actions) actions->clear();
  if (q_hat) q_hat->clear();
  const uint32_t v = FindVertex(s);
  if (v == kNone || vertices_[v].num_actions == 0) return false;
  for (uint32_t sa = vertices_[v].first_sa; sa != kNone; sa = state_actions_[sa].next) {
    if (actions) actions->push_back(state_actions_[sa].action);
    if (q_hat) q_hat->push_back(static_cast<float>(state_actions_[sa].q_hat));
  }
  return true;
}

template <class Fn>
void GraphMemory::ForEachAction(uint32_t v, int64_t num_actions, Fn fn) const {
  for (uint32_t sa = vertices_[v].first_sa; sa != kNone; sa = state_actions_[sa].next) {
    const int64_t a = state_actions_[sa].action;
    SEER_CHECK(a < num_actions) << "graph memory: action " << a << " ≥ " << num_actions;
    fn(a, static_cast<float>(state_actions_[sa].q_hat));
  }
}

int64_t GraphMemory::LookupBatch(std::span<const uint8_t> obs, int64_t n, int64_t num_actions,
                                 std::vector<uint8_t>* found, std::vector<uint8_t>* action_mask,
                                 std::vector<float>* q_hat) const {
  SEER_CHECK(n >= 0 && num_actions >= 1) << "graph memory: LookupBatch n " << n;
  found->assign(n, 0);
  action_mask->assign(n * num_actions, 0);
  q_hat->assign(n * num_actions, 0.0f);
  if (num_vertices_ == 0 || n == 0) return 0;
  SEER_CHECK(static_cast<int64_t>(obs.size()) == n * stride_)
      << "graph memory: LookupBatch of " << obs.size() << " bytes for " << n << " observations";
  int64_t hits = 0;
  for (int64_t i = 0; i < n; ++i) {
    const uint32_t v = FindVertex(obs.subspan(i * stride_, stride_));
    if (v == kNone || vertices_[v].num_actions == 0) continue;
    (*found)[i] = 1;
    ++hits;
    ForEachAction(v, num_actions, [&](int64_t a, float q) {
      (*action_mask)[i * num_actions + a] = 1;
      (*q_hat)[i * num_actions + a] = q;
    });
  }
  return hits;
}

int64_t GraphMemory::LookupSlots(std::span<const int64_t> slots, int64_t num_actions, bool* found,
                                 bool* action_mask, float* q_hat) const {
  SEER_CHECK(num_actions >= 1) << "graph memory: LookupSlots with " << num_actions << " actions";
  const int64_t n = static_cast<int64_t>(slots.size()), live = transitions();
  std::fill(found, found + n, false);
  std::fill(action_mask, action_mask + n * num_actions, false);
  std::fill(q_hat, q_hat + n * num_actions, 0.0f);
  int64_t hits = 0;
  for (int64_t i = 0; i < n; ++i) {
    SEER_CHECK(slots[i] >= 0 && slots[i] < live && slots[i] < static_cast<int64_t>(ring_.size()))
        << "graph memory: LookupSlots slot " << slots[i] << " of " << live << " live transitions";
    const uint32_t e = ring_[static_cast<size_t>(slots[i])] & kEdgeMask;
    const uint32_t v = state_actions_[edges_[e].sa].vertex;
    if (vertices_[v].num_actions == 0) continue;
    found[i] = true;
    ++hits;
    ForEachAction(v, num_actions, [&](int64_t a, float q) {
      action_mask[i * num_actions + a] = true;
      q_hat[i * num_actions + a] = q;
    });
  }
  return hits;
}

EdgeView GraphMemory::ViewOf(uint32_t e) const {
  const Edge& edge = edges_[e];
  const StateAction& x = state_actions_[edge.sa];
  return EdgeView{x.r_hat, edge.n, edge.n_terminal, x.total_n};
}

std::optional<EdgeView> GraphMemory::FindEdge(std::span<const uint8_t> s, int64_t a,
                                              std::span<const uint8_t> s_next) const {
  const uint32_t v = FindVertex(s), w = FindVertex(s_next);
  if (v == kNone || w == kNone || a < 0 || a > std::numeric_limits<int32_t>::max()) {
    return std::nullopt;
  }
  const uint32_t sa = FindStateAction(v, static_cast<int32_t>(a));
  if (sa == kNone) return std::nullopt;
  const uint32_t e = FindEdgeIndex(sa, w);
  if (e == kNone) return std::nullopt;
  return ViewOf(e);
}

void GraphMemory::ForEachEdge(const std::function<void(std::span<const uint8_t>, int64_t,
                                                       std::span<const uint8_t>,
                                                       const EdgeView&)>& fn) const {
  for (uint32_t e = 0; e < edges_.size(); ++e) {
    if (edges_[e].sa == kNone) continue;
    const StateAction& x = state_actions_[edges_[e].sa];
    fn(ObsOf(x.vertex), x.action, ObsOf(edges_[e].successor), ViewOf(e));
  }
}

GraphMemoryStats GraphMemory::Stats() const {
  GraphMemoryStats s;
  s.vertices = num_vertices_;
  s.state_actions = num_state_actions_;
  s.edges = num_edges_;
  s.transitions = static_cast<int64_t>(next_seq_ - oldest_seq_);
  s.bytes_vertices = VectorBytes(vertices_) + VectorBytes(obs_arena_) +
                     VectorBytes(free_vertices_) + VectorBytes(active_) + vertex_table_.bytes();
  s.bytes_state_actions =
      VectorBytes(state_actions_) + VectorBytes(free_state_actions_) + sa_table_.bytes();
  s.bytes_edges = VectorBytes(edges_) + VectorBytes(free_edges_) + edge_table_.bytes();
  s.bytes_ring = VectorBytes(ring_);
  s.bytes_used = s.bytes_vertices + s.bytes_state_actions + s.bytes_edges + s.bytes_ring;
  s.vertex_updates = vertex_updates_;
  s.bootstraps = bootstraps_;
  s.empty_bootstraps = empty_bootstraps_;
  s.empty_bootstrap_share =
      bootstraps_ > 0 ? static_cast<double>(empty_bootstraps_) / bootstraps_ : 0.0;
  s.relabels = relabels_;
  s.last_sweep = last_sweep_;
  return s;
}

// ---- Checkpoints. ----
//
// Canonical layout (independent of pool slots and free lists, so Save(Load(b)) == b):
//   magic u64, version u32, config, stride i64, counters, last sweep;
//   V u64, active A u64, V × stride observation bytes: the active vertices in active_ order,
//     then the others sorted by (hash, bytes); vertex ids below are positions in this list;
//   per active vertex: |∂A| u32, per action (ascending): action i32, r̂ f32, Q̂ f64, edge count
//     u32 and the edges' successor ids u32 in list order; edge ids are positions in this listing;
//   oldest_seq u64, next_seq u64, episode_start u64, the live transitions oldest first as
//     edge id | terminal << 31 (N and N_terminal are recounted from them);
//   XXH3-64 of everything before, u64.

std::vector<uint8_t> GraphMemory::Save() const {
  // Canonical vertex ids: active_ first, then successor-only vertices in (hash, bytes) order.
  std::vector<uint32_t> order(active_.begin(), active_.end());
  std::vector<uint32_t> passive;
  for (uint32_t v = 0; v < vertices_.size(); ++v) {
    const Vertex& x = vertices_[v];
    if (x.num_actions == 0 && x.in_edges > 0) passive.push_back(v);
  }
  auto less = [&](uint32_t a, uint32_t b) {
    const Vertex &x = vertices_[a], &y = vertices_[b];
    if (x.hash_lo != y.hash_lo) return x.hash_lo < y.hash_lo;
    if (x.hash_hi != y.hash_hi) return x.hash_hi < y.hash_hi;
    return std::memcmp(ObsOf(a).data(), ObsOf(b).data(), stride_) < 0;
  };
  std::sort(passive.begin(), passive.end(), less);
  order.insert(order.end(), passive.begin(), passive.end());
  std::vector<uint32_t> vertex_id(vertices_.size(), kNone);
  for (uint32_t i = 0; i < order.size(); ++i) vertex_id[order[i]] = i;

  ByteWriter w;
  w.Put(kMagic);
  w.Put(kVersion);
  w.Put(config_.capacity);
  w.Put(config_.gamma);
  w.Put(config_.update_batch);
  w.Put(config_.tolerance);
  w.Put(config_.max_sweeps);
  w.Put(config_.relabel_batch);
  w.Put(config_.obs_bytes);
  w.Put(stride_);
  w.Put(vertex_updates_);
  w.Put(bootstraps_);
  w.Put(empty_bootstraps_);
  w.Put(relabels_);
  w.Put(last_sweep_.sweeps);
  w.Put(last_sweep_.max_change);
  w.Put<uint8_t>(last_sweep_.converged ? 1 : 0);
  w.Put<uint64_t>(order.size());
  w.Put<uint64_t>(active_.size());
  for (uint32_t v : order) {
    const auto bytes = ObsOf(v);
    w.bytes().insert(w.bytes().end(), bytes.begin(), bytes.end());
  }
  std::vector<uint32_t> edge_id(edges_.size(), kNone);
  uint32_t next_edge_id = 0;
  for (uint32_t v : active_) {
    w.Put<uint32_t>(vertices_[v].num_actions);
    for (uint32_t sa = vertices_[v].first_sa; sa != kNone; sa = state_actions_[sa].next) {
      const StateAction& x = state_actions_[sa];
      w.Put(x.action);
      w.Put(x.r_hat);
      w.Put(x.q_hat);
      uint32_t count = 0;
      for (uint32_t e = x.first_edge; e != kNone; e = edges_[e].next) ++count;
      w.Put(count);
      for (uint32_t e = x.first_edge; e != kNone; e = edges_[e].next) {
        w.Put(vertex_id[edges_[e].successor]);
        edge_id[e] = next_edge_id++;
      }
    }
  }
  w.Put(oldest_seq_);
  w.Put(next_seq_);
  w.Put(episode_start_seq_);
  const uint64_t cap = static_cast<uint64_t>(config_.capacity);
  for (uint64_t seq = oldest_seq_; seq < next_seq_; ++seq) {
    const uint32_t entry = ring_[seq % cap];
    w.Put<uint32_t>(edge_id[entry & kEdgeMask] | (entry & kTerminalBit));
  }
  const uint64_t checksum = XXH3_64bits(w.bytes().data(), w.bytes().size());
  w.Put(checksum);
  return w.Take();
}

void GraphMemory::Load(std::span<const uint8_t> data) {
  // Integrity first: the checksum covers every byte, so any damage is caught before parsing.
  if (data.size() < sizeof(uint64_t)) Corrupt("data is truncated");
  const auto payload = data.first(data.size() - sizeof(uint64_t));
  uint64_t checksum;
  std::memcpy(&checksum, data.data() + payload.size(), sizeof(checksum));
  if (XXH3_64bits(payload.data(), payload.size()) != checksum) Corrupt("checksum mismatch");

  ByteReader r(payload, "graph memory checkpoint");
  if (r.Get<uint64_t>() != kMagic) Corrupt("not a graph memory");
  if (r.Get<uint32_t>() != kVersion) Corrupt("unsupported version");
  GraphMemoryConfig config;
  config.capacity = r.Get<int64_t>();
  config.gamma = r.Get<double>();
  config.update_batch = r.Get<int64_t>();
  config.tolerance = r.Get<double>();
  config.max_sweeps = r.Get<int64_t>();
  config.relabel_batch = r.Get<int64_t>();
  config.obs_bytes = r.Get<int64_t>();
  // The new graph is built aside and swapped in only once everything checked out.
  GraphMemory g = [&] {
    try {
      return GraphMemory(config, hasher_);
    } catch (const Error& e) {
      Corrupt(std::string("bad config: ") + e.what());
    }
  }();
  g.stride_ = r.Get<int64_t>();
  if (g.stride_ < 0 || (config.obs_bytes != 0 && g.stride_ != config.obs_bytes)) {
    Corrupt("bad observation size");
  }
  g.vertex_updates_ = r.Get<int64_t>();
  g.bootstraps_ = r.Get<int64_t>();
  g.empty_bootstraps_ = r.Get<int64_t>();
  g.relabels_ = r.Get<int64_t>();
  g.last_sweep_.sweeps = r.Get<int64_t>();
  g.last_sweep_.max_change = r.Get<double>();
  const uint8_t converged = r.Get<uint8_t>();
  if (converged > 1 || g.vertex_updates_ < 0 || g.bootstraps_ < 0 || g.empty_bootstraps_ < 0 ||
      g.empty_bootstraps_ > g.bootstraps_ || g.relabels_ < 0 || g.last_sweep_.sweeps < 0) {
    Corrupt("bad counters");
  }
  g.last_sweep_.converged = converged == 1;

  // Vertices: distinct observations, hashes recomputed with this object's hasher.
  const uint64_t num_vertices = r.Get<uint64_t>();
  const uint64_t num_active = r.Get<uint64_t>();
  if (num_active > num_vertices || num_vertices > kMaxPool) Corrupt("bad vertex count");
  if (num_vertices > 0 && g.stride_ == 0) Corrupt("vertices without an observation size");
  const uint64_t stride = static_cast<uint64_t>(g.stride_);
  if (stride > 0 && num_vertices > payload.size() / stride) Corrupt("data is truncated");
  const auto obs = r.GetSpan(num_vertices * stride);
  g.obs_arena_.assign(obs.begin(), obs.end());
  g.vertices_.resize(num_vertices);
  for (uint32_t v = 0; v < num_vertices; ++v) {
    const auto bytes = g.ObsOf(v);
    const Hash128 h = g.hasher_(bytes);
    if (g.FindVertex(bytes, h) != kNone) Corrupt("duplicate observation");
    g.vertices_[v].hash_lo = h.lo;
    g.vertices_[v].hash_hi = h.hi;
    g.vertex_table_.Insert(static_cast<uint32_t>(h.lo), v);
  }
  g.num_vertices_ = static_cast<int64_t>(num_vertices);
  for (uint32_t v = static_cast<uint32_t>(num_active) + 1; v < num_vertices; ++v) {
    const Vertex &x = g.vertices_[v - 1], &y = g.vertices_[v];
    const bool ordered =
        x.hash_lo != y.hash_lo
            ? x.hash_lo < y.hash_lo
            : (x.hash_hi != y.hash_hi
                   ? x.hash_hi < y.hash_hi
                   : std::memcmp(g.ObsOf(v - 1).data(), g.ObsOf(v).data(), stride) < 0);
    if (!ordered) Corrupt("vertices out of canonical order");
  }

  // ∂A(s), Q̂, r̂ and the edges of every active vertex.
  for (uint32_t v = 0; v < num_active; ++v) {
    const uint32_t num_actions = r.Get<uint32_t>();
    if (num_actions == 0) Corrupt("active vertex without actions");
    Vertex& vx = g.vertices_[v];
    vx.active_pos = v;
    g.active_.push_back(v);
    uint32_t previous_sa = kNone;  // indices, not pointers: the pools grow in this loop
    int64_t previous_action = -1;
    for (uint32_t i = 0; i < num_actions; ++i) {
      StateAction x;
      x.vertex = v;
      x.action = r.Get<int32_t>();
      x.r_hat = r.Get<float>();
      x.q_hat = r.Get<double>();
      if (x.action <= previous_action) Corrupt("actions not strictly ascending");
      if (!std::isfinite(x.r_hat) || !std::isfinite(x.q_hat)) Corrupt("non-finite value");
      previous_action = x.action;
      if (g.state_actions_.size() >= kMaxPool) Corrupt("too many state-actions");
      const uint32_t sa = static_cast<uint32_t>(g.state_actions_.size());
      g.state_actions_.push_back(x);
      (previous_sa == kNone ? vx.first_sa : g.state_actions_[previous_sa].next) = sa;
      previous_sa = sa;
      g.sa_table_.Insert(StateActionHash(v, x.action), sa);
      const uint32_t num_edges = r.Get<uint32_t>();
      if (num_edges == 0) Corrupt("state-action without edges");
      uint32_t previous_edge = kNone;
      for (uint32_t k = 0; k < num_edges; ++k) {
        const uint32_t succ = r.Get<uint32_t>();
        if (succ >= num_vertices) Corrupt("edge to a missing vertex");
        if (g.FindEdgeIndex(sa, succ) != kNone) Corrupt("duplicate edge");
        if (g.edges_.size() >= kMaxPool) Corrupt("too many edges");
        const uint32_t e = static_cast<uint32_t>(g.edges_.size());
        g.edges_.push_back(Edge{sa, kNone, succ, 0, 0});
        uint32_t& link = previous_edge == kNone ? g.state_actions_[sa].first_edge
                                                : g.edges_[previous_edge].next;
        link = e;
        previous_edge = e;
        g.edge_table_.Insert(EdgeHash(sa, succ), e);
        ++g.vertices_[succ].in_edges;
      }
    }
    vx.num_actions = num_actions;
  }
  g.num_state_actions_ = static_cast<int64_t>(g.state_actions_.size());
  g.num_edges_ = static_cast<int64_t>(g.edges_.size());
  for (uint32_t v = static_cast<uint32_t>(num_active); v < num_vertices; ++v) {
    if (g.vertices_[v].in_edges == 0) Corrupt("unreferenced vertex");
  }

  // The live transitions; N(s,a,s′) and the terminal counts are recounted from them.
  g.oldest_seq_ = r.Get<uint64_t>();
  g.next_seq_ = r.Get<uint64_t>();
  g.episode_start_seq_ = r.Get<uint64_t>();
  const uint64_t cap = static_cast<uint64_t>(config.capacity);
  if (g.next_seq_ < g.oldest_seq_ || g.next_seq_ - g.oldest_seq_ > cap ||
      (g.next_seq_ - g.oldest_seq_ < cap && g.oldest_seq_ != 0) ||
      g.episode_start_seq_ > g.next_seq_) {
    Corrupt("bad transition sequence");
  }
  const uint64_t transitions = g.next_seq_ - g.oldest_seq_;
  if (transitions > payload.size() / sizeof(uint32_t)) Corrupt("data is truncated");
  const auto ring_bytes = r.GetSpan(transitions * sizeof(uint32_t));
  g.ring_.resize(transitions);
  for (uint64_t i = 0; i < transitions; ++i) {
    uint32_t entry;
    std::memcpy(&entry, ring_bytes.data() + i * sizeof(uint32_t), sizeof(entry));
    const uint32_t e = entry & kEdgeMask;
    if (e >= g.edges_.size()) Corrupt("transition of a missing edge");
    Edge& edge = g.edges_[e];
    ++edge.n;
    if (entry & kTerminalBit) ++edge.n_terminal;
    ++g.state_actions_[edge.sa].total_n;
    g.ring_[(g.oldest_seq_ + i) % cap] = entry;
  }
  for (const Edge& edge : g.edges_) {
    if (edge.n == 0) Corrupt("edge without transitions");
  }
  r.ExpectEnd();
  for (uint32_t v : g.active_) g.RecomputeValue(v);
  *this = std::move(g);
}

}  // namespace seer
