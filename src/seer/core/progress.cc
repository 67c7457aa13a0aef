#include "seer/core/progress.h"

#include <unistd.h>

#include <cmath>

namespace seer {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const int64_t s = static_cast<int64_t>(seconds + 0.5);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm%02lds", s / 3600, (s / 60) % 60, s % 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%lds", s);
  }
  return buf;
}

Progress::Progress(int64_t total_steps, int64_t start_step, std::FILE* out, bool live,
                   double plain_every_seconds)
    : total_(total_steps),
      start_step_(start_step),
      out_(out),
      live_(live),
      plain_every_(plain_every_seconds),
      start_(Clock::now()),
      last_print_(start_) {}

bool Progress::IsTerminal(std::FILE* out) { return ::isatty(::fileno(out)) == 1; }

std::string Progress::Line(int64_t step, std::optional<double> last_eval_return,
                           int64_t feedback_used, int64_t feedback_budget) const {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(step - start_step_) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - step) / rate : NAN;
  char buf[256];
  std::string eval = last_eval_return ? std::to_string(*last_eval_return) : "-";
  if (last_eval_return) {
    char e[32];
    std::snprintf(e, sizeof(e), "%.2f", *last_eval_return);
    eval = e;
  }
  std::snprintf(buf, sizeof(buf),
                "step %ld/%ld (%.0f%%) | %.0f steps/s | ETA %s | eval return %s | feedback %ld/%ld",
                step, total_, total_ > 0 ? 100.0 * step / total_ : 0.0, rate,
                FormatDuration(eta).c_str(), eval.c_str(), feedback_used, feedback_budget);
  return buf;
}

void Progress::Update(int64_t step, std::optional<double> last_eval_return, int64_t feedback_used,
                      int64_t feedback_budget) {
  // Look at the clock only every 64 calls: Update is called once per environment step.
  if ((++calls_ & 63) != 0 && step != total_) return;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since < (live_ ? 0.25 : plain_every_) && step != total_) return;
  last_print_ = now;
  const std::string line = Line(step, last_eval_return, feedback_used, feedback_budget);
  if (live_) {
    std::fprintf(out_, "\r\033[2K%s", line.c_str());
    printed_live_ = true;
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
}

void Progress::Finish() {
  if (live_ && printed_live_) {
    std::fputc('\n', out_);
    std::fflush(out_);
    printed_live_ = false;
  }
}

}  // namespace seer
