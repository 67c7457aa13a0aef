// Tests for report/: final scores and seed statistics on hand-made run directories, the
// bootstrap CI, the written report, gnuplot curves, and errors that name the bad file.
#include "seer/report/report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "seer/core/error.h"
#include "seer/core/fs.h"

namespace seer {
namespace {

namespace fs = std::filesystem;

// `name` found in PATH, or "".
std::string FindProgramForTest(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  for (size_t start = 0; start <= dirs.size();) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string candidate = dirs.substr(start, end - start) + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return "";
}

// A fresh temporary folder per test, removed afterwards.
class ReportTest : public testing::Test {
 protected:
  void SetUp() override {
    root_ =
        fs::temp_directory_path() / ("seer_report_test_" + std::to_string(getpid()) + "_" +
                                     testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // runs/<task>/<method>/<name>/ with config.yaml and an eval.csv whose true_episode_reward at
  // steps 10, 20, ... is `rewards`; success_rate is reward / 100.
  std::string MakeRun(const std::string& task, const std::string& method, const std::string& name,
                      const std::vector<double>& rewards, int step0 = 10, bool config = true) {
    const fs::path dir = root_ / "runs" / task / method / name;
    fs::create_directories(dir);
    if (config) {
      WriteFileAtomic((dir / "config.yaml").string(),
                      "task: " + task + "\nmethod: " + method + "\nseed: 1\ntrain:\n  steps: 5\n");
    }
    std::string csv =
        "step,episode,episode_reward,true_episode_reward,success_rate,total_feedback,"
        "labeled_feedback\n";
    for (size_t i = 0; i < rewards.size(); ++i) {
      csv += std::to_string(step0 * (i + 1)) + "," + std::to_string(i) + ",0," +
             CsvNumber(rewards[i]) + "," + CsvNumber(rewards[i] / 100) + ",0,0\n";
    }
    WriteFileAtomic((dir / "eval.csv").string(), csv);
    return dir.string();
  }

  fs::path root_;
};

TEST_F(ReportTest, FinalScoreIsMeanOfLastEvaluations) {
  const auto dir = MakeRun("cheetah", "pebble", "s1", {100, 1, 2, 3, 4, 5});
  const auto runs = LoadRuns({dir});
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].task, "cheetah");
  EXPECT_EQ(runs[0].method, "pebble");
  EXPECT_DOUBLE_EQ(FinalScore(runs[0], "true_episode_reward", 5), 3.0);
  EXPECT_DOUBLE_EQ(FinalScore(runs[0], "true_episode_reward", 2), 4.5);
  EXPECT_DOUBLE_EQ(FinalScore(runs[0], "true_episode_reward", 100), 115.0 / 6);
  EXPECT_DOUBLE_EQ(FinalScore(runs[0], "success_rate", 5), 0.03);
  // A window of steps (an area under the curve): steps 20–40 hold 1, 2, 3.
  EXPECT_DOUBLE_EQ(WindowScore(runs[0], "true_episode_reward", 20, 40), 2.0);
  EXPECT_DOUBLE_EQ(WindowScore(runs[0], "true_episode_reward", 0, 1e9), 115.0 / 6);
  EXPECT_DOUBLE_EQ(RunScore(runs[0], "true_episode_reward", ScoreRule{5, 10, 20}), 50.5);
  EXPECT_DOUBLE_EQ(RunScore(runs[0], "true_episode_reward", ScoreRule{2}), 4.5);
  try {
    WindowScore(runs[0], "true_episode_reward", 61, 100);
    FAIL() << "an empty window has no score";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no evaluation at steps 61–100"), std::string::npos);
  }
}

TEST_F(ReportTest, GroupsBySeedWithSampleStd) {
  // Parent folder searched recursively; one run without config.yaml is grouped by its path.
  MakeRun("cheetah", "pebble", "s1", {1, 2});                        // final (last 5) 1.5
  MakeRun("cheetah", "pebble", "s2", {3, 4});                        // 3.5
  MakeRun("cheetah", "pebble", "s3", {5, 6}, 10, /*config=*/false);  // 5.5
  MakeRun("cheetah", "seer", "s1", {10});
  MakeRun("walker", "seer", "s1", {7});
  const auto runs = LoadRuns({(root_ / "runs").string()});
  ASSERT_EQ(runs.size(), 5u);
  const auto groups = Summarize(runs, "true_episode_reward", ScoreRule{5});
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].task, "cheetah");
  EXPECT_EQ(groups[0].method, "pebble");
  EXPECT_EQ(groups[0].n(), 3);
  EXPECT_DOUBLE_EQ(groups[0].mean, 3.5);
  EXPECT_DOUBLE_EQ(groups[0].std, 2.0);  // sample std of 1.5, 3.5, 5.5
  EXPECT_EQ(groups[1].method, "seer");
  EXPECT_EQ(groups[1].n(), 1);
  EXPECT_EQ(groups[1].std, 0.0);
  EXPECT_EQ(groups[2].task, "walker");
  // The same run named twice is loaded once.
  EXPECT_EQ(LoadRuns({(root_ / "runs").string(), runs[0].dir}).size(), 5u);
}

