#include "seer/report/report.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "seer/core/error.h"
#include "seer/core/fs.h"
#include "seer/core/rng.h"

namespace seer {

namespace {

namespace fs = std::filesystem;

// --- Loading ---------------------------------------------------------------------------------

// Reads a scalar key of config.yaml, "" when absent.
std::string ScalarKey(const YAML::Node& root, const char* key) {
  const YAML::Node n = root[key];
  return n && n.IsScalar() ? n.as<std::string>() : std::string();
}

// A dotted key ("seer.eta") of config.yaml as text; throws naming the file when absent.
std::string NestedKey(const YAML::Node& root, const std::string& key, const fs::path& config) {
  YAML::Node n = YAML::Clone(root);
  std::stringstream parts(key);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (!n.IsMap() || !n[part]) {
      throw Error("'" + config.string() + "': no key '" + key + "' (asked for by --by)");
    }
    n = n[part];
  }
  if (!n.IsScalar()) throw Error("'" + config.string() + "': key '" + key + "' is not a value");
  return n.as<std::string>();
}

RunData LoadRun(const fs::path& dir, const std::vector<std::string>& by) {
  RunData run;
  run.dir = dir.string();
  const std::string eval_path = (dir / "eval.csv").string();
  if (!fs::is_regular_file(eval_path)) throw Error("'" + eval_path + "': no such file");
  run.eval = ReadCsv(eval_path);
  if (run.eval.Column("step") < 0) throw Error("'" + eval_path + "': no 'step' column");

  // Task and method: config.yaml when it names them, else runs/<task>/<method>/<name>/.
  const fs::path config = dir / "config.yaml";
  if (fs::is_regular_file(config)) {
    try {
      const YAML::Node root = YAML::LoadFile(config.string());
      if (root.IsMap()) {
        run.task = ScalarKey(root, "task");
        run.method = ScalarKey(root, "method");
        run.seed = ScalarKey(root, "seed");
        for (const auto& key : by) run.method += " " + key + "=" + NestedKey(root, key, config);
      }
    } catch (const YAML::Exception& e) {
      throw Error("'" + config.string() + "': " + e.what());
    }
  }
  if (!by.empty() && !fs::is_regular_file(config)) {
    throw Error("'" + config.string() + "': no such file (--by reads the run's config)");
  }
  // A values.csv that cannot be read (e.g. cut by a kill mid-line) leaves the run's learning
  // curves usable; the report names it.
  if (fs::is_regular_file(dir / "values.csv")) {
    try {
      run.values = ReadCsv((dir / "values.csv").string());
    } catch (const Error& e) {
      run.values_error = e.what();
    }
  }
  if (fs::is_regular_file(dir / "updates.csv")) {
    try {
      run.updates = ReadCsv((dir / "updates.csv").string());
    } catch (const Error& e) {
      run.updates_error = e.what();
    }
  }
  if (fs::is_regular_file(dir / "random_baseline.csv")) {
    run.random_baseline = ReadCsv((dir / "random_baseline.csv").string());
  }
  if (fs::is_regular_file(dir / "log.txt")) {
    run.wall_seconds = WallSecondsFromLog(ReadTextFile((dir / "log.txt").string()));
  }
  const fs::path norm = fs::absolute(dir).lexically_normal();
  const fs::path parent = (norm.has_filename() ? norm : norm.parent_path()).parent_path();
  if (run.method.empty()) run.method = parent.filename().string();
  if (run.task.empty()) run.task = parent.parent_path().filename().string();
  if (run.task.empty() || run.method.empty()) {
    throw Error("'" + run.dir + "': cannot tell the run's task and method (no config.yaml " +
                "naming them, and the path is not runs/<task>/<method>/<name>)");
  }
  return run;
}

// --- Formatting ------------------------------------------------------------------------------

std::string Fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, std::abs(v) >= 1 || v == 0 ? "%.2f" : "%.3f", v);
  return buf;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// Markdown table cell: pipes escaped.
