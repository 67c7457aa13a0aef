// The trainer's side of a feedback session with a person (DESIGN §1b; docs/human.md): publish
// the pairs, wait until every pair is answered or the timeout passes, close the session (its
// unanswered pairs are withdrawn) and read its labels. Torch-free; the store is the only link
// to the label server, which may be another process.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "seer/human/label_store.h"
#include "seer/pref/label.h"

namespace seer {

struct CollectedSession {
  int64_t session_id = 0;
  std::vector<StoredLabel> labels;  // active labels in pair order (skips included)
  int64_t asked = 0, withdrawn = 0;
  bool timed_out = false;
};

// One look at `session_id` (already published): when every pair holds a label, `deadline`
// (seconds since the epoch; ≤ 0: none) has passed or it was closed elsewhere, closes it and
// returns its labels; nullopt while it is still being answered. Never blocks.
std::optional<CollectedSession> PollSession(LabelStore& store, int64_t session_id,
                                            double deadline);

// A person's answer as the preference label the reward model learns from.
Label ToLabel(Preference p);

// Seconds since the epoch (the store's clock).
double WallClock();

// Waits for `session_id` (already published) until every pair holds a label, `timeout_s`
// seconds have passed (≤ 0: no limit) or `keep_waiting` returns false; then closes it and
// returns its labels. Polls the store every `poll_s` seconds. A session closed by someone else
// meanwhile is read as it stands.
CollectedSession CollectSession(LabelStore& store, int64_t session_id, double timeout_s,
                                const std::function<bool()>& keep_waiting = nullptr,
                                double poll_s = 0.2);

}  // namespace seer
