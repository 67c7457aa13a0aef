// The durable label store shared by the label server and the trainer (DESIGN §1b; issue 20):
// one SQLite file in the run directory, WAL journal, one transaction per label. Torch-free.
//
// A feedback *session* publishes its *pairs* (two segments each, with the left/right swap the
// page will show, decided by the publisher). A person's answer is a *label* row: the pair, the
// labeller (from the login session, never from a request body), the choice as shown on screen,
// the preference it means once the swap is undone, and when the pair was shown and answered. A
// label is "given" once AddLabel has committed. Undo writes a *retraction* row (kept for audit)
// and frees the pair to be labelled once more, only while its session is open. Any other second
// label of a pair is a conflict (the server answers 409). Closing a session withdraws the pairs
// still unanswered; the trainer reads a session's labels only after it has closed.
// Each segment's frames (a PNG sprite sheet) are stored with its pair, in the same transaction,
// and served by pair id only (docs/human.md).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;

namespace seer {

// A segment as the store knows it: which stored episode, from which step, how many steps.
struct SegmentRef {
  int64_t episode_id = 0;
  int64_t start = 0;
  int64_t length = 0;
};

// What the labeller pressed, in screen terms.
enum class ScreenChoice { kLeft, kRight, kEqual, kSkip };
// What it means for the pair as published (segment 1 vs segment 2), the swap undone.
enum class Preference { kFirst, kSecond, kEqual, kSkip };

// The parsers name what they got; they throw seer::Error on anything else.
ScreenChoice ParseScreenChoice(const std::string& s);  // "left" | "right" | "equal" | "skip"
const char* ToString(ScreenChoice c);
const char* ToString(Preference p);
// The preference a screen choice means when the page showed segment 2 on the left (`swapped`).
Preference ToPreference(ScreenChoice c, bool swapped);

// A segment's frames as the page draws them: `frames` images of width × height stacked top to
// bottom in one PNG (a sprite sheet), frame k at rows [k·height, (k+1)·height).
struct Clip {
  int width = 0, height = 0, frames = 0;
  std::vector<uint8_t> png;
};

struct PairSpec {
  SegmentRef first, second;  // segment 1 and segment 2 of the pair, in the trainer's order
  bool swapped = false;      // the page shows segment 2 on the left
  std::optional<int64_t> gold_of;  // a repeat of this earlier pair (consistency check)
  std::optional<double> model_p;   // the reward model's P(segment 1 ≻ segment 2) at publish
  // Stored frames of each segment (the server serves them by pair id; see docs/human.md).
  std::optional<Clip> first_clip, second_clip;
  // The publisher's own record of each segment (opaque to the store and never served): a
  // restarted trainer rebuilds the pairs it published from these, whatever it holds in memory.
  std::optional<std::vector<uint8_t>> first_data, second_data;
};

struct StoredPair {
  int64_t id = 0;
  int64_t session_id = 0;
  int64_t position = 0;  // index within its session
  PairSpec spec;
  bool withdrawn = false;  // unanswered when its session closed
};

struct StoredLabel {
  int64_t id = 0;
  int64_t pair_id = 0;
  std::string labeller;
  ScreenChoice choice = ScreenChoice::kSkip;
  Preference preference = Preference::kSkip;
  double shown_at = 0, answered_at = 0;  // seconds since the epoch
};

enum class StoreResult {
  kOk,
  kConflict,       // the pair already holds a label (409)
  kNoSuchPair,     // unknown pair id (404)
  kSessionClosed,  // its session is closed: no labels, no undo (409)
  kNothingToUndo,  // undo of a pair without a label by this labeller (409)
};
const char* ToString(StoreResult r);

class LabelStore {
 public:
  // Opens (creating when missing) the store at `path`; throws seer::Error naming the file on
  // failure or when the file is not a label store of this format.
  static LabelStore Open(const std::string& path);
  LabelStore(LabelStore&&) noexcept;
  LabelStore& operator=(LabelStore&&) noexcept;
  ~LabelStore();

  // Publishes a session opened at environment step `step`, with its pairs in order; returns its id.
  int64_t PublishSession(int64_t step, const std::vector<PairSpec>& pairs, double now);
  // Closes the session (idempotent): its unanswered pairs are withdrawn.
  void CloseSession(int64_t session_id, double now);
  bool SessionOpen(int64_t session_id) const;
  // The newest open session, if any.
  std::optional<int64_t> OpenSession() const;
  // The first session published at environment step `step`, if any (a session's identity for
  // the trainer: a resumed run that reaches the step again reuses it).
  std::optional<int64_t> SessionAtStep(int64_t step) const;
  // Session ids in publishing order (session k of n is the k-th of these).
  std::vector<int64_t> Sessions() const;

  std::optional<StoredPair> Pair(int64_t pair_id) const;
  std::vector<StoredPair> SessionPairs(int64_t session_id) const;
  // The first pair of the session, in order, that holds no active label and is not withdrawn.
  std::optional<StoredPair> NextUnlabelled(int64_t session_id) const;
  // Up to `limit` such pairs, in order, from position `from_position` on.
  std::vector<StoredPair> Unlabelled(int64_t session_id, int64_t limit,
                                     int64_t from_position = 0) const;
  // The stored frames of segment 1 (`second` false) or 2 of a pair; nullopt when none.
  std::optional<Clip> PairClip(int64_t pair_id, bool second) const;
  // The publisher's record of segment 1 (`second` false) or 2 of a pair; nullopt when none.
  std::optional<std::vector<uint8_t>> PairSegmentData(int64_t pair_id, bool second) const;

  // One label, one transaction. The preference follows from the pair's swap.
  StoreResult AddLabel(int64_t pair_id, const std::string& labeller, ScreenChoice choice,
                       double shown_at, double answered_at, int64_t* label_id = nullptr);
  // Retracts `labeller`'s active label of the pair (a retraction row; the label row stays).
  StoreResult Undo(int64_t pair_id, const std::string& labeller, double now);

  // The active (not retracted) labels of a session, in pair order.
  std::vector<StoredLabel> SessionLabels(int64_t session_id) const;
  // Label counts over all sessions: given (active, not skip), skipped, retracted.
  struct Counts {
    int64_t labels = 0, skips = 0, retractions = 0;
  };
  Counts CountLabels() const;
  // A session's progress: pairs asked, answered (labels + skips), of which skips.
  struct Progress {
    int64_t asked = 0, answered = 0, skips = 0, withdrawn = 0;
  };
  Progress SessionProgress(int64_t session_id) const;
  // Consistency on repeat (gold) pairs: both the pair and its original answered decisively
  // (first / second / equal); `agreed` of them gave the same preference.
  struct Agreement {
    int64_t compared = 0, agreed = 0;
  };
  Agreement GoldConsistency() const;
  // The reward model's agreement with the decisive (first / second) labels of pairs published
  // with a model probability: `agreed` where P(first ≻ second) > 0.5 matched the label.
  Agreement ModelAgreement() const;

  // Every active label with its pair, in label order (exports).
  struct Row {
    StoredPair pair;
    StoredLabel label;
  };
  std::vector<Row> AllLabels() const;
  // Every row of every table in a fixed order, as text: equal stores give equal dumps (tests hash
  // it to show that a rejected request changed nothing).
  std::string Dump() const;

 private:
  explicit LabelStore(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace seer