std::string Cell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// gnuplot single-quoted string: ' is written ''.
std::string GpQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

// <dir>/<stem><suffix> for an output path.
std::string Sibling(const std::string& out, const std::string& suffix) {
  const fs::path p(out);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double SampleStd(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = Mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// Linear interpolation between order statistics of a sorted sample (numpy's default).
double Quantile(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

int MetricColumn(const RunData& run, const std::string& metric) {
  const int col = run.eval.Column(metric);
  if (col < 0) {
    std::string names;
    for (const auto& c : run.eval.columns) names += (names.empty() ? "" : ", ") + c;
    throw Error("'" + run.dir + "/eval.csv': no column '" + metric + "' (columns: " + names + ")");
  }
  return col;
}

void WriteText(const std::string& path, const std::string& text) {
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) throw Error("cannot create folder '" + parent.string() + "': " + ec.message());
  }
  WriteFileAtomic(path, text);
}

// The program `name` as an executable path: as given when it contains '/', else found in PATH.
std::string FindProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) return candidate;
  }
  return "";
}

}  // namespace

std::vector<RunData> LoadRuns(const std::vector<std::string>& paths,
                              const std::vector<std::string>& by) {
  // Each path is a run directory, an eval.csv, or a folder searched for eval.csv files.
  std::vector<fs::path> dirs;
  for (const auto& p : paths) {
    if (!fs::exists(p)) throw Error("'" + p + "': no such run directory or folder");
    if (fs::is_regular_file(p)) {
      if (fs::path(p).filename() != "eval.csv") {
        throw Error("'" + p + "': expected a run directory, a folder of runs or an eval.csv");
      }
      dirs.push_back(fs::path(p).parent_path());
      continue;
    }
    if (fs::exists(fs::path(p) / "eval.csv")) {
      dirs.push_back(p);
      continue;
    }
    std::vector<fs::path> found;
    for (const auto& e : fs::recursive_directory_iterator(p)) {
      if (e.is_regular_file() && e.path().filename() == "eval.csv") {
        found.push_back(e.path().parent_path());
      }
    }
    if (found.empty()) {
      throw Error("'" + (fs::path(p) / "eval.csv").string() +
                  "': no such file (and no run directory with an eval.csv below '" + p + "')");
    }
    std::sort(found.begin(), found.end());
    dirs.insert(dirs.end(), found.begin(), found.end());
  }
  // A run named twice (directly and through its parent) is loaded once.
  std::vector<RunData> runs;
  std::set<fs::path> seen;
  for (const auto& d : dirs) {
    if (!seen.insert(fs::weakly_canonical(d)).second) continue;
    runs.push_back(LoadRun(d, by));
  }
  return runs;
}

double ParseDuration(const std::string& text) {
  // [<h>h][<m>m]<s>s, as FormatDuration writes it.
  double total = 0;
  size_t i = 0;
  bool any = false;
  int last_unit = -1;
  while (i < text.size()) {
    size_t j = i;
    while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
    if (j == i || j == text.size()) return NAN;
    const double v = std::stod(text.substr(i, j - i));
    // Units in the order h, m, s, each at most once.
    const std::string units = "hms";
    const size_t u = units.find(text[j]);
    if (u == std::string::npos || static_cast<int>(u) <= last_unit) return NAN;
    last_unit = static_cast<int>(u);
    total += (u == 0 ? 3600 : u == 1 ? 60 : 1) * v;
    any = true;
    i = j + 1;
  }
  return any ? total : NAN;
}

