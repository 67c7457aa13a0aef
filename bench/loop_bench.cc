// Whole-loop cost of `seer train`, by window, as a training run spends it (one thread unless
// --threads=N; each figure the median of $SEER_BENCH_REPS repetitions, default 3).
//
// Discrete (sokoban-push-7x7-2, the paper's time-table task, discrete settings: batch 256, an
// update every 4 steps; and craft-strip, CraftEnv's 225 joint actions, seer and pebble-dqn; the
// methods of a window interleaved repetition by repetition):
// a short feedback schedule (40 labels in two sessions, done by step
// 3000) runs untimed, then the *steady* window, 8000 steps with no reward training, is timed for
// seer (DQN + graph Q̂ + KL), pebble-dqn (the same DQN, no Q̂) and pebble (SAC-discrete). seer and
// pebble-dqn do the same environment steps and DQN updates there: the difference is SEER's own
// work (graph inserts, lookups, the KL), the like-for-like overhead the paper's time table
// reports (+2.2% over PEBBLE on Push-7x7-2). surf and mrn (both on SAC-discrete, as pebble) are
// pebble there, so a second window, *feedback phase*, times steps 3000–11000 of a schedule that
// asks 200 labels in 10 sessions a thousand steps apart: eight sessions of reward training
// (SURF's pseudo-labels and crops; MRN's meta steps every 1000 steps, each relabeling the
// replay) with the steps between them.
//
// Continuous (dmc-cheetah-run, the cpu preset: SAC 256×2, batch 256, an update per step), three
// windows, each named for what it holds: *unsupervised* (steps 1000–4999: kNN state-entropy
// reward, no Q_ξ, no KL), *first session* (steps 4999–5001: the first feedback session with
// reward training, relabel, PEBBLE's critic reset and its 100 updates, then two steps), and
// *steady* (steps 5001–7001: r̂, and for seer Q_ξ/V_ξ + KL; for mrn two meta steps, at 6000 and
// 7000). The windows run as resumed segments
// of one run (checkpoint loading is outside the timers). For seer, the output also counts the
// arithmetic SEER adds per step (the Q_ξ/V_ξ update and the KL term's Q_ξ passes) in FLOP, so its
// measured overhead can be set against what it must cost.
//
// Threads (BM_Threads): whole windows at threads=1 and threads=2 on cheetah at both widths and
// on Sokoban, the guard that a second thread is never slower (issue 17).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

#include "bench_common.h"
#include "seer/core/process.h"
#include "seer/nn/runtime.h"
#include "seer/train/trainer.h"

