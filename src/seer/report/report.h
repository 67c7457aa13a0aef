// Results of finished runs: final scores, seed statistics, bootstrap comparisons (`seer report`)
// and learning curves drawn by gnuplot (`seer plot`). Torch-free.
//
// A run is a run directory runs/<task>/<method>/<name>/ holding eval.csv (docs/formats.md). Runs
// are grouped by (task, method), read from the run's config.yaml (keys `task`, `method`) or, when
// it has none, from the path's two parent folders. The statistics follow the project's protocol
// (shared/reference/decisions.md §11): a run's final score is the mean of its last 5 evaluations;
// a group reports mean ± sample std (n − 1) over its seeds; two methods on one task are compared
// by a 95% percentile bootstrap CI of the difference of their means, and one "beats" the other
// when that CI lies above 0.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "seer/core/csv.h"

namespace seer {

struct RunData {
  std::string dir;  // the run directory
  std::string task;
  std::string method;
  std::string seed;          // from config.yaml ("" if absent), for display only
  CsvTable eval;             // eval.csv
  CsvTable values;           // values.csv (value accuracy); no columns when the run has none
  std::string values_error;  // why values.csv could not be read ("" when it could, or is absent)
  CsvTable updates;          // updates.csv (losses, α, policy entropy, KL); no columns when absent
  std::string updates_error;  // why updates.csv could not be read ("" when it could, or is absent)
  // Wall time of all its training sessions from log.txt ("finished … in D", "stopped … after D");
  // NaN when a session has no duration (killed, or logged before durations were written).
  double wall_seconds = NAN;
  // random_baseline.csv: a uniform random policy on the same held-out episodes (columns named as
  // in eval.csv); no columns when the run has none.
  CsvTable random_baseline;
};

// Parses FormatDuration's text ("1h02m03s", "5m34s", "26s"); NaN when it is not one.
double ParseDuration(const std::string& text);
// The wall time of the sessions logged in a run's log.txt text (RunData::wall_seconds).
double WallSecondsFromLog(const std::string& log);

// Loads runs from run directories or from folders searched recursively for eval.csv (sorted by
// path). Throws seer::Error naming the path when a path does not exist, a folder holds no
// eval.csv, or a run's files are malformed. Each key of `by` (a config.yaml key, dotted for
// nested ones, e.g. "seer.eta") is appended to the method's name as " key=value", so runs of one
// preset with different settings form separate groups; a run without the key is an error.
std::vector<RunData> LoadRuns(const std::vector<std::string>& paths,
                              const std::vector<std::string>& by = {});

// The runs whose eval.csv reaches `step` (its last row's step ≥ step); the others' directories go
// to `left_out` (when given). For reports during an experiment: unfinished runs would otherwise
// count with the scores of their early evaluations.
std::vector<RunData> KeepFinished(std::vector<RunData> runs, double step,
                                  std::vector<std::string>* left_out);

// Mean of `metric` over the last `last` rows of eval.csv (all rows when there are fewer). Throws
// seer::Error naming the file when the column is missing or there are no rows.
double FinalScore(const RunData& run, const std::string& metric, int last);

// Mean of `metric` over the evaluations with from ≤ step ≤ to: the area under the learning curve
// per evaluation over that window. Throws seer::Error naming the file when the column is missing
// or no evaluation lies in the window.
double WindowScore(const RunData& run, const std::string& metric, double from, double to);

// How a run is scored: the mean of its last `last` evaluations, or, when `from` and `to` are set
// (not NaN), its WindowScore over [from, to].
struct ScoreRule {
  int last = 5;
  double from = NAN;
  double to = NAN;
  bool windowed() const { return !std::isnan(from) && !std::isnan(to); }
};
double RunScore(const RunData& run, const std::string& metric, const ScoreRule& rule);

struct GroupSummary {
  std::string task;
  std::string method;
  std::vector<std::string> runs;  // run directories
  std::vector<double> scores;     // their final scores, same order
  double mean = 0;
  double std = 0;  // sample standard deviation (n − 1); 0 when n == 1
  int n() const { return static_cast<int>(scores.size()); }
};

// Text order with numbers compared by value: "eta=5" < "eta=10", "0.25" < "0.3" < "1". A number
// is a run of digits with at most one '.' between digits; ties fall back to plain text order.
bool NaturalLess(const std::string& a, const std::string& b);

// Groups by (task, method), sorted by task then method in NaturalLess order.
std::vector<GroupSummary> Summarize(const std::vector<RunData>& runs, const std::string& metric,
                                    const ScoreRule& rule);

struct BootstrapOptions {
  int resamples = 10000;
  double level = 0.95;
  uint64_t seed = 0;
};

struct DiffCi {
  double diff = 0;  // mean(a) − mean(b)
  double low = 0;
  double high = 0;
};

// Percentile bootstrap CI of mean(a) − mean(b): each resample draws len(a) values of `a` and
// len(b) values of `b` with replacement; the interval is the (1 ± level)/2 quantiles (linear
// interpolation between order statistics) of the resampled differences. Reproducible: the draws
// come from seer::Rng(seed). Both samples must be non-empty.
DiffCi BootstrapDiff(const std::vector<double>& a, const std::vector<double>& b,
                     const BootstrapOptions& options);

struct Comparison {
  std::string task;
  std::string a, b;    // methods, a before b in NaturalLess order
  DiffCi ci;           // of mean(a) − mean(b); meaningful only when valid
  bool valid = false;  // both methods have at least 2 seeds
};

// Every pair of methods on each task. Each pair's draws use their own stream derived from the
// seed and the pair's names, so adding a method does not change the other pairs' intervals.
std::vector<Comparison> CompareMethods(const std::vector<GroupSummary>& groups,
                                       const BootstrapOptions& options);

// Value accuracy of one run (values.csv): the relative bias of an estimate against the return it
// estimates, over the evaluations at steps ≥ `from`, as a ratio of means,
// (Σ Q − Σ G) / |Σ G| (robust where single returns are near 0). Rows with a NaN are skipped;
// NaN when no row counts or the columns are missing.
double RelativeBias(const RunData& run, const std::string& q_column, const std::string& g_column,
                    double from);

struct ReportOptions {
  std::string metric = "true_episode_reward";
  int last = 5;
  double window_from = NAN;  // with window_to: score runs by WindowScore instead of `last`
  double window_to = NAN;
  double values_from = 0;    // value-accuracy section: evaluations from this step on
  std::string normalize_by;  // a method: each group's mean also as a % of its mean on the task
  BootstrapOptions bootstrap;
  std::string command_line;           // printed in the report as the command that produced it
  std::vector<std::string> left_out;  // runs left out as unfinished (KeepFinished), listed
};

// Writes the Markdown report to `out_md`, and next to it <stem>.csv (one row per group:
// task, method, n, mean, std) and <stem>_pairs.csv (one row per pair: task, method_a, method_b,
// n_a, n_b, diff, ci_low, ci_high, verdict). Returns the Markdown text.
std::string WriteReport(const std::vector<RunData>& runs, const ReportOptions& options,
                        const std::string& out_md);

struct PlotOptions {
  std::string metric = "true_episode_reward";
  std::string table = "eval.csv";   // the run file: eval.csv | values.csv | updates.csv
  std::string gnuplot = "gnuplot";  // program name (searched in PATH) or path
  int width = 640;                  // pixels per task panel
  int height = 420;
};

// Learning curves: one panel per task, one line per method (mean over seeds at each step, ± one
// sample std as a band). A group's runs are aligned on the evaluation steps they all share.
// Writes <stem>.dat (the curves) and <stem>.gp (the gnuplot script) next to `out_png`, then runs
// gnuplot (pngcairo terminal). Throws seer::Error when gnuplot is missing or fails, or when a
// group's runs share no evaluation step. With table values.csv, runs without that file are left
// out (an error when none has it). From eval.csv, a task whose runs have random_baseline.csv with
// the metric also gets a dashed line at the random policy's score (the mean over those runs).
void PlotCurves(const std::vector<RunData>& runs, const PlotOptions& options,
                const std::string& out_png);

}  // namespace seer