double WallSecondsFromLog(const std::string& log) {
  // Every "train … steps a..b" line opens a session; "finished … in D" or "stopped … after D"
  // closes it with its duration.
  std::stringstream lines(log);
  std::string line;
  int open = 0, closed = 0;
  double total = 0;
  const auto duration_after = [&](const std::string& l, const std::string& word) {
    const size_t at = l.find(word);
    if (at == std::string::npos) return static_cast<double>(NAN);
    const size_t from = at + word.size();
    return ParseDuration(l.substr(from, l.find_first_of(" ;", from) - from));
  };
  while (std::getline(lines, line)) {
    if (line.rfind("train ", 0) == 0 && line.find(": steps ") != std::string::npos) ++open;
    double d = NAN;
    if (line.rfind("finished ", 0) == 0) d = duration_after(line, " this session) in ");
    if (line.rfind("stopped at step ", 0) == 0) d = duration_after(line, " after ");
    if (std::isfinite(d)) {
      total += d;
      ++closed;
    }
  }
  return open > 0 && open == closed ? total : NAN;
}

double RelativeBias(const RunData& run, const std::string& q_column, const std::string& g_column,
                    double from) {
  const int q = run.values.Column(q_column), g = run.values.Column(g_column);
  const int step = run.values.Column("step");
  if (q < 0 || g < 0 || step < 0) return NAN;
  double sq = 0, sg = 0;
  int n = 0;
  for (const auto& row : run.values.rows) {
    if (row[step] < from || !std::isfinite(row[q]) || !std::isfinite(row[g])) continue;
    sq += row[q];
    sg += row[g];
    ++n;
  }
  return n > 0 && sg != 0 ? (sq - sg) / std::fabs(sg) : NAN;
}

std::vector<RunData> KeepFinished(std::vector<RunData> runs, double step,
                                  std::vector<std::string>* left_out) {
  std::vector<RunData> kept;
  for (auto& r : runs) {
    const int col = r.eval.Column("step");
    const bool done = col >= 0 && !r.eval.rows.empty() && r.eval.rows.back()[col] >= step;
    if (done) {
      kept.push_back(std::move(r));
    } else if (left_out) {
      left_out->push_back(r.dir);
    }
  }
  return kept;
}

double FinalScore(const RunData& run, const std::string& metric, int last) {
  SEER_CHECK(last >= 1) << "--last must be >= 1, got " << last;
  const int col = MetricColumn(run, metric);
  const auto& rows = run.eval.rows;
  if (rows.empty()) throw Error("'" + run.dir + "/eval.csv': no evaluations");
  const size_t from = rows.size() > static_cast<size_t>(last) ? rows.size() - last : 0;
  double s = 0;
  for (size_t i = from; i < rows.size(); ++i) s += rows[i][col];
  return s / static_cast<double>(rows.size() - from);
}

double WindowScore(const RunData& run, const std::string& metric, double from, double to) {
  const int col = MetricColumn(run, metric);
  const int step_col = run.eval.Column("step");
  double s = 0;
  int n = 0;
  for (const auto& row : run.eval.rows) {
    if (row[step_col] >= from && row[step_col] <= to) {
      s += row[col];
      ++n;
    }
  }
  if (n == 0) {
    throw Error("'" + run.dir + "/eval.csv': no evaluation at steps " + CsvNumber(from) + "–" +
                CsvNumber(to));
  }
  return s / n;
}

double RunScore(const RunData& run, const std::string& metric, const ScoreRule& rule) {
  return rule.windowed() ? WindowScore(run, metric, rule.from, rule.to)
                         : FinalScore(run, metric, rule.last);
}

namespace {

bool IsDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

// The number starting at s[i] (a digit): digits, then optionally '.' and more digits.
size_t NumberEnd(const std::string& s, size_t i) {
  while (i < s.size() && IsDigit(s[i])) ++i;
  if (i + 1 < s.size() && s[i] == '.' && IsDigit(s[i + 1])) {
    ++i;
    while (i < s.size() && IsDigit(s[i])) ++i;
  }
  return i;
}

struct NaturalStringLess {
  bool operator()(const std::string& x, const std::string& y) const { return NaturalLess(x, y); }
};

struct NaturalPairLess {
  bool operator()(const std::pair<std::string, std::string>& x,
                  const std::pair<std::string, std::string>& y) const {
    if (x.first != y.first) return NaturalLess(x.first, y.first);
    return NaturalLess(x.second, y.second);
  }
};

}  // namespace

bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (IsDigit(a[i]) && IsDigit(b[j])) {
      // Two numbers side by side: compare their values.
      const size_t ei = NumberEnd(a, i), ej = NumberEnd(b, j);
      const double va = std::strtod(a.substr(i, ei - i).c_str(), nullptr);
      const double vb = std::strtod(b.substr(j, ej - j).c_str(), nullptr);
      if (va != vb) return va < vb;
      i = ei;
      j = ej;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  if (i == a.size() && j == b.size()) return a < b;  // equal by value ("5", "5.0"): by text
  return i == a.size();                              // a prefix comes first
}

std::vector<GroupSummary> Summarize(const std::vector<RunData>& runs, const std::string& metric,
                                    const ScoreRule& rule) {
  std::map<std::pair<std::string, std::string>, GroupSummary, NaturalPairLess> groups;
  for (const auto& r : runs) {
    GroupSummary& g = groups[{r.task, r.method}];
    g.task = r.task;
    g.method = r.method;
    g.runs.push_back(r.dir);
    g.scores.push_back(RunScore(r, metric, rule));
  }
  std::vector<GroupSummary> out;
  for (auto& [key, g] : groups) {
    g.mean = Mean(g.scores);
    g.std = SampleStd(g.scores);
    out.push_back(std::move(g));
  }
  return out;
}

DiffCi BootstrapDiff(const std::vector<double>& a, const std::vector<double>& b,
                     const BootstrapOptions& options) {
  SEER_CHECK(!a.empty() && !b.empty()) << "bootstrap needs two non-empty samples";
  SEER_CHECK(options.resamples >= 1) << "bootstrap resamples must be >= 1";
  SEER_CHECK(options.level > 0 && options.level < 1) << "bootstrap level must be in (0, 1)";
  // Resample each method's seeds with replacement; record the difference of the means.
  Rng rng(options.seed);
  std::vector<double> diffs(options.resamples);
  for (auto& d : diffs) {
    double sa = 0, sb = 0;
    for (size_t i = 0; i < a.size(); ++i) sa += a[rng.Below(a.size())];
    for (size_t i = 0; i < b.size(); ++i) sb += b[rng.Below(b.size())];
    d = sa / static_cast<double>(a.size()) - sb / static_cast<double>(b.size());
  }
  std::sort(diffs.begin(), diffs.end());
  const double tail = (1 - options.level) / 2;
  return DiffCi{
      .diff = Mean(a) - Mean(b), .low = Quantile(diffs, tail), .high = Quantile(diffs, 1 - tail)};
}

std::vector<Comparison> CompareMethods(const std::vector<GroupSummary>& groups,
                                       const BootstrapOptions& options) {
  // Groups are sorted by (task, method): pairs i < j within a task.
  std::vector<Comparison> out;
  for (size_t i = 0; i < groups.size(); ++i) {
    for (size_t j = i + 1; j < groups.size() && groups[j].task == groups[i].task; ++j) {
      Comparison c;
      c.task = groups[i].task, c.a = groups[i].method, c.b = groups[j].method;
      c.valid = groups[i].n() >= 2 && groups[j].n() >= 2;
      if (c.valid) {
        BootstrapOptions o = options;
        o.seed = Rng(options.seed).Derive(c.task + "\n" + c.a + "\n" + c.b).Next();
        c.ci = BootstrapDiff(groups[i].scores, groups[j].scores, o);
      } else {
        c.ci.diff = groups[i].mean - groups[j].mean;
      }
      out.push_back(c);
    }
  }
  return out;
}