namespace {

namespace fs = std::filesystem;

// Seconds per 1000 steps of each timed window, per method, one value per repetition.
std::map<std::string, std::map<std::string, std::vector<double>>> g_seconds;

// Runs a new run to `stops[0]` untimed, then resumes it through each later stop, timing each
// segment; returns the segments' seconds.
std::vector<double> Segments(const std::vector<std::string>& overrides,
                             const std::vector<int64_t>& stops, const std::string& tag,
                             int threads = 0) {
  const fs::path root = fs::temp_directory_path() / ("seer_loop_bench_" + tag);
  fs::remove_all(root);
  std::vector<std::string> o = overrides;
  const std::string common[] = {"runs_dir=" + root.string(), "name=r",
                                "train.progress_seconds=86400",
                                "threads=" + std::to_string(threads > 0 ? threads : seer::bench::Threads())};
  o.insert(o.end(), std::begin(common), std::end(common));
  std::string yaml;
  const seer::RunConfig c = seer::ComposeRunConfig(std::string(SEER_CONFIG_DIR), o, &yaml);
  seer::SetThreads(c.threads);  // as `seer train` does
  seer::RunDir dir = seer::RunDir::Create(c.runs_dir, c.task, c.method, c.name);
  const std::string path = dir.path();
  {
    seer::Trainer t(c, std::move(dir), yaml);
    t.set_stop_at_step(stops[0]);
    t.Run();
  }
  std::vector<double> seconds;
  for (size_t i = 1; i < stops.size(); ++i) {
    auto r = seer::Trainer::Resume(seer::RunDir::Open(path), std::nullopt);
    r->set_stop_at_step(stops[i]);
    const auto t0 = std::chrono::steady_clock::now();
    r->Run();
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  fs::remove_all(root);
  return seconds;
}

// Runs `segment(method)` (which returns its timed seconds) for every method in every repetition,
// interleaved: repetition r starts with method r mod n, so that a change of the machine's load
// falls on all of them alike. Returns the total seconds.
template <class Segment>
double Interleaved(const std::vector<std::string>& methods, Segment segment) {
  double total = 0;
  for (int rep = 0; rep < seer::bench::Reps(); ++rep) {
    for (size_t k = 0; k < methods.size(); ++k) {
      total += segment(methods[(k + rep) % methods.size()]);
    }
  }
  return total;
}

void BM_DiscreteSteady(benchmark::State& state, const std::string& task,
                       const std::vector<std::string>& methods) {
  for (auto _ : state) {
    state.SetIterationTime(Interleaved(methods, [&](const std::string& method) {
      const auto s =
          Segments({"task=" + task, "method=" + method, "train.steps=100000",
                    "train.eval_every=1000000", "train.replay_capacity=100000", "pref.budget=40",
                    "pref.sessions=2", "pref.feedback_every=1000", "pref.reward_epochs=20"},
                   {4000, 12000}, "discrete");
      g_seconds[task + " steady (8000 steps, no reward training)"][method].push_back(s[0] / 8.0);
      return s[0];
    }));
  }
}
void BM_SokobanSteady(benchmark::State& state) {
  BM_DiscreteSteady(state, "sokoban-push-7x7-2", {"seer", "pebble-dqn", "pebble"});
}
BENCHMARK(BM_SokobanSteady)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

// CraftEnv's strip task with joint control (225 actions): SEER's KL runs over 225 logits a
// state, so its share of the step is largest here.
void BM_CraftSteady(benchmark::State& state) {
  BM_DiscreteSteady(state, "craft-strip", {"seer", "pebble-dqn"});
}
BENCHMARK(BM_CraftSteady)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

void BM_SokobanFeedback(benchmark::State& state) {
  const std::vector<std::string> methods = {"pebble", "pebble-dqn", "seer", "surf", "mrn"};
  for (auto _ : state) {
    state.SetIterationTime(Interleaved(methods, [&](const std::string& method) {
      const auto s = Segments({"task=sokoban-push-7x7-2", "method=" + method, "train.steps=100000",
                               "train.eval_every=1000000", "train.replay_capacity=100000",
                               "pref.budget=200", "pref.sessions=10", "pref.feedback_every=1000"},
                              {3000, 11000}, "sokoban_feedback");
      g_seconds["sokoban-push-7x7-2 feedback phase (steps 3000-11000, 8 sessions)"][method]
          .push_back(s[0] / 8.0);
      return s[0];
    }));
  }
}
BENCHMARK(BM_SokobanFeedback)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

void BM_ContinuousWindows(benchmark::State& state) {
  const std::vector<std::string> methods = {"pebble", "seer", "surf", "mrn"};
  for (auto _ : state) {
    state.SetIterationTime(Interleaved(methods, [&](const std::string& method) {
      const auto s = Segments(
          {"task=dmc-cheetah-run", "method=" + method, "train.steps=100000",
           "train.unsup_steps=4000", "train.eval_every=1000000", "pref.feedback_every=100000"},
          {1000, 4999, 5001, 7001}, "cheetah");
      g_seconds["dmc-cheetah-run unsupervised (steps 1000-4999)"][method].push_back(s[0] / 3.999);
      g_seconds["dmc-cheetah-run first session (4999-5001), s per session"][method].push_back(s[1]);
      g_seconds["dmc-cheetah-run steady (5001-7001)"][method].push_back(s[2] / 2.0);
      return s[0] + s[1] + s[2];
    }));
  }
}
BENCHMARK(BM_ContinuousWindows)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

// The paper's training-time table (issue 21): the cost of a whole run of pebble, pebble-dqn,
// surf, mrn and seer on Push-7x7-2 and cheetah run, as ratios to pebble. Each method trains
// through the task's whole feedback schedule here, every session timed on its own (so SURF's
// late sessions, whose reward training grows with the labels, are in), the stretches between
// sessions timed (MRN's meta steps come there, one per 1000 steps while the budget lasts), and
// 1000 steps after the last session (the rest of the run's rate). A run's cost is then
//   before-rate × before-steps + Σ sessions + between-rate × between-steps + after-rate ×
//   after-steps
// at the protocol's step counts (results/sokoban-1m and results/baselines):
//   - Push-7x7-2: 1000 labels in 10 sessions at steps 1000, 3000, …, 19000 (the real schedule,
//     run as is), 1M steps. SURF's sessions run at pref.reward_epochs 8 instead of 200 and are
//     scaled by 200 / 8: its reward training is ceil(reward_epochs × labels / 128) equal
//     minibatch steps (surf.md item 4), and the real ones would take ≈ 3.5 hours.
//   - cheetah run: 100 labels in 10 sessions, here every 2000 steps from step 2500 (unsupervised
//     1000–2499) instead of every 8000 from 10,000; the protocol's 100k steps are 9000
//     unsupervised, 72,000 between sessions and 18,000 after them. Sessions at odd multiples of
//     500 leave MRN's meta steps (every 1000 steps) between them at the protocol's density. The
//     replay holds fewer transitions here than at the protocol's late sessions (a relabel's cost
//     grows with it).
struct CostParts {
  double before = 0, between = 0, after = 0;  // seconds per 1000 steps
  std::vector<double> sessions;               // seconds each (SURF's scaled, see above)
};
std::map<std::string, std::map<std::string, CostParts>> g_cost;

struct CostSchedule {
  std::string task;
  std::vector<std::string> overrides;
  int64_t start, first, every;  // the first stop (untimed run to it), the first session, period
  int sessions;
  std::vector<std::string> methods;
  double surf_scale;  // SURF's sessions × this (its pref.reward_epochs set accordingly)
  std::string surf_epochs;
};

void CostTable(benchmark::State& state, const CostSchedule& c) {
  for (auto _ : state) {
    state.SetIterationTime(Interleaved(c.methods, [&](const std::string& method) {
      std::vector<std::string> o = c.overrides;
      o.push_back("task=" + c.task);
      o.push_back("method=" + method);
      if (method == "surf" && !c.surf_epochs.empty()) o.push_back(c.surf_epochs);
      // Stops: the start, before the first session, then around each session and up to the
      // next, then 1000 steps after the last.
      std::vector<int64_t> stops = {c.start};
      if (c.first - 1 > c.start) stops.push_back(c.first - 1);
      for (int k = 0; k < c.sessions; ++k) {
        const int64_t at = c.first + k * c.every;
        stops.push_back(at + 1);
        stops.push_back(k + 1 < c.sessions ? at + c.every - 1 : at + 1001);
      }
      const auto seg = Segments(o, stops, "cost");
      CostParts parts;
      size_t i = 0;
      double between = 0;
      int64_t between_steps = 0;
      if (c.first - 1 > c.start) {
        parts.before = seg[i++] / ((c.first - 1 - c.start) / 1000.0);
      }
      for (int k = 0; k < c.sessions; ++k) {
        parts.sessions.push_back(seg[i++] * (method == "surf" ? c.surf_scale : 1.0));
        if (k + 1 < c.sessions) {
          between += seg[i++];
          between_steps += c.every - 2;
        } else {
          parts.after = seg[i++];
        }
      }
      parts.between = between_steps > 0 ? between / (between_steps / 1000.0) : 0;
      g_cost[c.task][method] = parts;
      double total = 0;
      for (double x : seg) total += x;
      return total;
    }));
  }
}

void BM_CostTableSokoban(benchmark::State& state) {
  CostTable(state,
            {"sokoban-push-7x7-2",
             {"train.steps=1000000", "train.eval_every=10000000", "train.replay_capacity=100000"},
             /*start=*/999,
             /*first=*/1000,
             /*every=*/2000,
             /*sessions=*/10,
             {"pebble", "pebble-dqn", "seer", "surf", "mrn"},
             200.0 / 8.0,
             "pref.reward_epochs=8"});
}
BENCHMARK(BM_CostTableSokoban)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

void BM_CostTableCheetah(benchmark::State& state) {
  CostTable(state, {"dmc-cheetah-run",
                    {"train.steps=100000", "train.unsup_steps=1500", "train.eval_every=10000000",
                     "pref.budget=100", "pref.sessions=10", "pref.feedback_every=2000"},
                    /*start=*/1000,
                    /*first=*/2500,
                    /*every=*/2000,
                    /*sessions=*/10,
                    {"pebble", "seer", "surf", "mrn"},
                    1.0,
                    ""});
}
BENCHMARK(BM_CostTableCheetah)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

// Whole `seer train` windows at threads=1 and threads=2, interleaved, $SEER_BENCH_REPS
// repetitions (5 or more for a reliable median): cheetah run with SAC at the cpu preset (256×2,
// batch 256; 1000 updated steps) and the paper's (1024×2, batch 1024 as B_Pref's; 100 updated steps), and
// seer on Push-7x7-2 (the paper's network; 4000 steps with DQN updates, graph and KL, no reward
// training). The guard: 2 threads never slower than 1 (the 2-thread median within the 1-thread
// repetitions' range).
std::map<std::string, std::map<int, std::vector<double>>> g_thread_seconds;

void BM_Threads(benchmark::State& state) {
  struct Case {
    std::string name;
    std::vector<std::string> overrides;
    std::vector<int64_t> stops;
  };
  const std::vector<Case> cases = {
      {"dmc-cheetah-run sac, cpu preset (256x2), 1000 updated steps",
       {"task=dmc-cheetah-run", "method=sac", "train.steps=100000", "train.eval_every=1000000"},
       {1000, 2000}},
      {"dmc-cheetah-run sac, paper preset (1024x2), 100 updated steps",
       {"task=dmc-cheetah-run", "method=sac", "agent.preset=paper", "agent.batch=1024", "train.steps=100000",
        "train.eval_every=1000000"},
       {1000, 1100}},
      {"sokoban-push-7x7-2 seer, 4000 steps after its labels",
       {"task=sokoban-push-7x7-2", "method=seer", "train.steps=100000", "train.eval_every=1000000",
        "train.replay_capacity=100000", "pref.budget=40", "pref.sessions=2",
        "pref.feedback_every=1000", "pref.reward_epochs=20"},
       {4000, 8000}},
  };
  for (auto _ : state) {
    double total = 0;
    for (const auto& c : cases) {
      total += Interleaved({"1", "2"}, [&](const std::string& t) {
        const int threads = std::stoi(t);
        const double s = Segments(c.overrides, c.stops, "threads", threads)[0];
        g_thread_seconds[c.name][threads].push_back(s);
        return s;
      });
    }
    state.SetIterationTime(total);
  }
}
BENCHMARK(BM_Threads)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

int main(int argc, char** argv) {
  seer::bench::StartBench(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  std::printf("\nseconds per 1000 steps, median of %d repetitions, %d thread(s):\n",
              seer::bench::Reps(), seer::bench::Threads());
  for (const auto& [window, methods] : g_seconds) {
    std::printf("%s:\n", window.c_str());
    const double pebble = methods.count("pebble") ? seer::bench::Median(methods.at("pebble")) : 0;
    const double dqn =
        methods.count("pebble-dqn") ? seer::bench::Median(methods.at("pebble-dqn")) : 0;
    for (const auto& [m, v] : methods) {
      const double s = seer::bench::Median(v);
      std::printf("  %-11s %8.3f", m.c_str(), s);
      if (pebble > 0 && m != "pebble") std::printf("   %+6.1f%% vs pebble", 100 * (s / pebble - 1));
      if (dqn > 0 && m == "seer") std::printf("   %+6.1f%% vs pebble-dqn", 100 * (s / dqn - 1));
      std::printf("\n");
    }
  }
  // The whole-run projection of each CostTable task (protocol step counts above).
  struct Protocol {
    double before, between, after;  // steps
    const char* what;
  };
  const std::map<std::string, Protocol> protocols = {
      {"sokoban-push-7x7-2", {0, 18000, 981000, "1M steps, 1000 labels, sessions 1000..19000"}},
      {"dmc-cheetah-run", {9000, 72000, 18000, "100k steps, 100 labels, sessions 10k..82k"}}};
  for (const auto& [task, methods] : g_cost) {
    const Protocol& p = protocols.at(task);
    std::printf("\nwhole-run cost, %s (%s), one thread, the last of %d repetition(s):\n",
                task.c_str(), p.what, seer::bench::Reps());
    std::printf("  %-11s %10s %10s %12s %12s %12s %12s %10s\n", "method", "s/1k steps", "vs pebble",
                "sessions s", "first, last", "between s/1k", "after s/1k", "before s/1k");
    std::map<std::string, double> per_k, sessions_of;
    for (const auto& [m, c] : methods) {
      double& sessions = sessions_of[m];
      for (double x : c.sessions) sessions += x;
      const double total = c.before * p.before / 1000 + sessions + c.between * p.between / 1000 +
                           c.after * p.after / 1000;
      per_k[m] = total / ((p.before + p.between + p.after) / 1000);
    }
    for (const auto& [m, c] : methods) {
      const double sessions = sessions_of[m];
      std::printf("  %-11s %10.3f", m.c_str(), per_k[m]);
      if (per_k.count("pebble") && m != "pebble") {
        std::printf(" %+9.1f%%", 100 * (per_k[m] / per_k["pebble"] - 1));
      } else {
        std::printf(" %10s", "");
      }
      std::printf(" %12.1f %5.1f, %5.1f %12.3f %12.3f %10.3f\n", sessions, c.sessions.front(),
                  c.sessions.back(), c.between, c.after, c.before);
    }
  }
  if (!g_thread_seconds.empty()) {
    std::printf("\nthreads=2 against threads=1, whole windows, medians of %d interleaved repetitions:\n",
                seer::bench::Reps());
    for (const auto& [name, by] : g_thread_seconds) {
      // Slower means: the 2-thread median above every 1-thread repetition (equal work differs by
      // the machine's noise alone, which the 1-thread repetitions' range shows).
      const double t1 = seer::bench::Median(by.at(1)), t2 = seer::bench::Median(by.at(2));
      const double t1_max = *std::max_element(by.at(1).begin(), by.at(1).end());
      std::printf("  %-64s 1 thread %8.2f s (max %.2f), 2 threads %8.2f s, ratio %.3f (%s)\n",
                  name.c_str(), t1, t1_max, t2, t2 / t1,
                  t2 <= t1_max ? "2 threads not slower" : "SLOWER with 2 threads");
    }
  }
  // The arithmetic SEER adds per continuous step at the cpu preset (an update per step).
  const int64_t h = 256, batch = 256;
  const double q_xi = 2.0 * seer::bench::CriticUpdateMacsPerRow(h) * batch;
  const double kl = 2.0 * seer::bench::KlTermMacsPerRow(h) * batch;
  const double sac = 2.0 * seer::bench::SacUpdateMacsPerRow(h) * batch;
  std::printf(
      "\nSEER's added arithmetic per continuous step (256x2, batch 256): Q_xi/V_xi update "
      "%.3f GFLOP + KL term %.3f GFLOP = %+.1f%% of SAC's update (%.3f GFLOP)\n",
      q_xi / 1e9, kl / 1e9, 100 * (q_xi + kl) / sac, sac / 1e9);
  return 0;
}
