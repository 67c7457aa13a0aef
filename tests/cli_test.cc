// CLI smoke tests: run the `seer` binary and check its output, exit codes and files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <string>

#include "seer/core/csv.h"
#include "seer/core/fs.h"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code = -1;
  std::string out;  // stdout and stderr together
};

Result RunSeer(const std::string& args) {
  const std::string cmd = std::string(SEER_BINARY) + " " + args + " 2>&1";
  Result r;
  std::FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

fs::path Temp(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / "seer_cli_test" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

TEST(Cli, EnvListShowsAllSokobanTasks) {
  const Result r = RunSeer("env list");
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* t : {"sokoban-push-5x5-1", "sokoban-push-5x5-2", "sokoban-push-6x6-1",
                        "sokoban-push-6x6-2", "sokoban-push-7x7-1", "sokoban-push-7x7-2"}) {
    EXPECT_NE(r.out.find(t), std::string::npos) << t;
  }
}

TEST(Cli, EnvShowPrintsRoomAndWritesPng) {
  const fs::path dir = Temp("show");
  const Result r = RunSeer("env show --task sokoban-push-5x5-1 --seed 3 --png " + (dir / "r.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  // Five rows of the room in text notation, with one player and one box.
  int rows = 0, players = 0, boxes = 0;
  size_t pos = r.out.find('\n') + 1;
  for (int i = 0; i < 5; ++i) {
    const size_t end = r.out.find('\n', pos);
    const std::string line = r.out.substr(pos, end - pos);
    EXPECT_EQ(line.size(), 5u) << line;
    rows++;
    for (char c : line) {
      players += c == '@' || c == '+';
      boxes += c == '$' || c == '*';
    }
    pos = end + 1;
  }
  EXPECT_EQ(rows, 5);
  EXPECT_EQ(players, 1);
  EXPECT_EQ(boxes, 1);
  EXPECT_TRUE(fs::exists(dir / "r.png"));
  EXPECT_GT(fs::file_size(dir / "r.png"), 100u);
  // The same seed shows the same room.
  EXPECT_EQ(RunSeer("env show --task sokoban-push-5x5-1 --seed 3").out.substr(0, pos),
            r.out.substr(0, pos));
}

TEST(Cli, EnvPlayAppliesLurd) {
  const Result r = RunSeer("env play --task sokoban-push-5x5-1 --seed 3 --actions lurd");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("steps 4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("solved no"), std::string::npos) << r.out;
  const Result bad = RunSeer("env play --task sokoban-push-5x5-1 --seed 3 --actions lux");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("error: "), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("'x'"), std::string::npos) << bad.out;
}

TEST(Cli, CraftEnvShowPlayAndPng) {
  const fs::path dir = Temp("craft");
  // `env show`: the top view, the cars and the design's progress, and the picture.
  const Result show =
      RunSeer("env show --task craft-strip --seed 4 --png " + (dir / "s.png").string());
  ASSERT_EQ(show.code, 0) << show.out;
  EXPECT_NE(show.out.find("car 0 at (1, 1, 1) yaw 0"), std::string::npos) << show.out;
  EXPECT_NE(show.out.find("car 1 at (1, 3, 1) yaw 0"), std::string::npos) << show.out;
  EXPECT_NE(show.out.find("diff 0 of 12"), std::string::npos) << show.out;
  ASSERT_TRUE(fs::exists(dir / "s.png"));
  EXPECT_GT(fs::file_size(dir / "s.png"), 100u);
  // `env play`: the strip built with one action per car per step, padded with stops to the
  // episode's 50 steps, is solved at its maximum return.
  std::string build = "dd LL dd DD aa ss aa LL dd dd DD";
  for (int t = 11; t < 50; ++t) build += " ..";
  const Result play = RunSeer("env play --task craft-strip --seed 4 --actions '" + build +
                              "' --png " + (dir / "p.png").string());
  ASSERT_EQ(play.code, 0) << play.out;
  EXPECT_NE(play.out.find("steps 50 | return 12.0 | solved yes"), std::string::npos) << play.out;
  EXPECT_NE(play.out.find("diff 12 of 12"), std::string::npos) << play.out;
  EXPECT_TRUE(fs::exists(dir / "p.png"));
  // Turns: one character per step; a bad character is named with its place.
  const Result turns = RunSeer("env play --task craft-strip-alternate --seed 4 --actions dd");
  ASSERT_EQ(turns.code, 0) << turns.out;
  EXPECT_NE(turns.out.find("car 0 at (2, 1, 1)"), std::string::npos) << turns.out;
  EXPECT_NE(turns.out.find("car 1 at (2, 3, 1)"), std::string::npos) << turns.out;
  EXPECT_NE(turns.out.find("steps 2 "), std::string::npos) << turns.out;
  const Result bad = RunSeer("env play --task craft-strip --seed 4 --actions 'dx'");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("'x' at position 2"), std::string::npos) << bad.out;
  const Result odd = RunSeer("env play --task craft-strip --seed 4 --actions 'd'");
  EXPECT_EQ(odd.code, 2);
  EXPECT_NE(odd.out.find("2 car actions per step"), std::string::npos) << odd.out;
}

TEST(Cli, UnknownTaskIsRejected) {
  const Result r = RunSeer("env show --task sokoban-push-5x5-9");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("error: unknown task 'sokoban-push-5x5-9' (did you mean "
                       "'sokoban-push-5x5-1'?)"),
            std::string::npos)
      << r.out;
}

TEST(Cli, UnknownConfigKeyMessage) {
  const Result r = RunSeer("train train.stesp=10");
  EXPECT_EQ(r.code, 2);
  // The whole message: the key, where it came from, the nearest key, then every valid key.
  const std::string head =
      "error: unknown config key 'train.stesp' (command line); did you mean 'train.steps'? "
      "valid keys: task, method, seed, threads, name, runs_dir, train.steps, train.seed_steps, ";
  EXPECT_EQ(r.out.substr(0, head.size()), head) << r.out;
  const std::string tail =
      ", surf.unlabeled_capacity, mrn.enabled, mrn.meta_steps, mrn.outer_weight\n";
  ASSERT_GE(r.out.size(), tail.size());
  EXPECT_EQ(r.out.substr(r.out.size() - tail.size()), tail) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
}

TEST(Cli, BadConfigValueMessages) {
  Result r = RunSeer("train threads=0");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "error: config key 'threads' (command line): 0 is out of range [1, 256]\n");
  r = RunSeer("train seed=abc");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "error: config key 'seed' (command line): expected an integer, got 'abc'\n");
  r = RunSeer("train oops");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "error: argument 'oops' is not of the form key=value\n");
}