TEST(NaturalLess, ComparesNumbersByValue) {
  EXPECT_TRUE(NaturalLess("eta=5", "eta=10"));
  EXPECT_FALSE(NaturalLess("eta=10", "eta=5"));
  EXPECT_TRUE(NaturalLess("eta=0.25", "eta=0.3"));
  EXPECT_TRUE(NaturalLess("eta=0", "eta=0.1"));
  EXPECT_TRUE(NaturalLess("eta=0.1", "eta=1"));
  EXPECT_TRUE(NaturalLess("pebble", "seer"));         // plain text where there are no numbers
  EXPECT_TRUE(NaturalLess("seer", "seer-alpha-kl"));  // a prefix first
  EXPECT_FALSE(NaturalLess("seer", "seer"));
  // Equal by value, different text: still a strict order, one way only.
  EXPECT_NE(NaturalLess("eta=5", "eta=5.0"), NaturalLess("eta=5.0", "eta=5"));
  EXPECT_TRUE(NaturalLess("run2.", "run10"));  // a '.' not followed by a digit ends the number
}

TEST(Bootstrap, ContainsTrueDifferenceAndIsReproducible) {
  // a ≈ 10 ± 1, b ≈ 5 ± 1 (5 seeds each): the CI of the difference holds 5 and excludes 0.
  const std::vector<double> a = {9.1, 10.4, 9.8, 10.9, 9.7}, b = {5.2, 4.1, 5.9, 4.8, 5.3};
  const DiffCi ci = BootstrapDiff(a, b, {.resamples = 10000, .level = 0.95, .seed = 3});
  EXPECT_NEAR(ci.diff, 9.98 - 5.06, 1e-12);
  EXPECT_LT(ci.low, 5.0);
  EXPECT_GT(ci.high, 5.0);
  EXPECT_GT(ci.low, 0.0);
  EXPECT_LE(ci.low, ci.diff);
  EXPECT_GE(ci.high, ci.diff);
  // Same seed, same interval; another seed, (slightly) another one.
  const DiffCi again = BootstrapDiff(a, b, {.resamples = 10000, .level = 0.95, .seed = 3});
  EXPECT_EQ(ci.low, again.low);
  EXPECT_EQ(ci.high, again.high);
  const DiffCi other = BootstrapDiff(a, b, {.resamples = 10000, .level = 0.95, .seed = 4});
  EXPECT_TRUE(other.low != ci.low || other.high != ci.high);
  // Overlapping samples: the CI contains 0.
  const DiffCi tie = BootstrapDiff({1, 2, 3, 4}, {1.5, 2.5, 3.5, 2}, {});
  EXPECT_LT(tie.low, 0.0);
  EXPECT_GT(tie.high, 0.0);
  // Constant samples: a degenerate interval at the difference.
  const DiffCi flat = BootstrapDiff({2, 2}, {1, 1}, {});
  EXPECT_DOUBLE_EQ(flat.low, 1.0);
  EXPECT_DOUBLE_EQ(flat.high, 1.0);
}

