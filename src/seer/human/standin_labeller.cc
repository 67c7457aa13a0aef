// seer_standin_labeller: a scripted stand-in for the person at the label page (issue 20,
// results/human). It answers through the server's HTTP endpoints exactly as the page does, so
// every label passes through the login, the leases and the store's transactions:
//
//   seer_standin_labeller --url URL --store RUN_DIR/labels.sqlite [--teacher oracle] [--seed S]
//                         [--ties equal|first] [--pid PID] [--labels N] [--interval-ms MS]
//                         [--stop-file PATH]
//
//   1. logs in with the URL `seer label serve` printed (its token exchanged for the cookie);
//   2. polls GET /api/next; for the pair it is given, reads the two segments' true rewards from
//      the store (the trainer's segment records, which the page never shows: this is the only
//      thing a person has and the script lacks, their judgement) and labels the pair with one
//      of B-Pref's threshold-free teachers (oracle, noisy, myopic, mistake), draws from `seed`,
//      exact ties as the trainer's pref.ties (default equal);
//   3. POSTs the choice as the screen side ("left" when the preferred segment is shown on the
//      left, the pair's swap undone) with the page's Origin;
//   4. stops after N labels (--labels), when process PID has ended (--pid: the trainer), or when
//      the stop file exists. It prints one line per label and a summary.
//
// The thresholds of the skip and equal teachers come from the trainer's recent episodes, which
// the stand-in does not see, so those presets are refused.
#include <httplib.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <string>
#include <thread>

#include "seer/core/error.h"
#include "seer/core/rng.h"
#include "seer/human/human_teacher.h"
#include "seer/human/label_store.h"
#include "seer/pref/teacher.h"

namespace seer {
namespace {

using json = nlohmann::json;

struct Options {
  std::string url, store, teacher = "oracle", stop_file, ties = "equal";
  uint64_t seed = 1;
  long pid = 0;
  int64_t labels = 0;  // 0: no limit
  int interval_ms = 50;
};

[[noreturn]] void Usage(const std::string& why) {
  throw Error("seer_standin_labeller: " + why +
              "\nusage: seer_standin_labeller --url URL --store FILE [--teacher oracle|noisy|"
              "myopic|mistake] [--ties equal|first] [--seed S] [--pid PID] [--labels N] [--interval-ms MS] "
              "[--stop-file PATH]");
}

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) Usage("option " + k + " needs a value");
    const std::string v = argv[++i];
    try {
      if (k == "--url") o.url = v;
      else if (k == "--store") o.store = v;
      else if (k == "--teacher") o.teacher = v;
      else if (k == "--ties") o.ties = v;
      else if (k == "--seed") o.seed = std::stoull(v);
      else if (k == "--pid") o.pid = std::stol(v);
      else if (k == "--labels") o.labels = std::stoll(v);
      else if (k == "--interval-ms") o.interval_ms = std::stoi(v);
      else if (k == "--stop-file") o.stop_file = v;
      else Usage("unknown option " + k);
    } catch (const std::logic_error&) {
      Usage("option " + k + ": '" + v + "' is not a number");
    }
  }
  if (o.url.empty() || o.store.empty()) Usage("--url and --store are required");
  if (o.ties != "equal" && o.ties != "first") Usage("--ties must be equal or first");
  if (o.labels < 0 || o.interval_ms < 1) Usage("--labels must be ≥ 0 and --interval-ms ≥ 1");
  return o;
}

bool Alive(long pid) { return pid <= 0 || kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM; }