TEST(Cli, PrintConfigShowsResolvedYaml) {
  const Result r = RunSeer("train --print-config seed=9 train.steps=123");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("seed: 9\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("train:\n  steps: 123\n"), std::string::npos) << r.out;
}

TEST(Cli, TrainWritesRunDirectoryAndResumes) {
  const fs::path root = Temp("train");
  const std::string common = "runs_dir=" + root.string() + " name=smoke seed=2 train.eval_every=500 train.eval_episodes=2";
  Result r = RunSeer("train " + common + " train.steps=1000");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("BLAS: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("threads: 1 (torch 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final evaluation return"), std::string::npos) << r.out;
  const fs::path dir = root / "sokoban-push-5x5-1" / "seer" / "smoke";
  for (const char* f : {"config.yaml", "train.csv", "eval.csv", "log.txt", "checkpoints/LATEST"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  // Not on a terminal: plain progress lines, no carriage returns.
  EXPECT_EQ(r.out.find('\r'), std::string::npos);
  // The same name again is refused; --resume extends the run.
  r = RunSeer("train " + common + " train.steps=1000");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("already exists"), std::string::npos) << r.out;
  r = RunSeer("train --resume " + dir.string() + " train.steps=2000");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("resumed from"), std::string::npos) << r.out;
  const auto eval = seer::ReadCsv((dir / "eval.csv").string());
  EXPECT_EQ(eval.rows.size(), 4u);
  r = RunSeer("train --resume " + dir.string() + " seed=3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("only train.steps may be given"), std::string::npos) << r.out;
  r = RunSeer("train --resume " + (root / "nope").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("is not a directory"), std::string::npos) << r.out;
}

// A run's actor save plays in `seer env video --actor` (results/human's clips); tasks of one body
// share it; another body's task is refused. The run's eval.csv measures the hind-legs predicate.
TEST(Cli, EnvVideoPlaysAnActorSave) {
  const fs::path root = Temp("actor_video");
  Result r = RunSeer("train task=dmc-cheetah-hind-legs method=sac seed=1 train.steps=1100 "
                     "train.seed_steps=1000 train.eval_every=1100 train.eval_episodes=1 "
                     "train.actor_every=1100 runs_dir=" + root.string() + " name=r");
  ASSERT_EQ(r.code, 0) << r.out;
  const fs::path run = root / "dmc-cheetah-hind-legs" / "sac" / "r";
  const auto eval = seer::ReadCsv((run / "eval.csv").string());
  EXPECT_EQ(eval.columns.back(), "on_hind_legs_fraction");
  const std::string actor = (run / "actors" / "step_1100.ckpt").string();
  ASSERT_TRUE(fs::exists(actor));
  auto video = [&](const std::string& task, const std::string& policy, const std::string& out) {
    return RunSeer("env video --task " + task + " " + policy + " --frames 12 --size 48 --out " +
                   (root / out).string());
  };
  r = video("dmc-cheetah-hind-legs", "--actor " + actor, "a.webp");
  ASSERT_EQ(r.code, 0) << r.out;
  r = video("dmc-cheetah-run", "--actor " + actor, "b.webp");
  ASSERT_EQ(r.code, 0) << r.out;
  r = video("dmc-cheetah-run", "--policy zero", "zero.webp");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string a = seer::ReadTextFile((root / "a.webp").string());
  EXPECT_EQ(a, seer::ReadTextFile((root / "b.webp").string()));  // one body, one policy
  EXPECT_NE(a, seer::ReadTextFile((root / "zero.webp").string()));  // the actor acts
  r = video("dmc-walker-walk", "--actor " + actor, "w.webp");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("whose sizes are not dmc-walker-walk's"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(root / "w.webp"));
}

// A discrete run's checkpoint plays in `seer env video --actor` too (its greedy policy), the same
// clip every time; a room of the same size shares it; another observation size is refused.
TEST(Cli, EnvVideoPlaysADiscreteRunsCheckpoint) {
  const fs::path root = Temp("dqn_video");
  Result r = RunSeer("train task=sokoban-push-5x5-1 method=dqn seed=1 train.steps=600 "
                     "train.seed_steps=500 train.eval_every=600 train.eval_episodes=1 runs_dir=" +
                     root.string() + " name=r");
  ASSERT_EQ(r.code, 0) << r.out;
  const fs::path run = root / "sokoban-push-5x5-1" / "dqn" / "r";
  const std::string latest = seer::ReadTextFile((run / "checkpoints" / "LATEST").string());
  const std::string ckpt = (run / "checkpoints" / latest.substr(0, latest.find('\n'))).string();
  ASSERT_TRUE(fs::exists(ckpt)) << ckpt;
  auto video = [&](const std::string& task, const std::string& out) {
    return RunSeer("env video --task " + task + " --actor " + ckpt +
                   " --frames 8 --size 40 --out " + (root / out).string());
  };
  r = video("sokoban-push-5x5-1", "a.webp");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("| return"), std::string::npos) << r.out;
  r = video("sokoban-push-5x5-1", "b.webp");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(seer::ReadTextFile((root / "a.webp").string()),
            seer::ReadTextFile((root / "b.webp").string()));
  r = video("sokoban-push-5x5-2", "c.webp");
  EXPECT_EQ(r.code, 0) << r.out;
  r = video("craft-strip-alternate", "d.webp");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("whose sizes are not craft-strip-alternate's"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(root / "d.webp"));
  // `env play --actor` prints the greedy episode step by step, the same every time.
  const std::string play = "env play --task sokoban-push-5x5-1 --seed 2 --actor " + ckpt;
  r = RunSeer(play);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("step 1: action "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| return"), std::string::npos) << r.out;
  EXPECT_EQ(RunSeer(play).out, r.out);
  r = RunSeer(play + " --actions lurd");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("give exactly one of them"), std::string::npos) << r.out;
}

TEST(Cli, ReportFinishedAtLeavesOutUnfinishedRuns) {
  // Two runs of one method, one stopped at step 10 of 20: with --finished-at 20 only the
  // finished one counts, and the other is named on stderr and in the report.
  const fs::path root = Temp("report");
  for (const auto& [name, rows] : {std::pair<std::string, std::string>{"s1", "10,1\n20,3\n"},
                                   std::pair<std::string, std::string>{"s2", "10,100\n"}}) {
    const fs::path d = root / "runs" / "cheetah" / "seer" / name;
    fs::create_directories(d);
    std::FILE* f = std::fopen((d / "eval.csv").c_str(), "w");
    std::fprintf(f, "step,true_episode_reward\n%s", rows.c_str());
    std::fclose(f);
  }
  const std::string out = (root / "r.md").string();
  const std::string runs = (root / "runs").string();
  const Result r = RunSeer("report " + runs + " --last 1 --finished-at 20 --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("left out (eval.csv not at step 20): "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| cheetah | seer | 1 | 3.00 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Left out as unfinished (1): `"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/seer/s2`"), std::string::npos) << r.out;
  // Without the option both count; with a step no run reached it is an error naming the flag.
  EXPECT_NE(RunSeer("report " + runs + " --last 1 --out " + out).out.find(
                "| cheetah | seer | 2 | 51.50 |"),
            std::string::npos);
  const Result none = RunSeer("report " + runs + " --finished-at 30 --out " + out);
  EXPECT_NE(none.code, 0);
  EXPECT_NE(none.out.find("--finished-at"), std::string::npos) << none.out;
}

TEST(Cli, ReportWindowScoresAnAreaUnderTheCurve) {
  const fs::path root = Temp("report_window");
  const fs::path d = root / "runs" / "cheetah" / "seer" / "s1";
  fs::create_directories(d);
  std::FILE* f = std::fopen((d / "eval.csv").c_str(), "w");
  std::fprintf(f, "step,true_episode_reward\n10,1\n20,3\n30,8\n");
  std::fclose(f);
  const std::string out = (root / "r.md").string(), runs = (root / "runs").string();
  const Result r = RunSeer("report " + runs + " --window 10:20 --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("| cheetah | seer | 1 | 2.00 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mean of its evaluations at steps 10–20"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| task | method | n | window mean | std |"), std::string::npos) << r.out;
  for (const char* bad : {"20:10", "10", "a:20", "10:"}) {
    const Result e = RunSeer("report " + runs + " --window " + bad + " --out " + out);
    EXPECT_NE(e.code, 0) << bad;
    EXPECT_NE(e.out.find("--window"), std::string::npos) << e.out;
  }
  const Result both = RunSeer("report " + runs + " --window 10:20 --last 2 --out " + out);
  EXPECT_NE(both.code, 0) << both.out;
}

TEST(Cli, LiveProgressLineOnATerminal) {
  // `script` (util-linux) runs the program on a pseudo-terminal.
  if (std::system("command -v script > /dev/null 2>&1") != 0) GTEST_SKIP() << "no script(1)";
  const fs::path root = Temp("tty");
  const std::string cmd = "script -qec \"" + std::string(SEER_BINARY) +
                          " train method=random train.steps=2000000 train.eval_every=1000000 "
                          "runs_dir=" + root.string() + " name=t\" /dev/null 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  ASSERT_EQ(pclose(p), 0) << out;
  // A line rewritten in place (carriage returns), with steps, steps/s, ETA, eval and feedback.
  EXPECT_NE(out.find('\r'), std::string::npos);
  EXPECT_NE(out.find("steps/s | ETA "), std::string::npos) << out;
  EXPECT_NE(out.find("| eval return "), std::string::npos);
  EXPECT_NE(out.find("| feedback 0/0"), std::string::npos);
}

// `seer offline`: a run on the committed hopper fixture, `seer offline eval`, --resume, a report
// on the offline run; bad input stops with the file and the key named and writes nothing.
TEST(Cli, OfflineRunEvalResumeAndReport) {
  const fs::path root = Temp("offline");
  const std::string fixture =
      std::string(std::getenv("SEER_SOURCE_DIR")) + "/src/seer/data/testdata/hopper_tiny.hdf5";
  const std::string common = " dataset=" + fixture +
                             " train.steps=20 train.eval_every=10 train.eval_episodes=1 "
                             "train.batch=8 runs_dir=" + (root / "runs").string();
  for (const std::string method : {"iql", "td3bc"}) {
    const Result r = RunSeer("offline task=gym-hopper method=" + method + " name=a iql.hidden=16 "
                             "td3bc.hidden=16" + common);
    ASSERT_EQ(r.code, 0) << r.out;
    const fs::path run = root / "runs/gym-hopper" / method / "a";
    const seer::CsvTable eval = seer::ReadCsv((run / "eval.csv").string());
    ASSERT_EQ(eval.rows.size(), 2u);
    EXPECT_GE(eval.Column("d4rl_score"), 0);
    const Result e = RunSeer("offline eval " + run.string());
    ASSERT_EQ(e.code, 0) << e.out;
    EXPECT_NE(e.out.find("D4RL score"), std::string::npos) << e.out;
    const Result c = RunSeer("offline --resume " + run.string() + " train.steps=30");
    ASSERT_EQ(c.code, 0) << c.out;
    EXPECT_EQ(seer::ReadCsv((run / "eval.csv").string()).rows.size(), 3u);
  }
  const Result rep = RunSeer("report " + (root / "runs").string() + " --metric d4rl_score --out " +
                             (root / "r.md").string());
  ASSERT_EQ(rep.code, 0) << rep.out;
  EXPECT_NE(rep.out.find("| gym-hopper | td3bc | 1 |"), std::string::npos) << rep.out;
  EXPECT_EQ(RunSeer("plot " + (root / "runs").string() + " --out " + (root / "p.png").string()).code, 0);
}

TEST(Cli, OfflineBadInputWritesNothing) {
  const fs::path root = Temp("offline_bad");
  const std::string data = std::string(std::getenv("SEER_SOURCE_DIR")) + "/src/seer/data/testdata/";
  // Another task's dimensions; NaN values; a key of the wrong dtype.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"task=debug-pointmass dataset=" + data + "hopper_tiny.hdf5", "observations"},
      {"task=gym-hopper dataset=" + data + "bad_nan.hdf5", "observations"},
      {"task=gym-hopper dataset=" + data + "bad_rewards_dtype.hdf5", "rewards"}};
  for (const auto& [args, key] : cases) {
    const Result r = RunSeer("offline " + args + " runs_dir=" + (root / "runs").string());
    EXPECT_EQ(r.code, 2) << r.out;
    const std::string file = args.substr(args.rfind('/') + 1);
    EXPECT_NE(r.out.find("error: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(file), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("'" + key + "'"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(root / "runs")) << args;
  }
}

// seer dataset labels: a scripted-teacher label file (the same seed gives the same bytes), and
// bad input named with its file and line, writing nothing.
TEST(Cli, DatasetLabelsWritesAndRefuses) {
  const fs::path root = Temp("dataset_labels");
  const std::string data =
      std::string(std::getenv("SEER_SOURCE_DIR")) + "/src/seer/data/testdata/hopper_tiny.hdf5";
  const std::string a = (root / "a.labels").string(), b = (root / "b.labels").string();
  const std::string common = "dataset labels --dataset " + data + " --task gym-hopper --pairs 20" +
                             " --teacher mistake --segment 2 --seed 4 --out ";
  Result r = RunSeer(common + a);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("oracle agreement"), std::string::npos) << r.out;
  ASSERT_EQ(RunSeer(common + b).code, 0);
  EXPECT_EQ(RunSeer("dataset labels --help").code, 0);
  std::FILE* fa = std::fopen(a.c_str(), "rb");
  std::FILE* fb = std::fopen(b.c_str(), "rb");
  ASSERT_TRUE(fa && fb);
  std::string ta(4096, '\0'), tb(4096, '\0');
  ta.resize(std::fread(ta.data(), 1, ta.size(), fa));
  tb.resize(std::fread(tb.data(), 1, tb.size(), fb));
  std::fclose(fa);
  std::fclose(fb);
  EXPECT_EQ(ta, tb);
  EXPECT_NE(ta.find("format: seer-offline-labels 1"), std::string::npos);

  // Disagreement in 2 rounds: the second trains the reward ensemble on the first's labels and
  // asks the candidates it disagrees on most; the file says so; the same seed, the same bytes.
  const std::string dis = "dataset labels --dataset " + data + " --task gym-hopper --pairs 20" +
                          " --teacher mistake --segment 2 --seed 4 --sampling disagreement" +
                          " --rounds 2 --multiplier 3 --out ";
  const std::string c = (root / "c.labels").string(), c2 = (root / "c2.labels").string();
  r = RunSeer(dis + c);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("disagreement round 2: the reward ensemble trained on"), std::string::npos)
      << r.out;
  ASSERT_EQ(RunSeer(dis + c2).code, 0);
  EXPECT_EQ(seer::ReadTextFile(c), seer::ReadTextFile(c2));
  EXPECT_NE(seer::ReadTextFile(c).find("sampling: disagreement\nrounds: 2\nmultiplier: 3\n"),
            std::string::npos);
  EXPECT_NE(seer::ReadTextFile(c), ta);

  // PT's text with a segment across hopper_tiny's timeout (start 3 with H = 2).
  const std::string pt = (root / "pt.txt").string(), out = (root / "bad.labels").string();
  std::FILE* f = std::fopen(pt.c_str(), "w");
  std::fputs("4 5 0\n3 0 1\n", f);
  std::fclose(f);
  r = RunSeer("dataset labels --dataset " + data + " --segment 2 --import-pt " + pt + " --out " +
              out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(pt + " line 2: segment 1 (start 3): crosses a trajectory end"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(out));
  r = RunSeer("dataset labels --dataset " + data + " --task gym-walker2d --out " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("gym-walker2d"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
