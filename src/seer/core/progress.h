// Training progress display.
//
// On a terminal: one live line rewritten in place (steps, steps/s, ETA, last evaluation return,
// feedback used). Otherwise (a pipe, a CI log): a plain line every `plain_every_seconds`.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

namespace seer {

class Progress {
 public:
  Progress(int64_t total_steps, int64_t start_step, std::FILE* out, bool live,
           double plain_every_seconds = 30.0);

  // Cheap to call every step: prints at most every 0.25 s (live) or every plain_every_seconds.
  void Update(int64_t step, std::optional<double> last_eval_return, int64_t feedback_used,
              int64_t feedback_budget);
  // Ends the live line.
  void Finish();
  // The text of the status line for these values (used by Update and by tests).
  std::string Line(int64_t step, std::optional<double> last_eval_return, int64_t feedback_used,
                   int64_t feedback_budget) const;

  // Whether `out` is a terminal.
  static bool IsTerminal(std::FILE* out);

 private:
  using Clock = std::chrono::steady_clock;
  int64_t total_, start_step_;
  std::FILE* out_;
  bool live_;
  double plain_every_;
  Clock::time_point start_, last_print_;
  int64_t calls_ = 0;
  bool printed_live_ = false;
};

// "1h02m03s", "4m05s", "12s".
std::string FormatDuration(double seconds);

}  // namespace seer