std::string WriteReport(const std::vector<RunData>& runs, const ReportOptions& options,
                        const std::string& out_md) {
  SEER_CHECK(!runs.empty()) << "no runs to report";
  const ScoreRule rule{options.last, options.window_from, options.window_to};
  const auto groups = Summarize(runs, options.metric, rule);
  const auto pairs = CompareMethods(groups, options.bootstrap);
  const int pct = static_cast<int>(std::lround(options.bootstrap.level * 100));
  auto verdict = [](const Comparison& c) -> std::string {
    if (!c.valid) return "n < 2";
    if (c.ci.low > 0) return c.a + " beats " + c.b;
    if (c.ci.high < 0) return c.b + " beats " + c.a;
    return "no clear difference";
  };

  // The Markdown report: how it was made, the groups, the pairs, the runs.
  std::ostringstream md;
  md << "# seer report\n\n";
  if (!options.command_line.empty()) md << "Command: `" << options.command_line << "`\n\n";
  if (!options.left_out.empty()) {
    md << "Left out as unfinished (" << options.left_out.size() << "):";
    for (const auto& d : options.left_out) md << " `" << d << "`";
    md << "\n\n";
  }
  md << "Metric `" << options.metric << "`. ";
  if (rule.windowed()) {
    md << "A run's score is the mean of its evaluations at steps " << CsvNumber(rule.from) << "–"
       << CsvNumber(rule.to) << " (the area under its learning curve over that window, per "
       << "evaluation)";
  } else {
    md << "A run's final score is the mean of its last " << options.last << " evaluations";
  }
  md << "; each group shows the mean and the sample std (n − 1) of its runs' scores.\n\n";
  // Optionally each group's mean as a share of a reference method's mean on the same task.
  // The reference is the group whose method is the named one (its name before any --by suffix).
  std::map<std::string, double> reference;
  if (!options.normalize_by.empty()) {
    for (const auto& g : groups) {
      if (g.method.substr(0, g.method.find(' ')) == options.normalize_by)
        reference[g.task] = g.mean;
    }
    if (reference.empty()) {
      throw Error("--normalize-by: no runs of method '" + options.normalize_by + "'");
    }
  }
  const bool norm = !options.normalize_by.empty();
  md << "| task | method | n | " << (rule.windowed() ? "window mean" : "final mean") << " | std |"
     << (norm ? " / " + Cell(options.normalize_by) + " |" : std::string()) << "\n"
     << "|---|---|---:|---:|---:|" << (norm ? "---:|" : "") << "\n";
  for (const auto& g : groups) {
    md << "| " << Cell(g.task) << " | " << Cell(g.method) << " | " << g.n() << " | " << Fmt(g.mean)
       << " | " << Fmt(g.std) << " |";
    if (norm) {
      const auto it = reference.find(g.task);
      md << " "
         << (it != reference.end() && it->second > 0 ? Fmt(100 * g.mean / it->second) + "%"
                                                     : std::string("—"))
         << " |";
    }
    md << "\n";
  }
  if (!pairs.empty()) {
    md << "\n## Differences between methods\n\n"
       << pct << "% percentile bootstrap CI of mean(A) − mean(B): seeds resampled with "
       << "replacement within each method, " << options.bootstrap.resamples << " resamples, "
       << "seed " << options.bootstrap.seed << ". A beats B when the CI lies above 0.\n\n"
       << "| task | A | B | A − B | " << pct << "% CI | verdict |\n|---|---|---|---:|---|---|\n";
    for (const auto& c : pairs) {
      md << "| " << Cell(c.task) << " | " << Cell(c.a) << " | " << Cell(c.b) << " | "
         << Fmt(c.ci.diff) << " | "
         << (c.valid ? "[" + Fmt(c.ci.low) + ", " + Fmt(c.ci.high) + "]" : std::string("—"))
         << " | " << Cell(verdict(c)) << " |\n";
    }
  }
  // Value accuracy: the relative bias of each estimate a run's values.csv holds.
  struct Estimate {
    const char* q;
    const char* g;
    const char* label;
  };
  const Estimate estimates[] = {
      {"q_theta", "mc_return", "Q_θ vs MC return of r̂ or true r (greedy policy)"},
      {"q_hat", "graph_mc_return", "Q̂ vs MC return of r̂ (graph states)"},
      {"graph_q_theta", "graph_mc_return", "Q_θ vs MC return of r̂ (graph states)"},
      {"q_min", "soft_mc_return", "min(Q_1, Q_2) vs soft MC return (r̂, or true r)"},
      {"q_xi", "mc_return", "Q_ξ vs MC return of r̂ (seer's conservative estimate)"}};
  std::ostringstream vmd;
  for (const auto& g : groups) {
    for (const auto& e : estimates) {
      std::vector<double> biases;
      for (const auto& r : runs) {
        if (r.task != g.task || r.method != g.method) continue;
        const double b = RelativeBias(r, e.q, e.g, options.values_from);
        if (std::isfinite(b)) biases.push_back(b);
      }
      if (biases.empty()) continue;
      vmd << "| " << Cell(g.task) << " | " << Cell(g.method) << " | " << e.label << " | "
          << biases.size() << " | " << Fmt(100 * Mean(biases)) << "% | "
          << (biases.size() > 1 ? Fmt(100 * SampleStd(biases)) + "%" : std::string("—")) << " |\n";
    }
  }
  for (const auto& r : runs) {
    if (!r.values_error.empty())
      vmd << "| " << Cell(r.task) << " | " << Cell(r.method)
          << " | unreadable: " << Cell(r.values_error) << " | | | |\n";
  }
  if (!vmd.str().empty()) {
    md << "\n## Value accuracy\n\nFrom each run's values.csv, evaluations at steps ≥ "
       << CsvNumber(options.values_from) << ": relative bias (Σ Q − Σ G) / |Σ G| over the "
       << "evaluations (positive: overestimation); mean and sample std over runs.\n\n"
       << "| task | method | estimate | runs | relative bias | std |\n"
       << "|---|---|---|---:|---:|---:|\n"
       << vmd.str();
  }
  // Wall time of the runs whose every session logged a duration.
  std::ostringstream wmd;
  for (const auto& g : groups) {
    std::vector<double> w;
    for (const auto& r : runs) {
      if (r.task == g.task && r.method == g.method && std::isfinite(r.wall_seconds)) {
        w.push_back(r.wall_seconds / 3600);
      }
    }
    if (w.empty()) continue;
    wmd << "| " << Cell(g.task) << " | " << Cell(g.method) << " | " << w.size() << " of " << g.n()
        << " | " << Fmt(Mean(w)) << " | " << (w.size() > 1 ? Fmt(SampleStd(w)) : std::string("—"))
        << " |\n";
  }
  if (!wmd.str().empty()) {
    md << "\n## Wall time\n\nHours per run, the sum of its training sessions' durations in "
       << "log.txt (runs with a session that logged none are left out).\n\n"
       << "| task | method | runs | hours | std |\n|---|---|---|---:|---:|\n"
       << wmd.str();
  }
  md << "\n## Runs\n\n| task | method | seed | evaluations | final score | hours | run |\n"
     << "|---|---|---|---:|---:|---:|---|\n";
  for (const auto& r : runs) {
    md << "| " << Cell(r.task) << " | " << Cell(r.method) << " | " << Cell(r.seed) << " | "
       << r.eval.rows.size() << " | " << Fmt(RunScore(r, options.metric, rule)) << " | "
       << (std::isfinite(r.wall_seconds) ? Fmt(r.wall_seconds / 3600) : std::string("—")) << " | "
       << Cell(r.dir) << " |\n";
  }

  // The same numbers at full precision: one CSV for the groups, one for the pairs.
  std::ostringstream csv, pcsv;
  csv << "task,method,n,mean,std\n";
  for (const auto& g : groups) {
    csv << CsvField(g.task) << "," << CsvField(g.method) << "," << g.n() << "," << CsvNumber(g.mean)
        << "," << CsvNumber(g.std) << "\n";
  }
  pcsv << "task,method_a,method_b,n_a,n_b,diff,ci_low,ci_high,verdict\n";
  std::map<std::pair<std::string, std::string>, int> n_of;
  for (const auto& g : groups) n_of[{g.task, g.method}] = g.n();
  for (const auto& c : pairs) {
    pcsv << CsvField(c.task) << "," << CsvField(c.a) << "," << CsvField(c.b) << ","
         << n_of[{c.task, c.a}] << "," << n_of[{c.task, c.b}] << "," << CsvNumber(c.ci.diff) << ","
         << (c.valid ? CsvNumber(c.ci.low) : "") << "," << (c.valid ? CsvNumber(c.ci.high) : "")
         << "," << CsvField(verdict(c)) << "\n";
  }
  WriteText(out_md, md.str());
  WriteText(Sibling(out_md, ".csv"), csv.str());
  WriteText(Sibling(out_md, "_pairs.csv"), pcsv.str());
  return md.str();
}

