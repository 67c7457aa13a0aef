// seer_label_fixture: synthetic feedback sessions for the label page and its browser test.
//
//   seer_label_fixture publish STORE --pairs N [--seed S] [--frames F] [--size W] [--task T]
//                              [--gold G]
//       closes the open session (if any) and publishes a new one of N pairs; appends each pair's
//       hidden quality to STORE.truth.jsonl (what a scripted rule should prefer). With --task,
//       the frames are the task's own (random actions from episode seeds S, S+1, …; used for
//       the docs' screenshot), not the synthetic ones below. With --gold, G more pairs repeat
//       the first G decisive answers of earlier sessions (gold pairs, with a fresh swap)
//   seer_label_fixture dump STORE
//       prints the active labels, the retraction count and the sessions as JSON
//   seer_label_fixture answer STORE [--delay-ms D] [--seconds S]
//       a scripted person at the store (the kill campaign's, scripts/human_kill_campaign.sh):
//       answers the open session's pairs one every D ms (every 7th pair id skipped, else left
//       for even ids, right for odd ones) for S seconds (0: until killed)
//   seer_label_fixture label serve RUN_DIR [--port N] [--rate R] [--instruction TEXT]
//       the same server as `seer label serve` (LabelServeCommand), without linking the trainer
//
// Frame k of a segment of quality q: a grey field of brightness 40 + 160·q (the rule compares
// the bottom-right pixel), a yellow square moving one column per frame, and the frame number
// in the red channel of the 2×2 top-left block (10·k), so a test can read which frame is shown.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>

#include "seer/core/error.h"
#include "seer/core/rng.h"
#include "seer/envs/registry.h"
#include "seer/human/clip.h"
#include "seer/human/label_store.h"
#include "seer/human/serve_command.h"

namespace seer {
namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Image Frame(int size, int k, double quality) {
  Image im(size, size);
  const uint8_t grey = static_cast<uint8_t>(40 + 160 * quality);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      uint8_t* p = im.pixel(x, y);
      p[0] = p[1] = p[2] = grey;
    }
  }
  const int sq = std::max(2, size / 6), x0 = (k * 2) % (size - sq), y0 = size / 3;
  for (int y = y0; y < y0 + sq; ++y) {
    for (int x = x0; x < x0 + sq; ++x) {
      uint8_t* p = im.pixel(x, y);
      p[0] = 255, p[1] = 220, p[2] = 0;
    }
  }
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 2; ++x) {
      uint8_t* p = im.pixel(x, y);
      p[0] = static_cast<uint8_t>(10 * k), p[1] = 0, p[2] = 0;
    }
  }
  return im;
}

Clip Segment(int size, int frames, double quality) {
  std::vector<Image> v;
  for (int k = 0; k < frames; ++k) v.push_back(Frame(size, k, quality));
  return MakeClip(v);
}

// A task's own frames: an episode from `seed` under uniformly random actions.
Clip TaskSegment(const std::string& task, uint64_t seed, int frames, int size) {
  auto env = MakeEnv(task);
  env->Reset(seed);
  Rng rng(seed);
  std::vector<Image> v;
  std::vector<float> values;
  for (int k = 0; k < frames; ++k) {
    v.push_back(env->Render(size, size));
    Action a;
    if (const auto* d = std::get_if<Discrete>(&env->spec().action)) {
      a = Action::Discrete(static_cast<int64_t>(rng.Below(static_cast<uint64_t>(d->n()))));
    } else {
      const auto& box = std::get<Box>(env->spec().action);
      values.assign(static_cast<size_t>(box.size()), 0.f);
      for (auto& x : values) x = static_cast<float>(rng.Below(2001)) / 1000.f - 1.f;
      a = Action::Continuous(values);
    }
    if (env->Step(a).done()) env->Reset();
  }
  return MakeClip(v);
}