int Run(const Options& o) {
  static const std::regex kUrl(R"(http://([0-9A-Za-z.\-]+):([0-9]{1,5})(/login\?token=[0-9a-f]{32}))");
  std::smatch m;
  if (!std::regex_match(o.url, m, kUrl)) Usage("--url '" + o.url + "' is not a login URL");
  const std::string host = m[1], port = m[2], login = m[3];
  TeacherConfig tc = TeacherPreset(o.teacher);
  tc.ties_equal = o.ties == "equal";  // as the trainer's pref.ties
  if (tc.eps_skip > 0 || tc.eps_equal > 0) {
    Usage("--teacher " + o.teacher + " needs thresholds from the trainer's episodes");
  }
  const ScriptedTeacher teacher(tc);
  Rng rng(o.seed);
  const LabelStore store = LabelStore::Open(o.store);

  httplib::Client http(host, std::stoi(port));
  http.set_connection_timeout(5);
  http.set_read_timeout(30);
  const std::string origin = "http://" + host + ":" + port;

  // Log in: the token for the session cookie.
  auto r = http.Get(login);
  if (!r || (r->status != 303 && r->status != 200) || !r->has_header("Set-Cookie")) {
    throw Error("seer_standin_labeller: login at " + o.url + " failed");
  }
  const std::string set_cookie = r->get_header_value("Set-Cookie");
  const httplib::Headers headers = {{"Cookie", set_cookie.substr(0, set_cookie.find(';'))}};
  httplib::Headers post_headers = headers;
  post_headers.emplace("Origin", origin);

  int64_t answered = 0, by_choice[4] = {0, 0, 0, 0};
  const auto done = [&] {
    return (o.labels > 0 && answered >= o.labels) || !Alive(o.pid) ||
           (!o.stop_file.empty() && std::filesystem::exists(o.stop_file));
  };
  while (!done()) {
    r = http.Get("/api/next", headers);
    if (!r) throw Error("seer_standin_labeller: the server at " + origin + " is gone");
    if (r->status == 429) {  // the page's own rate limit: back off
      std::this_thread::sleep_for(std::chrono::milliseconds(10 * o.interval_ms));
      continue;
    }
    if (r->status != 200) {
      throw Error("seer_standin_labeller: GET /api/next answered " + std::to_string(r->status) +
                  ": " + r->body);
    }
    const json next = json::parse(r->body);
    if (next["pairs"].empty()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(o.interval_ms));
      continue;
    }
    const int64_t pair_id = next["pairs"][0]["pair_id"].get<int64_t>();
    const auto pair = store.Pair(pair_id);
    const auto d1 = store.PairSegmentData(pair_id, false), d2 = store.PairSegmentData(pair_id, true);
    if (!pair || !d1 || !d2) {
      throw Error("seer_standin_labeller: pair " + std::to_string(pair_id) +
                  " has no segment records in " + o.store);
    }
    const std::string what = o.store + ": pair " + std::to_string(pair_id);
    const SegmentPair segments{DecodeSegment(*d1, what), DecodeSegment(*d2, what)};
    const Label label = teacher.LabelOne(segments, rng);
    // The screen side of the preferred segment: segment 2 is on the left when swapped.
    const bool swapped = pair->spec.swapped;
    const char* choice = label == Label::kEqual  ? "equal"
                         : label == Label::kSkip ? "skip"
                         : (label == Label::kFirst) != swapped ? "left"
                                                               : "right";
    const json body = {{"pair_id", pair_id}, {"choice", choice}};
    r = http.Post("/api/label", post_headers, body.dump(), "application/json");
    if (!r) throw Error("seer_standin_labeller: the server at " + origin + " is gone");
    if (r->status == 409) continue;  // the session closed meanwhile, or another login took it
    if (r->status != 200) {
      throw Error("seer_standin_labeller: POST /api/label answered " + std::to_string(r->status) +
                  ": " + r->body);
    }
    ++answered;
    ++by_choice[static_cast<int>(label)];
    std::printf("pair %ld: %s (%s)\n", static_cast<long>(pair_id), choice, LabelName(label));
    std::fflush(stdout);
  }
  std::printf("seer_standin_labeller: %ld answers (first %ld, second %ld, equal %ld, skip %ld)\n",
              static_cast<long>(answered), static_cast<long>(by_choice[0]),
              static_cast<long>(by_choice[1]), static_cast<long>(by_choice[2]),
              static_cast<long>(by_choice[3]));
  return 0;
}

}  // namespace
}  // namespace seer

int main(int argc, char** argv) {
  try {
    return seer::Run(seer::Parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