TEST_F(ReportTest, WritesMarkdownAndCsvWithVerdicts) {
  for (int s = 0; s < 4; ++s) {
    MakeRun("cheetah", "pebble", "s" + std::to_string(s), {0, 1.0 + 0.1 * s});
    MakeRun("cheetah", "seer", "s" + std::to_string(s), {0, 10.0 + 0.1 * s});
  }
  const auto runs = LoadRuns({(root_ / "runs").string()});
  ReportOptions o;
  o.last = 1;
  o.command_line = "seer report runs --out summary.md --last 1";
  const std::string out = (root_ / "out" / "summary.md").string();
  const std::string md = WriteReport(runs, o, out);
  EXPECT_NE(md.find("seer report runs --out summary.md --last 1"), std::string::npos);
  EXPECT_NE(md.find("| cheetah | pebble | 4 | 1.15 | 0.129 |"), std::string::npos) << md;
  EXPECT_NE(md.find("seer beats pebble"), std::string::npos) << md;
  EXPECT_EQ(ReadTextFile(out), md);
  const std::string csv = ReadTextFile((root_ / "out" / "summary.csv").string());
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "task,method,n,mean,std");
  EXPECT_NE(csv.find("cheetah,seer,4,10.15,"), std::string::npos) << csv;
  const std::string pairs = ReadTextFile((root_ / "out" / "summary_pairs.csv").string());
  EXPECT_NE(pairs.find("cheetah,pebble,seer,4,4,-9,"), std::string::npos) << pairs;
  // The report is reproducible.
  EXPECT_EQ(WriteReport(runs, o, out), md);
}

TEST_F(ReportTest, PlotWritesPng) {
  if (FindProgramForTest("gnuplot").empty()) GTEST_SKIP() << "gnuplot is not installed";
  MakeRun("cheetah", "pebble", "s1", {1, 2, 3});
  MakeRun("cheetah", "pebble", "s2", {2, 3, 4, 5});  // one more step: dropped (not common)
  MakeRun("cheetah", "seer", "s1", {3, 5, 8});
  MakeRun("walker_walk", "seer", "s1", {1, 1}, 20);
  const auto runs = LoadRuns({(root_ / "runs").string()});
  const std::string png = (root_ / "plots" / "curves.png").string();
  PlotCurves(runs, {}, png);
  ASSERT_TRUE(fs::is_regular_file(png));
  EXPECT_GT(fs::file_size(png), 1000u);
  std::ifstream f(png, std::ios::binary);
  char magic[4] = {};
  f.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  const std::string dat = ReadTextFile((root_ / "plots" / "curves.dat").string());
  EXPECT_NE(dat.find("20 2.5 1.79"), std::string::npos) << dat;  // step 20: mean of 2, 3
  EXPECT_EQ(dat.find("\n40 5 "), std::string::npos) << dat;      // step 40: one pebble run only
  EXPECT_TRUE(fs::is_regular_file(root_ / "plots" / "curves.gp"));
}

// random_baseline.csv: the task's panel gets a dashed line at the random policy's mean score
// over the runs that have one; a task without any gets none.
TEST_F(ReportTest, PlotDrawsTheRandomPolicyLine) {
  if (FindProgramForTest("gnuplot").empty()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path a = MakeRun("sokoban", "seer", "s1", {1, 2, 3});
  const fs::path b = MakeRun("sokoban", "seer", "s2", {2, 3, 4});
  MakeRun("cheetah", "seer", "s1", {1, 2, 3});
  WriteFileAtomic((a / "random_baseline.csv").string(),
                  std::string("episodes,true_episode_reward,success_rate\n10,-3,0.25\n"));
  WriteFileAtomic((b / "random_baseline.csv").string(),
                  std::string("episodes,true_episode_reward,success_rate\n10,-2,0.75\n"));
  const auto runs = LoadRuns({(root_ / "runs").string()});
  PlotCurves(runs, {}, (root_ / "c.png").string());
  const std::string gp = ReadTextFile((root_ / "c.gp").string());
  EXPECT_NE(gp.find("-2.5 with lines dt 2"), std::string::npos) << gp;
  EXPECT_NE(gp.find("uniform random policy (-2.50)"), std::string::npos) << gp;
  EXPECT_EQ(gp.find("with lines dt 2"), gp.rfind("with lines dt 2")) << "one line only: " << gp;
  PlotOptions o;
  o.metric = "success_rate";
  PlotCurves(runs, o, (root_ / "s.png").string());
  EXPECT_NE(ReadTextFile((root_ / "s.gp").string()).find("0.5 with lines dt 2"), std::string::npos);
}

TEST_F(ReportTest, MissingGnuplotIsAClearError) {
  MakeRun("cheetah", "pebble", "s1", {1, 2, 3});
  const auto runs = LoadRuns({(root_ / "runs").string()});
  PlotOptions o;
  o.gnuplot = "/nonexistent/gnuplot";
  try {
    PlotCurves(runs, o, (root_ / "c.png").string());
    FAIL() << "expected seer::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot not found"), std::string::npos) << e.what();
  }
}

