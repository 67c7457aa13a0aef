// Graph memory (discrete Q̂) benchmarks on a Sokoban-like stream: 7×7×3 = 147-byte observations,
// 8 actions (4 moves, 4 pushes), random-action episodes of up to 120 steps in 64 rooms, so
// states repeat within and across episodes as in Sokoban with few generator seeds:
//   - insert throughput at capacity (every insert also evicts the oldest transition);
//   - episode-end update (one 120-step episode in reverse order + top-up) on a full 1M graph;
//   - relabel + value-iteration sweeps to convergence over 100k transitions;
//   - bytes per vertex, state-action, edge and transition (printed after the benchmarks).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "seer/core/rng.h"
#include "seer/qhat/graph_memory.h"

namespace {

using namespace seer;

constexpr int kDim = 7, kCells = kDim * kDim, kObsBytes = kCells * 3, kRooms = 64;
constexpr int kEpisodeSteps = 120;

// A room: border walls, two inner walls and a target; a state: room, agent cell, box cell.
struct World {
  std::vector<uint8_t> wall;    // kRooms × kCells
  std::vector<int> target;      // kRooms
  std::vector<uint8_t> obs;     // state index × kObsBytes
  static int Index(int room, int agent, int box) { return (room * kCells + agent) * kCells + box; }

