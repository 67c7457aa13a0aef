#include "seer/core/run_dir.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <vector>

#include "seer/core/error.h"
#include "seer/core/fs.h"

namespace fs = std::filesystem;

namespace seer {

namespace {

// Takes RUN/lock (flock, held until the process ends, released by the kernel even after
// kill -9): one process at a time writes a run directory. Returns the descriptor.
int LockRun(const std::string& path) {
  const std::string lock = path + "/lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw Error("cannot open '" + lock + "'");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    throw Error("run directory '" + path +
                "' is in use by another seer process (it holds " + lock + "); wait for it to "
                "stop, or stop it (Ctrl-C checkpoints), then resume");
  }
  return fd;
}

}  // namespace

RunDir RunDir::Create(const std::string& root, const std::string& task, const std::string& method,
                      const std::string& name) {
  for (const auto* part : {&task, &method, &name}) {
    if (part->empty() || part->find('/') != std::string::npos || *part == "." || *part == "..") {
      throw Error("run directory part '" + *part + "' must be a plain, non-empty name");
    }
  }
  const fs::path p = fs::path(root) / task / method / name;
  if (fs::exists(p)) {
    throw Error("run directory '" + p.string() +
                "' already exists; resume it with --resume or choose another name=");
  }
  std::error_code ec;
  fs::create_directories(p / "checkpoints", ec);
  if (ec) throw Error("cannot create run directory '" + p.string() + "': " + ec.message());
  RunDir r;
  r.path_ = p.string();
  r.lock_fd_ = LockRun(r.path_);
  r.log_ = std::fopen(r.File("log.txt").c_str(), "w");
  if (!r.log_) throw Error("cannot create '" + r.File("log.txt") + "'");
  return r;
}

RunDir RunDir::Open(const std::string& path) {
  RunDir r = Inspect(path);
  r.lock_fd_ = LockRun(r.path_);
  // A write killed half-way leaves its temp file; none is ever a checkpoint.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(r.checkpoint_dir(), ec)) {
    if (e.path().extension() == ".tmp") fs::remove(e.path(), ec);
  }
  r.log_ = std::fopen(r.File("log.txt").c_str(), "a");
  if (!r.log_) throw Error("cannot open '" + r.File("log.txt") + "'");
  return r;
}

RunDir RunDir::Inspect(const std::string& path) {
  const fs::path p(path);
  if (!fs::is_directory(p)) throw Error("--resume: '" + path + "' is not a directory");
  for (const char* f : {"config.yaml", "train.csv", "eval.csv", "checkpoints"}) {
    if (!fs::exists(p / f)) {
      throw Error("--resume: '" + path + "' is not a run directory (no " + f + ")");
    }
  }
  RunDir r;
  r.path_ = p.string();
  while (r.path_.size() > 1 && r.path_.back() == '/') r.path_.pop_back();
  return r;
}

RunDir::RunDir(RunDir&& o) noexcept
    : path_(std::move(o.path_)), log_(o.log_), lock_fd_(o.lock_fd_) {
  o.log_ = nullptr;
  o.lock_fd_ = -1;
}
RunDir& RunDir::operator=(RunDir&& o) noexcept {
  std::swap(path_, o.path_);
  std::swap(log_, o.log_);
  std::swap(lock_fd_, o.lock_fd_);
  return *this;
}
RunDir::~RunDir() {
  if (log_) std::fclose(log_);
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

std::optional<std::string> RunDir::LatestCheckpoint() const {
  const std::string latest = checkpoint_dir() + "/LATEST";
  if (!fs::exists(latest)) return std::nullopt;
  std::string name = ReadTextFile(latest);
  while (!name.empty() && (name.back() == '\n' || name.back() == ' ')) name.pop_back();
  const std::string file = checkpoint_dir() + "/" + name;
  if (name.empty() || !fs::exists(file)) {
    throw Error("'" + latest + "' names a checkpoint that does not exist: '" + name + "'");
  }
  return file;
}

namespace {
// step_<N>.ckpt files of `dir` as (N, path), in increasing N.
std::vector<std::pair<int64_t, fs::path>> StepCheckpoints(const std::string& dir) {
  std::vector<std::pair<int64_t, fs::path>> ckpts;
  if (!fs::is_directory(dir)) return ckpts;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string f = e.path().filename().string();
    if (f.rfind("step_", 0) != 0 || e.path().extension() != ".ckpt") continue;
    const std::string digits = f.substr(5, f.size() - 5 - 5);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    ckpts.emplace_back(std::stoll(digits), e.path());
  }
  std::sort(ckpts.begin(), ckpts.end());
  return ckpts;
}
}  // namespace

std::vector<RunDir::Candidate> RunDir::CheckpointCandidates() const {
  std::vector<Candidate> out;
  const std::string latest = checkpoint_dir() + "/LATEST";
  std::string named;
  if (fs::exists(latest)) {
    std::string name = ReadTextFile(latest);
    while (!name.empty() && (name.back() == '\n' || name.back() == ' ')) name.pop_back();
    if (!name.empty()) {
      named = checkpoint_dir() + "/" + name;
      out.push_back({named, !fs::exists(named)});
    }
  }
  const auto ckpts = StepCheckpoints(checkpoint_dir());
  for (auto it = ckpts.rbegin(); it != ckpts.rend(); ++it) {
    if (it->second.string() != named) out.push_back({it->second.string(), false});
  }
  return out;
}

void RunDir::CommitCheckpoint(const std::string& file, int keep) {
  const std::string name = fs::path(file).filename().string();
  WriteFileAtomic(checkpoint_dir() + "/LATEST", name + "\n");
  // Remove the oldest step_*.ckpt beyond `keep` (never the one just committed).
  const auto ckpts = StepCheckpoints(checkpoint_dir());
  for (size_t i = 0; i + keep < ckpts.size(); ++i) {
    if (ckpts[i].second.filename() != name) fs::remove(ckpts[i].second);
  }
}

void RunDir::Log(const std::string& line) {
  if (!log_) return;
  std::fputs(line.c_str(), log_);
  if (line.empty() || line.back() != '\n') std::fputc('\n', log_);
  std::fflush(log_);
}

std::string DefaultRunName(int64_t seed) {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y%m%d-%H%M%S", &tm);
  return std::string(buf) + "_seed" + std::to_string(seed);
}

RunDir::IntactCheckpoint RunDir::OpenNewestIntactCheckpoint() const {
  const auto candidates = CheckpointCandidates();
  if (candidates.empty()) {
    throw Error("--resume: '" + path_ + "' has no checkpoint yet; start it again instead");
  }
  std::vector<std::string> tried, damaged;
  for (const auto& c : candidates) {
    if (c.missing) {
      tried.push_back(c.path + ": named by checkpoints/LATEST but missing");
      continue;
    }
    try {
      IntactCheckpoint found{ArchiveReader::Load(c.path), std::move(tried)};
      for (const auto& path : damaged) {
        std::error_code ec;
        std::filesystem::rename(path, path + ".damaged", ec);
      }
      return found;
    } catch (const Error& e) {
      tried.push_back(c.path + ": " + e.what());
      damaged.push_back(c.path);
    }
  }
  std::string list;
  for (const auto& t : tried) list += "\n  " + t;
  throw Error("--resume: no intact checkpoint in '" + path_ + "'; tried:" + list);
}

}  // namespace seer