// Asserts that `f` throws seer::Error whose message contains `needle`.
template <typename F>
void ExpectErrorNaming(F f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "expected seer::Error naming " << needle;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST_F(ReportTest, BadInputNamesTheFile) {
  // A run directory without eval.csv.
  const fs::path empty = root_ / "runs" / "cheetah" / "pebble" / "empty";
  fs::create_directories(empty);
  ExpectErrorNaming([&] { LoadRuns({empty.string()}); }, (empty / "eval.csv").string());
  ExpectErrorNaming([&] { LoadRuns({(root_ / "nope").string()}); }, (root_ / "nope").string());
  // A malformed eval.csv.
  const std::string dir = MakeRun("cheetah", "pebble", "bad", {1, 2});
  WriteFileAtomic(dir + "/eval.csv", "step,true_episode_reward\n10,1\n20,abc\n");
  ExpectErrorNaming([&] { LoadRuns({dir}); }, dir + "/eval.csv");
  // A malformed config.yaml.
  const std::string dir2 = MakeRun("cheetah", "pebble", "badyaml", {1, 2});
  WriteFileAtomic(dir2 + "/config.yaml", "task: [unclosed\n");
  ExpectErrorNaming([&] { LoadRuns({dir2}); }, dir2 + "/config.yaml");
  // A metric that eval.csv does not have.
  const std::string dir3 = MakeRun("cheetah", "pebble", "ok", {1, 2});
  const auto runs = LoadRuns({dir3});
  ExpectErrorNaming([&] { FinalScore(runs[0], "no_such_metric", 5); }, dir3 + "/eval.csv");
}

TEST(Report, ParsesDurationsAndSessionsFromTheLog) {
  EXPECT_EQ(ParseDuration("1h02m03s"), 3723);
  EXPECT_EQ(ParseDuration("5m34s"), 334);
  EXPECT_EQ(ParseDuration("26s"), 26);
  EXPECT_TRUE(std::isnan(ParseDuration("")));
  EXPECT_TRUE(std::isnan(ParseDuration("5 m")));
  EXPECT_TRUE(std::isnan(ParseDuration("?")));
  EXPECT_TRUE(std::isnan(ParseDuration("5s3m")));
  EXPECT_TRUE(std::isnan(ParseDuration("3m3m")));
  const std::string two_sessions =
      "train t with m (agent dqn): steps 0..300, seed 1, feedback budget 0\n"
      "stopped at step 120 after 1m10s; checkpoint written; continue with: ...\n"
      "train t with m (agent dqn): steps 120..300, seed 1, feedback budget 0\n"
      "finished 300 steps (180 this session) in 2m05s (1 steps/s); feedback ...\n";
  EXPECT_EQ(WallSecondsFromLog(two_sessions), 70 + 125);
  // A session that logged no duration (an older stop line, a kill) makes the total unknown.
  EXPECT_TRUE(std::isnan(
      WallSecondsFromLog("train t with m (agent dqn): steps 0..300, seed 1, feedback budget 0\n"
                         "stopped at step 120; checkpoint written\n"
                         "train t with m (agent dqn): steps 120..300, seed 1, feedback budget 0\n"
                         "finished 300 steps (180 this session) in 2m05s (1 steps/s)\n")));
  EXPECT_TRUE(std::isnan(
      WallSecondsFromLog("train t with m (agent dqn): steps 0..300, seed 1, feedback budget 0\n")));
}

TEST_F(ReportTest, ValueAccuracyAndWallTimeSections) {
  const std::string a = MakeRun("sokoban", "seer", "s1", {1, 2, 3});
  const std::string b = MakeRun("sokoban", "seer", "s2", {1, 2, 3});
  WriteFileAtomic(a + "/values.csv",
                  "step,states,mc_return,q_theta\n10,5,10,11\n20,5,10,9\n30,5,10,14\n");
  WriteFileAtomic(b + "/values.csv",
                  "step,states,mc_return,q_theta\n10,5,-4,-2\n20,5,nan,1\n30,5,-4,-6\n");
  WriteFileAtomic(a + "/log.txt",
                  "train sokoban with seer (agent dqn): steps 0..30, seed 1, feedback budget 0\n"
                  "finished 30 steps (30 this session) in 1h00m00s (0 steps/s)\n");
  const auto runs = LoadRuns({(root_ / "runs").string()});
  ASSERT_EQ(runs.size(), 2u);
  // (34 − 30) / 30 over all rows; (23 − 20) / 20 from step 20; the nan row is skipped.
  EXPECT_NEAR(RelativeBias(runs[0], "q_theta", "mc_return", 0), 4.0 / 30, 1e-12);
  EXPECT_NEAR(RelativeBias(runs[0], "q_theta", "mc_return", 20), 3.0 / 20, 1e-12);
  EXPECT_NEAR(RelativeBias(runs[1], "q_theta", "mc_return", 0), (-8.0 + 8.0) / 8, 1e-12);
  EXPECT_TRUE(std::isnan(RelativeBias(runs[0], "q_hat", "graph_mc_return", 0)));
  EXPECT_EQ(runs[0].wall_seconds, 3600);
  EXPECT_TRUE(std::isnan(runs[1].wall_seconds));  // no log
  ReportOptions o;
  o.last = 1;
  const std::string md = WriteReport(runs, o, (root_ / "summary.md").string());
  // Mean of 13.3% and 0%, sample std 9.43%.
  EXPECT_NE(md.find("| sokoban | seer | Q_θ vs MC return of r̂ or true r (greedy policy) | 2 | "
                    "6.67% | 9.43% |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| sokoban | seer | 1 of 2 | 1.00 | — |"), std::string::npos) << md;
  // A values.csv cut mid-line leaves the run usable and is named in the report.
  WriteFileAtomic(b + "/values.csv", "step,states,mc_return,q_theta\n10,5,-4,-2\n20,5,");
  const auto cut = LoadRuns({(root_ / "runs").string()});
  EXPECT_FALSE(cut[1].values_error.empty());
  EXPECT_NE(WriteReport(cut, o, (root_ / "summary.md").string()).find("unreadable: "),
            std::string::npos);
}

TEST_F(ReportTest, NormalizeByAMethodAndPlotValues) {
  for (int s = 0; s < 2; ++s) {
    const std::string sac = MakeRun("cheetah", "sac", "s" + std::to_string(s), {100, 200});
    MakeRun("cheetah", "seer", "s" + std::to_string(s), {50, 150 + 10.0 * s});
    WriteFileAtomic(sac + "/values.csv", "step,q_min_relative_bias\n10,0.5\n20,nan\n");
  }
  const auto runs = LoadRuns({(root_ / "runs").string()});
  ReportOptions o;
  o.last = 1;
  o.normalize_by = "sac";
  const std::string md = WriteReport(runs, o, (root_ / "summary.md").string());
  EXPECT_NE(md.find("| task | method | n | final mean | std | / sac |"), std::string::npos) << md;
  EXPECT_NE(md.find("| cheetah | seer | 2 | 155.00 | 7.07 | 77.50% |"), std::string::npos) << md;
  EXPECT_NE(md.find("| cheetah | sac | 2 | 200.00 | 0.00 | 100.00% |"), std::string::npos) << md;
  o.normalize_by = "sacc";
  ExpectErrorNaming([&] { WriteReport(runs, o, (root_ / "s2.md").string()); }, "'sacc'");
  // Curves from values.csv (nan rows skipped); a run without the file is an error naming it.
  PlotOptions p;
  p.table = "other.csv";
  ExpectErrorNaming([&] { PlotCurves(runs, p, (root_ / "v.png").string()); }, "--table");
  if (FindProgramForTest("gnuplot").empty()) GTEST_SKIP() << "gnuplot is not installed";
  p.table = "values.csv";
  p.metric = "q_min_relative_bias";
  std::vector<RunData> sac_only, seer_only;
  for (const auto& r : runs) (r.method == "sac" ? sac_only : seer_only).push_back(r);
  PlotCurves(sac_only, p, (root_ / "v.png").string());
  EXPECT_GT(fs::file_size(root_ / "v.png"), 0u);
  EXPECT_NE(ReadTextFile((root_ / "v.dat").string()).find("10 0.5 0.5 0.5 2"), std::string::npos);
  ExpectErrorNaming([&] { PlotCurves(seer_only, p, (root_ / "w.png").string()); }, "/values.csv");
}

TEST_F(ReportTest, PlotFromUpdates) {
  // Curves of a learner statistic (the policy entropy) from updates.csv; runs without the file
  // are left out, and a missing column names the file.
  const std::string a = MakeRun("cheetah", "seer", "s0", {1, 2});
  const std::string b = MakeRun("cheetah", "seer", "s1", {1, 2});
  MakeRun("cheetah", "sac", "s0", {3, 4});
  WriteFileAtomic(a + "/updates.csv", "step,updates,entropy\n10,9,4.0\n20,10,3.0\n");
  WriteFileAtomic(b + "/updates.csv", "step,updates,entropy\n10,9,2.0\n20,10,nan\n");
  const auto runs = LoadRuns({(root_ / "runs").string()});
  ASSERT_EQ(runs.size(), 3u);
  if (FindProgramForTest("gnuplot").empty()) GTEST_SKIP() << "gnuplot is not installed";
  PlotOptions p;
  p.table = "updates.csv";
  p.metric = "entropy";
  PlotCurves(runs, p, (root_ / "e.png").string());
  EXPECT_GT(fs::file_size(root_ / "e.png"), 0u);
  const std::string dat = ReadTextFile((root_ / "e.dat").string());
  // Step 10 is common to both seer runs (mean 3, std √2); step 20 is not (one nan).
  EXPECT_NE(dat.find("# cheetah / seer (2 runs)\n10 3 "), std::string::npos) << dat;
  EXPECT_EQ(dat.find("\n20 "), std::string::npos) << dat;
  EXPECT_EQ(dat.find("sac"), std::string::npos) << dat;
  p.metric = "kl";
  ExpectErrorNaming([&] { PlotCurves(runs, p, (root_ / "k.png").string()); }, "/updates.csv");
}

TEST_F(ReportTest, ByKeySplitsAMethodIntoGroups) {
  for (const char* eta : {"0.1", "6"}) {
    for (int s = 0; s < 2; ++s) {
      const std::string dir =
          MakeRun("cheetah", "seer", std::string("eta") + eta + "_" + std::to_string(s),
                  {1.0 + s, 2.0 + s});
      WriteFileAtomic(dir + "/config.yaml", std::string("task: cheetah\nmethod: seer\nseed: ") +
                                                std::to_string(s) + "\nseer:\n  eta: " + eta +
                                                "\n");
    }
  }
  // η = 10 sorts after η = 6 (by value, not as text).
  const std::string ten = MakeRun("cheetah", "seer", "eta10", {3, 4});
  WriteFileAtomic(ten + "/config.yaml", "task: cheetah\nmethod: seer\nseed: 0\nseer:\n  eta: 10\n");
  const auto runs = LoadRuns({(root_ / "runs").string()}, {"seer.eta"});
  const auto groups = Summarize(runs, "true_episode_reward", ScoreRule{1});
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].method, "seer seer.eta=0.1");
  EXPECT_EQ(groups[1].method, "seer seer.eta=6");
  EXPECT_EQ(groups[1].n(), 2);
  EXPECT_EQ(groups[2].method, "seer seer.eta=10");
  // A key the config does not have is an error naming the file and the key.
  const std::string other = MakeRun("cheetah", "pebble", "p", {1, 2});
  ExpectErrorNaming([&] { LoadRuns({other}, {"seer.eta"}); }, "no key 'seer.eta'");
  ExpectErrorNaming([&] { LoadRuns({other}, {"seer.eta"}); }, other + "/config.yaml");
}

}  // namespace
}  // namespace seer