void PlotCurves(const std::vector<RunData>& runs, const PlotOptions& options,
                const std::string& out_png) {
  SEER_CHECK(!runs.empty()) << "no runs to plot";
  if (options.table != "eval.csv" && options.table != "values.csv" &&
      options.table != "updates.csv") {
    throw Error("--table: '" + options.table + "' is not eval.csv, values.csv or updates.csv");
  }
  const std::string gnuplot = FindProgram(options.gnuplot);
  if (gnuplot.empty()) {
    throw Error("gnuplot not found ('" + options.gnuplot + "'): install the Debian package " +
                "gnuplot-nox (scripts/setup.sh does)");
  }
  // task → method → runs.
  // From values.csv or updates.csv, runs without one (started before it existed, or with no
  // learner updates logged) are left out.
  std::map<std::string, std::map<std::string, std::vector<const RunData*>, NaturalStringLess>,
           NaturalStringLess>
      tasks;
  const bool from_eval = options.table == "eval.csv";
  auto table_of = [&](const RunData& r) -> const CsvTable& {
    if (options.table == "values.csv") return r.values;
    return options.table == "updates.csv" ? r.updates : r.eval;
  };
  for (const auto& r : runs) {
    if (from_eval || !table_of(r).columns.empty()) tasks[r.task][r.method].push_back(&r);
  }
  if (tasks.empty()) {
    throw Error("no run has a " + options.table + " (first: '" + runs.front().dir + "/" +
                options.table + "')");
  }

  // The data file: one gnuplot index block per (task, method), rows "step mean low high n" over
  // the steps that all of the group's runs evaluated.
  std::ostringstream dat;
  struct Line {
    std::string method;
    int index;
  };
  struct Panel {
    std::string task;
    std::vector<Line> lines;
    double random = NAN;  // the random policy's score, when the task's runs have one
  };
  std::vector<Panel> panels;
  int index = 0;
  for (const auto& [task, methods] : tasks) {
    panels.push_back({task, {}});
    if (from_eval) {
      std::vector<double> random;
      for (const auto& [method, group] : methods) {
        for (const RunData* r : group) {
          const int col = r->random_baseline.Column(options.metric);
          if (col >= 0 && !r->random_baseline.rows.empty()) {
            random.push_back(r->random_baseline.rows[0][col]);
          }
        }
      }
      if (!random.empty()) panels.back().random = Mean(random);
    }
    for (const auto& [method, group] : methods) {
      std::map<double, std::vector<double>> by_step;  // step → one value per run
      for (const RunData* r : group) {
        const CsvTable& table = table_of(*r);
        const int col = from_eval ? MetricColumn(*r, options.metric) : table.Column(options.metric);
        const int step_col = table.Column("step");
        if (col < 0 || step_col < 0) {
          throw Error("'" + r->dir + "/" + options.table + "': no column '" + options.metric +
                      "' (or no such file)");
        }
        std::map<double, double> values;  // a step evaluated twice: the last row counts
        for (const auto& row : table.rows) {
          if (std::isfinite(row[col])) values[row[step_col]] = row[col];
        }
        for (const auto& [step, v] : values) by_step[step].push_back(v);
      }
      dat << "# " << task << " / " << method << " (" << group.size() << " runs)\n";
      int rows = 0;
      for (const auto& [step, values] : by_step) {
        if (values.size() != group.size()) continue;  // not common to every run
        const double m = Mean(values), s = SampleStd(values);
        dat << CsvNumber(step) << " " << CsvNumber(m) << " " << CsvNumber(m - s) << " "
            << CsvNumber(m + s) << " " << values.size() << "\n";
        ++rows;
      }
      if (rows == 0) {
        throw Error("runs of " + task + " / " + method + " share no evaluation step (first: '" +
                    group.front()->dir + "')");
      }
      dat << "\n\n";
      panels.back().lines.push_back({method, index++});
    }
  }

  // The script: one panel per task (up to 3 across), a band and a line per method.
  const std::string dat_path = Sibling(out_png, ".dat"), gp_path = Sibling(out_png, ".gp");
  const int n = static_cast<int>(panels.size()), cols = std::min(n, 3);
  const int rows = (n + cols - 1) / cols;
  std::ostringstream gp;
  gp << "# Learning curves written by seer plot; run: gnuplot " << gp_path << "\n"
     << "set terminal pngcairo size " << cols * options.width << "," << rows * options.height
     << " font ',10'\n"
     << "set output " << GpQuote(out_png) << "\n"
     << "set multiplot layout " << rows << "," << cols << "\n"
     << "set key top left noenhanced\nset grid\nset xlabel 'step'\n"
     << "set ylabel " << GpQuote(options.metric) << " noenhanced\n"
     << "set style fill transparent solid 0.2 noborder\n";
  for (const auto& [task, lines, random] : panels) {
    gp << "set title " << GpQuote(task) << " noenhanced\nplot \\\n";
    if (std::isfinite(random)) {
      gp << "  " << CsvNumber(random) << " with lines dt 2 lw 2 lc rgb 'black' title "
         << GpQuote("uniform random policy (" + Fmt(random) + ")") << ", \\\n";
    }
    for (size_t i = 0; i < lines.size(); ++i) {
      const int color = static_cast<int>(i) + 1;
      gp << "  " << GpQuote(dat_path) << " index " << lines[i].index
         << " using 1:3:4 with filledcurves lc " << color << " notitle, \\\n"
         << "  " << GpQuote(dat_path) << " index " << lines[i].index
         << " using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc " << color << " title "
         << GpQuote(lines[i].method) << (i + 1 < lines.size() ? ", \\\n" : "\n");
    }
  }
  gp << "unset multiplot\n";
  WriteText(dat_path, dat.str());
  WriteText(gp_path, gp.str());

  // Draw; gnuplot's own messages go into the error when it fails.
  std::error_code ec;
  fs::remove(out_png, ec);
  const std::string cmd = ShellQuote(gnuplot) + " " + ShellQuote(gp_path) + " 2>&1";
  std::FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) throw Error("cannot run " + gnuplot);
  std::string output;
  char buf[4096];
  while (size_t got = std::fread(buf, 1, sizeof buf, pipe)) output.append(buf, got);
  const int status = pclose(pipe);
  if (status != 0 || !fs::is_regular_file(out_png) || fs::file_size(out_png) == 0) {
    throw Error("gnuplot failed on '" + gp_path + "' (status " + std::to_string(status) +
                "): " + output);
  }
}

}  // namespace seer