  World() {
    Rng rng(17);
    wall.assign(kRooms * kCells, 0);
    target.resize(kRooms);
    for (int r = 0; r < kRooms; ++r) {
      for (int c = 0; c < kCells; ++c) {
        const int x = c % kDim, y = c / kDim;
        wall[r * kCells + c] = x == 0 || y == 0 || x == kDim - 1 || y == kDim - 1;
      }
      for (int k = 0; k < 2; ++k) wall[r * kCells + Interior(rng)] = 1;
      do target[r] = Interior(rng); while (wall[r * kCells + target[r]]);
    }
    // Every (room, agent, box) rendered once: wall, floor, target, box, agent colours.
    obs.assign(static_cast<size_t>(kRooms) * kCells * kCells * kObsBytes, 0);
    for (int r = 0; r < kRooms; ++r) {
      for (int a = 0; a < kCells; ++a) {
        for (int b = 0; b < kCells; ++b) {
          uint8_t* o = &obs[static_cast<size_t>(Index(r, a, b)) * kObsBytes];
          for (int c = 0; c < kCells; ++c) {
            uint8_t rgb[3] = {243, 248, 238};
            if (wall[r * kCells + c]) rgb[0] = rgb[1] = rgb[2] = 0;
            if (c == target[r]) rgb[0] = 254, rgb[1] = 126, rgb[2] = 125;
            if (c == b) rgb[0] = 142, rgb[1] = 121, rgb[2] = 56;
            if (c == a) rgb[0] = 160, rgb[1] = 212, rgb[2] = 56;
            std::memcpy(o + 3 * c, rgb, 3);
          }
        }
      }
    }
  }
  static int Interior(Rng& rng) {
    return static_cast<int>((1 + rng.Below(kDim - 2)) + kDim * (1 + rng.Below(kDim - 2)));
  }
  std::span<const uint8_t> Obs(int state) const {
    return {&obs[static_cast<size_t>(state) * kObsBytes], kObsBytes};
  }
  bool Free(int room, int c) const { return !wall[room * kCells + c]; }
};

struct Transition {
  int s, a, s2;
  bool terminal, last;  // last: the episode ends here (terminal or the 120-step limit)
};

// Random-action episodes: actions 0–3 move, 4–7 push (a box ahead moves when the cell behind it
// is free). The episode ends when the box reaches the target, or after kEpisodeSteps.
std::vector<Transition> MakeStream(const World& w, int64_t n, uint64_t seed) {
  static const int kStep[4] = {-kDim, kDim, -1, 1};
  Rng rng(seed);
  std::vector<Transition> out;
  out.reserve(n);
  while (static_cast<int64_t>(out.size()) < n) {
    const int room = static_cast<int>(rng.Below(kRooms));
    int agent, box;
    do agent = World::Interior(rng); while (!w.Free(room, agent));
    do box = World::Interior(rng);
    while (!w.Free(room, box) || box == agent || box == w.target[room]);
    for (int t = 0; t < kEpisodeSteps && static_cast<int64_t>(out.size()) < n; ++t) {
      const int a = static_cast<int>(rng.Below(8));
      const int s = World::Index(room, agent, box);
      const int ahead = agent + kStep[a % 4];
      if (ahead == box) {
        const int beyond = box + kStep[a % 4];
        if (a >= 4 && w.Free(room, beyond)) {
          box = beyond;
          agent = ahead;
        }
      } else if (w.Free(room, ahead)) {
        agent = ahead;
      }
      const bool terminal = box == w.target[room];
      const bool last = terminal || t == kEpisodeSteps - 1;
      out.push_back({s, a, World::Index(room, agent, box), terminal, last});
      if (terminal) break;
    }
  }
  out.back().last = true;
  return out;
}

const World& TheWorld() {
  static const World w;
  return w;
}

float RHat(int s, int a, int version) {
  return static_cast<float>(-0.1 + 0.05 * std::sin(0.37 * s + 1.3 * a + version));
}

// Inserts stream[from, to) (wrapping), calling EndEpisode at episode ends when `episodes`.
int64_t Feed(GraphMemory& g, const std::vector<Transition>& stream, int64_t from, int64_t count,
             Rng* episodes) {
  const World& w = TheWorld();
  int64_t i = from;
  for (int64_t k = 0; k < count; ++k, ++i) {
    const Transition& t = stream[i % stream.size()];
    g.Insert(w.Obs(t.s), t.a, RHat(t.s, t.a, 0), w.Obs(t.s2), t.terminal);
    if (episodes && t.last) g.EndEpisode(*episodes);
  }
  return i;
}

const std::vector<Transition>& TheStream() {
  static const std::vector<Transition> s = MakeStream(TheWorld(), 2'000'000, 5);
  return s;
}

// Insert at capacity: each insert adds or revisits a transition and evicts the oldest.
void BM_Insert(benchmark::State& state) {
  GraphMemoryConfig c;
  c.capacity = state.range(0);
  GraphMemory g(c);
  const auto& stream = TheStream();
  Rng rng(1);
  int64_t at = Feed(g, stream, 0, c.capacity, &rng);
  const World& w = TheWorld();
  for (auto _ : state) {
    const Transition& t = stream[at++ % stream.size()];
    g.Insert(w.Obs(t.s), t.a, -0.1f, w.Obs(t.s2), t.terminal);
  }
  state.SetItemsProcessed(state.iterations());
  const GraphMemoryStats st = g.Stats();
  state.counters["vertices"] = static_cast<double>(st.vertices);
  state.counters["edges"] = static_cast<double>(st.edges);
}
BENCHMARK(BM_Insert)->Arg(100'000)->Arg(1'000'000);

// One episode end on a full graph: its ~120 states in reverse order (+ top-up when shorter).
void BM_EndEpisode(benchmark::State& state) {
  GraphMemoryConfig c;
  c.capacity = state.range(0);
  GraphMemory g(c);
  const auto& stream = TheStream();
  Rng rng(2);
  int64_t at = Feed(g, stream, 0, c.capacity, &rng);
  const World& w = TheWorld();
  int64_t updates = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (;;) {
      const Transition& t = stream[at++ % stream.size()];
      g.Insert(w.Obs(t.s), t.a, -0.1f, w.Obs(t.s2), t.terminal);
      if (t.last) break;
    }
    state.ResumeTiming();
    const EpisodeUpdate u = g.EndEpisode(rng);
    updates += u.episode_updates + u.top_up_updates;
  }
  state.SetItemsProcessed(updates);  // vertex updates
  state.counters["updates/episode"] = static_cast<double>(updates) / state.iterations();
}
BENCHMARK(BM_EndEpisode)->Arg(1'000'000);

// Relabel every (s, a) of a 100k-transition graph, then sweep to the new fixed point.
void BM_RelabelSweep(benchmark::State& state) {
  GraphMemoryConfig c;
  c.capacity = 100'000;
  c.tolerance = 1e-6;
  GraphMemory g(c);
  const auto& stream = TheStream();
  Rng rng(3);
  Feed(g, stream, 0, c.capacity, &rng);
  g.Solve();
  int version = 0;
  SweepResult last;
  int64_t sweeps = 0;
  for (auto _ : state) {
    ++version;
    // The "reward model": a cheap function of the observation bytes and the action.
    last = g.Relabel([&](std::span<const uint8_t> obs, std::span<const int64_t> actions,
                         std::span<float> out) {
      for (size_t i = 0; i < actions.size(); ++i) {
        const uint8_t* o = obs.data() + i * kObsBytes;
        int key = 0;
        for (int k = 0; k < kObsBytes; k += 7) key = key * 31 + o[k];
        out[i] = RHat(key, static_cast<int>(actions[i]), version);
      }
    });
    sweeps += last.sweeps;
  }
  const GraphMemoryStats st = g.Stats();
  state.counters["sweeps"] = static_cast<double>(sweeps) / state.iterations();
  state.counters["converged"] = last.converged;
  state.counters["state_actions"] = static_cast<double>(st.state_actions);
  state.counters["edges"] = static_cast<double>(st.edges);
}
BENCHMARK(BM_RelabelSweep)->Unit(benchmark::kMillisecond)->Iterations(4);

// Memory of a full 1M-transition graph (allocated bytes, vector slack included).
void PrintMemory() {
  GraphMemory g;
  Rng rng(4);
  Feed(g, TheStream(), 0, 1'000'000, &rng);
  const GraphMemoryStats s = g.Stats();
  std::printf("\ngraph memory at 1M transitions (%s observations of %d bytes):\n",
              "Sokoban-like", kObsBytes);
  std::printf("  vertices %lld, state-actions %lld, edges %lld, transitions %lld\n",
              static_cast<long long>(s.vertices), static_cast<long long>(s.state_actions),
              static_cast<long long>(s.edges), static_cast<long long>(s.transitions));
  std::printf("  bytes per vertex        %7.1f (pool, observation arena, table, active list)\n",
              static_cast<double>(s.bytes_vertices) / s.vertices);
  std::printf("  bytes per state-action  %7.1f (pool, table)\n",
              static_cast<double>(s.bytes_state_actions) / s.state_actions);
  std::printf("  bytes per edge          %7.1f (pool, table)\n",
              static_cast<double>(s.bytes_edges) / s.edges);
  std::printf("  bytes per edge, all-in  %7.1f (state-actions and ring included)\n",
              static_cast<double>(s.bytes_edges + s.bytes_state_actions + s.bytes_ring) / s.edges);
  std::printf("  bytes per transition    %7.1f (everything / live transitions); total %.1f MB\n",
              static_cast<double>(s.bytes_used) / s.transitions, s.bytes_used / 1e6);
  std::printf("  empty-∂A bootstrap share %.4f\n", s.empty_bootstrap_share);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  PrintMemory();
  return 0;
}