int Publish(const std::string& path, int pairs, uint32_t seed, int frames, int size,
            const std::string& task, int gold) {
  SEER_CHECK(frames >= 1 && (frames <= 25 || !task.empty())) << "--frames must be in [1, 25]";
  LabelStore store = LabelStore::Open(path);
  if (auto open = store.OpenSession()) store.CloseSession(*open, Now());
  std::mt19937 rng(seed);
  std::vector<PairSpec> specs;
  std::vector<std::pair<double, double>> truth;
  const int64_t base = static_cast<int64_t>(store.Sessions().size()) * 1000;
  for (int i = 0; i < pairs; ++i) {
    // Qualities on a coarse grid, so that some pairs tie (the rule answers "equal").
    const double q1 = (rng() % 5) / 4.0, q2 = (rng() % 5) / 4.0;
    PairSpec p;
    p.first = {base + 2 * i, 0, frames};
    p.second = {base + 2 * i + 1, 0, frames};
    p.swapped = rng() % 2 == 1;
    p.model_p = q1 > q2 ? 0.8 : 0.3;
    p.first_clip = task.empty() ? Segment(size, frames, q1)
                                : TaskSegment(task, seed + 2 * i, frames, size);
    p.second_clip = task.empty() ? Segment(size, frames, q2)
                                 : TaskSegment(task, seed + 2 * i + 1, frames, size);
    specs.push_back(std::move(p));
    truth.emplace_back(q1, q2);
  }
  // Gold pairs: the earlier pair's segments, clips, model probability and hidden quality.
  if (gold > 0) {
    std::map<int64_t, std::pair<double, double>> known;
    std::ifstream in(path + ".truth.jsonl");
    for (std::string line; std::getline(in, line);) {
      const auto j = nlohmann::json::parse(line);
      known[j["pair_id"].get<int64_t>()] = {j["q_first"].get<double>(), j["q_second"].get<double>()};
    }
    int added = 0;
    for (const auto& r : store.AllLabels()) {
      if (added == gold) break;
      if (r.pair.spec.gold_of || r.label.preference == Preference::kSkip) continue;
      PairSpec g = r.pair.spec;
      g.gold_of = r.pair.id;
      g.swapped = rng() % 2 == 1;
      g.first_clip = store.PairClip(r.pair.id, false);
      g.second_clip = store.PairClip(r.pair.id, true);
      specs.push_back(std::move(g));
      truth.push_back(known.at(r.pair.id));
      ++added;
    }
    SEER_CHECK(added == gold) << "--gold " << gold << ": only " << added << " earlier answers";
  }
  const int64_t session = store.PublishSession(0, specs, Now());
  std::ofstream out(path + ".truth.jsonl", std::ios::app);
  const auto stored = store.SessionPairs(session);
  for (size_t i = 0; i < stored.size(); ++i) {
    out << nlohmann::json{{"pair_id", stored[i].id},
                          {"q_first", truth[i].first},
                          {"q_second", truth[i].second}}
                  .dump()
        << "\n";
  }
  std::printf("published session %lld with %d pairs\n", static_cast<long long>(session), pairs);
  return 0;
}

int Dump(const std::string& path) {
  LabelStore store = LabelStore::Open(path);
  nlohmann::json labels = nlohmann::json::array();
  for (const auto& r : store.AllLabels()) {
    labels.push_back({{"pair_id", r.pair.id},
                      {"session_id", r.pair.session_id},
                      {"labeller", r.label.labeller},
                      {"choice", ToString(r.label.choice)},
                      {"preference", ToString(r.label.preference)},
                      {"swapped", r.pair.spec.swapped},
                      {"gold_of", r.pair.spec.gold_of ? *r.pair.spec.gold_of : 0}});
  }
  const auto c = store.CountLabels();
  nlohmann::json out = {{"labels", labels},
                        {"retractions", c.retractions},
                        {"sessions", store.Sessions().size()}};
  std::printf("%s\n", out.dump().c_str());
  return 0;
}

int Answer(const std::string& path, int delay_ms, int seconds) {
  LabelStore store = LabelStore::Open(path);
  const auto start = std::chrono::steady_clock::now();
  int64_t answered = 0;
  while (seconds <= 0 || std::chrono::steady_clock::now() - start < std::chrono::seconds(seconds)) {
    const auto open = store.OpenSession();
    const auto pair = open ? store.NextUnlabelled(*open) : std::nullopt;
    if (pair) {
      const ScreenChoice c = pair->id % 7 == 0   ? ScreenChoice::kSkip
                             : pair->id % 2 == 0 ? ScreenChoice::kLeft
                                                 : ScreenChoice::kRight;
      const double now = std::chrono::duration<double>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count();
      if (store.AddLabel(pair->id, "web-fixture", c, now, now) == StoreResult::kOk) ++answered;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(pair ? delay_ms : 20));
  }
  std::printf("%ld answers\n", answered);
  return 0;
}

int Main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: seer_label_fixture publish|dump STORE [options]\n");
    return 2;
  }
  const std::string cmd = argv[1], path = argv[2];
  if (cmd == "label" && path == "serve" && argc >= 4) {
    LabelServerOptions o;
    for (int i = 4; i + 1 < argc; i += 2) {
      const std::string k = argv[i], v = argv[i + 1];
      if (k == "--port") o.port = std::stoi(v);
      else if (k == "--rate") o.rate_per_s = std::stod(v);
      else if (k == "--instruction") o.instruction = v;
      else throw Error("unknown option '" + k + "'");
    }
    return LabelServeCommand(argv[3], o);
  }
  int pairs = 10, frames = 20, size = 32, delay_ms = 50, seconds = 0, gold = 0;
  uint32_t seed = 1;
  std::string task;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--task") {
      task = argv[i + 1];
      continue;
    }
    const int v = std::stoi(argv[i + 1]);
    if (k == "--pairs") pairs = v;
    else if (k == "--frames") frames = v;
    else if (k == "--size") size = v;
    else if (k == "--seed") seed = static_cast<uint32_t>(v);
    else if (k == "--delay-ms") delay_ms = v;
    else if (k == "--seconds") seconds = v;
    else if (k == "--gold") gold = v;
    else throw Error("unknown option '" + k + "'");
  }
  if (cmd == "publish") return Publish(path, pairs, seed, frames, size, task, gold);
  if (cmd == "dump") return Dump(path);
  if (cmd == "answer") return Answer(path, delay_ms, seconds);
  throw Error("unknown command '" + cmd + "'");
}

}  // namespace
}  // namespace seer

int main(int argc, char** argv) {
  try {
    return seer::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seer_label_fixture: %s\n", e.what());
    return 2;
  }
}
