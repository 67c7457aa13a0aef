#include "seer/human/label_store.h"

#include <sqlite3.h>

#include <chrono>
#include <thread>
#include <utility>

#include "seer/core/error.h"

namespace seer {

namespace {

constexpr const char* kFormat = "seer-labels-2";

// The schema. A pair holds at most one active label (the partial unique index); a retraction
// marks its label retracted and keeps both rows.
constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS sessions(
  id INTEGER PRIMARY KEY, step INTEGER NOT NULL, opened_at REAL NOT NULL, closed_at REAL);
CREATE TABLE IF NOT EXISTS pairs(
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id),
  position INTEGER NOT NULL,
  first_episode INTEGER NOT NULL, first_start INTEGER NOT NULL, first_length INTEGER NOT NULL,
  second_episode INTEGER NOT NULL, second_start INTEGER NOT NULL, second_length INTEGER NOT NULL,
  swapped INTEGER NOT NULL CHECK (swapped IN (0, 1)),
  gold_of INTEGER REFERENCES pairs(id),
  withdrawn INTEGER NOT NULL DEFAULT 0 CHECK (withdrawn IN (0, 1)),
  model_p REAL,
  UNIQUE (session_id, position));
CREATE TABLE IF NOT EXISTS clips(
  pair_id INTEGER NOT NULL REFERENCES pairs(id),
  side INTEGER NOT NULL CHECK (side IN (1, 2)),
  width INTEGER NOT NULL, height INTEGER NOT NULL, frames INTEGER NOT NULL,
  png BLOB NOT NULL,
  PRIMARY KEY (pair_id, side));
CREATE TABLE IF NOT EXISTS segment_data(
  pair_id INTEGER NOT NULL REFERENCES pairs(id),
  side INTEGER NOT NULL CHECK (side IN (1, 2)),
  data BLOB NOT NULL,
  PRIMARY KEY (pair_id, side));
CREATE TABLE IF NOT EXISTS labels(
  id INTEGER PRIMARY KEY,
  pair_id INTEGER NOT NULL REFERENCES pairs(id),
  session_id INTEGER NOT NULL REFERENCES sessions(id),
  labeller TEXT NOT NULL,
  choice TEXT NOT NULL CHECK (choice IN ('left', 'right', 'equal', 'skip')),
  preference TEXT NOT NULL CHECK (preference IN ('first', 'second', 'equal', 'skip')),
  shown_at REAL NOT NULL, answered_at REAL NOT NULL,
  retracted INTEGER NOT NULL DEFAULT 0 CHECK (retracted IN (0, 1)));
CREATE UNIQUE INDEX IF NOT EXISTS one_active_label ON labels(pair_id) WHERE retracted = 0;
CREATE INDEX IF NOT EXISTS active_labels_by_session ON labels(session_id) WHERE retracted = 0;
CREATE TABLE IF NOT EXISTS retractions(
  id INTEGER PRIMARY KEY,
  label_id INTEGER NOT NULL UNIQUE REFERENCES labels(id),
  labeller TEXT NOT NULL, at REAL NOT NULL);
)sql";

// A prepared statement, finalized on scope exit; Bind* take 1-based positions as SQLite does.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& path) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) Fail("prepare");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int i, int64_t v) {
    sqlite3_bind_int64(stmt_, i, v);
    return *this;
  }
  Statement& Bind(int i, double v) {
    sqlite3_bind_double(stmt_, i, v);
    return *this;
  }
  Statement& Bind(int i, const std::string& v) {
    sqlite3_bind_text(stmt_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& Bind(int i, const std::vector<uint8_t>& v) {
    sqlite3_bind_blob(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& BindNull(int i) {
    sqlite3_bind_null(stmt_, i);
    return *this;
  }
  // Steps once: true while a row is available. A constraint violation returns false with
  // `constraint` set (when given); any other error throws.
  bool Step(bool* constraint = nullptr) {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    if (constraint && (rc & 0xff) == SQLITE_CONSTRAINT) {
      *constraint = true;
      return false;
    }
    Fail("step");
    return false;
  }
  int64_t Int(int col) const { return sqlite3_column_int64(stmt_, col); }
  double Real(int col) const { return sqlite3_column_double(stmt_, col); }
  bool IsNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  std::string Text(int col) const {
    const auto* t = sqlite3_column_text(stmt_, col);
    return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
  }
  std::vector<uint8_t> Blob(int col) const {
    const auto* b = static_cast<const uint8_t*>(sqlite3_column_blob(stmt_, col));
    return b ? std::vector<uint8_t>(b, b + sqlite3_column_bytes(stmt_, col))
             : std::vector<uint8_t>();
  }
  int Columns() const { return sqlite3_column_count(stmt_); }

 private:
  [[noreturn]] void Fail(const char* what) const {
    throw Error("label store '" + path_ + "': " + what + ": " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  const std::string& path_;
};

void Exec(sqlite3* db, const char* sql, const std::string& path) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw Error("label store '" + path + "': " + msg);
  }
}

// Exec, retried while another connection holds the lock. Switching a new file to WAL needs an
// exclusive lock, and SQLite can answer SQLITE_BUSY there without calling the busy handler: two
// processes opening a fresh store at once (the trainer creating it, `label serve` starting)
// would otherwise see "database is locked".
void ExecRetryingWhileLocked(sqlite3* db, const char* sql, const std::string& path) {
  for (int attempt = 0;; ++attempt) {
    char* err = nullptr;
    const int rc = sqlite3_exec(db, sql, nullptr, nullptr, &err);
    if (rc == SQLITE_OK) return;
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    const int primary = rc & 0xff;
    if ((primary != SQLITE_BUSY && primary != SQLITE_LOCKED) || attempt >= 400) {
      throw Error("label store '" + path + "': " + msg);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(25));  // up to 10 s in all
  }
}

// BEGIN IMMEDIATE … COMMIT, rolled back when the scope is left without Commit().
class Transaction {
 public:
  Transaction(sqlite3* db, const std::string& path) : db_(db), path_(path) {
    Exec(db_, "BEGIN IMMEDIATE", path_);
  }
  ~Transaction() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void Commit() {
    Exec(db_, "COMMIT", path_);
    done_ = true;
  }

 private:
  sqlite3* db_;
  const std::string& path_;
  bool done_ = false;
};

Preference ParsePreference(const std::string& s) {
  if (s == "first") return Preference::kFirst;
  if (s == "second") return Preference::kSecond;
  if (s == "equal") return Preference::kEqual;
  return Preference::kSkip;
}

constexpr const char* kPairColumns =
    "id, session_id, position, first_episode, first_start, first_length, second_episode, "
    "second_start, second_length, swapped, gold_of, withdrawn, model_p";

StoredPair ReadPair(const Statement& s) {
  StoredPair p;
  p.id = s.Int(0);
  p.session_id = s.Int(1);
  p.position = s.Int(2);
  p.spec.first = {s.Int(3), s.Int(4), s.Int(5)};
  p.spec.second = {s.Int(6), s.Int(7), s.Int(8)};
  p.spec.swapped = s.Int(9) != 0;
  if (!s.IsNull(10)) p.spec.gold_of = s.Int(10);
  p.withdrawn = s.Int(11) != 0;
  if (!s.IsNull(12)) p.spec.model_p = s.Real(12);
  return p;
}

}  // namespace

ScreenChoice ParseScreenChoice(const std::string& s) {
  if (s == "left") return ScreenChoice::kLeft;
  if (s == "right") return ScreenChoice::kRight;
  if (s == "equal") return ScreenChoice::kEqual;
  if (s == "skip") return ScreenChoice::kSkip;
  throw Error("label choice '" + s + "' is not one of: left, right, equal, skip");
}

const char* ToString(ScreenChoice c) {
  switch (c) {
    case ScreenChoice::kLeft: return "left";
    case ScreenChoice::kRight: return "right";
    case ScreenChoice::kEqual: return "equal";
    case ScreenChoice::kSkip: return "skip";
  }
  return "skip";
}

const char* ToString(Preference p) {
  switch (p) {
    case Preference::kFirst: return "first";
    case Preference::kSecond: return "second";
    case Preference::kEqual: return "equal";
    case Preference::kSkip: return "skip";
  }
  return "skip";
}

Preference ToPreference(ScreenChoice c, bool swapped) {
  switch (c) {
    case ScreenChoice::kLeft: return swapped ? Preference::kSecond : Preference::kFirst;
    case ScreenChoice::kRight: return swapped ? Preference::kFirst : Preference::kSecond;
    case ScreenChoice::kEqual: return Preference::kEqual;
    case ScreenChoice::kSkip: return Preference::kSkip;
  }
  return Preference::kSkip;
}

const char* ToString(StoreResult r) {
  switch (r) {
    case StoreResult::kOk: return "ok";
    case StoreResult::kConflict: return "the pair already holds a label";
    case StoreResult::kNoSuchPair: return "no such pair";
    case StoreResult::kSessionClosed: return "the pair's session is closed";
    case StoreResult::kNothingToUndo: return "no label of this labeller to undo";
  }
  return "?";
}

LabelStore LabelStore::Open(const std::string& path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw Error("cannot open label store '" + path + "': " + msg);
  }
  LabelStore store(db, path);
  // Several processes share the file (server, trainer): wait for each other's transactions.
  sqlite3_busy_timeout(db, 10000);
  ExecRetryingWhileLocked(
      db, "PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;", path);
  {
    Transaction t(db, store.path_);
    Exec(db, kSchema, store.path_);
    Statement(db, "INSERT OR IGNORE INTO meta(key, value) VALUES('format', ?)", store.path_)
        .Bind(1, std::string(kFormat))
        .Step();
    t.Commit();
  }
  Statement f(db, "SELECT value FROM meta WHERE key = 'format'", store.path_);
  if (!f.Step() || f.Text(0) != kFormat) {
    throw Error("'" + path + "' is not a seer label store of format " + kFormat);
  }
  return store;
}

LabelStore::LabelStore(LabelStore&& o) noexcept : db_(o.db_), path_(std::move(o.path_)) {
  o.db_ = nullptr;
}
LabelStore& LabelStore::operator=(LabelStore&& o) noexcept {
  std::swap(db_, o.db_);
  std::swap(path_, o.path_);
  return *this;
}
LabelStore::~LabelStore() {
  if (db_) sqlite3_close(db_);
}

int64_t LabelStore::PublishSession(int64_t step, const std::vector<PairSpec>& pairs, double now) {
  Transaction t(db_, path_);
  Statement(db_, "INSERT INTO sessions(step, opened_at) VALUES(?, ?)", path_)
      .Bind(1, step)
      .Bind(2, now)
      .Step();
  const int64_t session = sqlite3_last_insert_rowid(db_);
  for (size_t i = 0; i < pairs.size(); ++i) {
    const PairSpec& p = pairs[i];
    Statement s(db_,
                "INSERT INTO pairs(session_id, position, first_episode, first_start, "
                "first_length, second_episode, second_start, second_length, swapped, gold_of, "
                "model_p) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                path_);
    s.Bind(1, session)
        .Bind(2, static_cast<int64_t>(i))
        .Bind(3, p.first.episode_id)
        .Bind(4, p.first.start)
        .Bind(5, p.first.length)
        .Bind(6, p.second.episode_id)
        .Bind(7, p.second.start)
        .Bind(8, p.second.length)
        .Bind(9, static_cast<int64_t>(p.swapped));
    if (p.gold_of) s.Bind(10, *p.gold_of);
    else s.BindNull(10);
    if (p.model_p) s.Bind(11, *p.model_p);
    else s.BindNull(11);
    s.Step();
    // The segments' frames, in the same transaction: a pair is never visible without them.
    const int64_t pair_id = sqlite3_last_insert_rowid(db_);
    for (int side = 1; side <= 2; ++side) {
      const auto& clip = side == 1 ? p.first_clip : p.second_clip;
      if (!clip) continue;
      Statement(db_,
                "INSERT INTO clips(pair_id, side, width, height, frames, png) "
                "VALUES(?, ?, ?, ?, ?, ?)",
                path_)
          .Bind(1, pair_id)
          .Bind(2, static_cast<int64_t>(side))
          .Bind(3, static_cast<int64_t>(clip->width))
          .Bind(4, static_cast<int64_t>(clip->height))
          .Bind(5, static_cast<int64_t>(clip->frames))
          .Bind(6, clip->png)
          .Step();
    }
    for (int side = 1; side <= 2; ++side) {
      const auto& data = side == 1 ? p.first_data : p.second_data;
      if (!data) continue;
      Statement(db_, "INSERT INTO segment_data(pair_id, side, data) VALUES(?, ?, ?)", path_)
          .Bind(1, pair_id)
          .Bind(2, static_cast<int64_t>(side))
          .Bind(3, *data)
          .Step();
    }
  }
  t.Commit();
  return session;
}

void LabelStore::CloseSession(int64_t session_id, double now) {
  Transaction t(db_, path_);
  Statement(db_, "UPDATE sessions SET closed_at = ? WHERE id = ? AND closed_at IS NULL", path_)
      .Bind(1, now)
      .Bind(2, session_id)
      .Step();
  Statement(db_,
            "UPDATE pairs SET withdrawn = 1 WHERE session_id = ? AND id NOT IN "
            "(SELECT pair_id FROM labels WHERE retracted = 0)",
            path_)
      .Bind(1, session_id)
      .Step();
  t.Commit();
}

bool LabelStore::SessionOpen(int64_t session_id) const {
  Statement s(db_, "SELECT closed_at IS NULL FROM sessions WHERE id = ?", path_);
  s.Bind(1, session_id);
  return s.Step() && s.Int(0) != 0;
}

std::optional<int64_t> LabelStore::OpenSession() const {
  Statement s(db_, "SELECT id FROM sessions WHERE closed_at IS NULL ORDER BY id DESC LIMIT 1",
              path_);
  if (!s.Step()) return std::nullopt;
  return s.Int(0);
}

std::optional<int64_t> LabelStore::SessionAtStep(int64_t step) const {
  Statement s(db_, "SELECT id FROM sessions WHERE step = ? ORDER BY id LIMIT 1", path_);
  s.Bind(1, step);
  if (!s.Step()) return std::nullopt;
  return s.Int(0);
}

std::vector<int64_t> LabelStore::Sessions() const {
  Statement s(db_, "SELECT id FROM sessions ORDER BY id", path_);
  std::vector<int64_t> out;
  while (s.Step()) out.push_back(s.Int(0));
  return out;
}

std::optional<StoredPair> LabelStore::Pair(int64_t pair_id) const {
  Statement s(db_, (std::string("SELECT ") + kPairColumns + " FROM pairs WHERE id = ?").c_str(),
              path_);
  s.Bind(1, pair_id);
  if (!s.Step()) return std::nullopt;
  return ReadPair(s);
}

std::vector<StoredPair> LabelStore::SessionPairs(int64_t session_id) const {
  Statement s(db_,
              (std::string("SELECT ") + kPairColumns +
               " FROM pairs WHERE session_id = ? ORDER BY position")
                  .c_str(),
              path_);
  s.Bind(1, session_id);
  std::vector<StoredPair> out;
  while (s.Step()) out.push_back(ReadPair(s));
  return out;
}

std::optional<StoredPair> LabelStore::NextUnlabelled(int64_t session_id) const {
  Statement s(db_,
              (std::string("SELECT ") + kPairColumns +
               " FROM pairs WHERE session_id = ? AND withdrawn = 0 AND id NOT IN "
               "(SELECT pair_id FROM labels WHERE retracted = 0) ORDER BY position LIMIT 1")
                  .c_str(),
              path_);
  s.Bind(1, session_id);
  if (!s.Step()) return std::nullopt;
  return ReadPair(s);
}

std::vector<StoredPair> LabelStore::Unlabelled(int64_t session_id, int64_t limit,
                                               int64_t from_position) const {
  // Walks the session's pairs in order from `from_position`, probing the active-label index.
  Statement s(db_,
              (std::string("SELECT ") + kPairColumns +
               " FROM pairs p WHERE session_id = ? AND position >= ? AND withdrawn = 0 AND NOT "
               "EXISTS (SELECT 1 FROM labels l WHERE l.pair_id = p.id AND l.retracted = 0) "
               "ORDER BY position LIMIT ?")
                  .c_str(),
              path_);
  s.Bind(1, session_id).Bind(2, from_position).Bind(3, limit);
  std::vector<StoredPair> out;
  while (s.Step()) out.push_back(ReadPair(s));
  return out;
}

std::optional<Clip> LabelStore::PairClip(int64_t pair_id, bool second) const {
  Statement s(db_,
              "SELECT width, height, frames, png FROM clips WHERE pair_id = ? AND side = ?",
              path_);
  s.Bind(1, pair_id).Bind(2, static_cast<int64_t>(second ? 2 : 1));
  if (!s.Step()) return std::nullopt;
  Clip c;
  c.width = static_cast<int>(s.Int(0));
  c.height = static_cast<int>(s.Int(1));
  c.frames = static_cast<int>(s.Int(2));
  c.png = s.Blob(3);
  return c;
}

std::optional<std::vector<uint8_t>> LabelStore::PairSegmentData(int64_t pair_id,
                                                                bool second) const {
  Statement s(db_, "SELECT data FROM segment_data WHERE pair_id = ? AND side = ?", path_);
  s.Bind(1, pair_id).Bind(2, static_cast<int64_t>(second ? 2 : 1));
  if (!s.Step()) return std::nullopt;
  return s.Blob(0);
}

StoreResult LabelStore::AddLabel(int64_t pair_id, const std::string& labeller,
                                 ScreenChoice choice, double shown_at, double answered_at,
                                 int64_t* label_id) {
  Transaction t(db_, path_);
  const auto pair = Pair(pair_id);
  if (!pair) return StoreResult::kNoSuchPair;
  if (pair->withdrawn || !SessionOpen(pair->session_id)) return StoreResult::kSessionClosed;
  Statement s(db_,
              "INSERT INTO labels(pair_id, session_id, labeller, choice, preference, shown_at, "
              "answered_at) VALUES(?, ?, ?, ?, ?, ?, ?)",
              path_);
  s.Bind(1, pair_id)
      .Bind(2, pair->session_id)
      .Bind(3, labeller)
      .Bind(4, std::string(ToString(choice)))
      .Bind(5, std::string(ToString(ToPreference(choice, pair->spec.swapped))))
      .Bind(6, shown_at)
      .Bind(7, answered_at);
  bool constraint = false;
  s.Step(&constraint);
  if (constraint) return StoreResult::kConflict;  // another active label: rolled back
  if (label_id) *label_id = sqlite3_last_insert_rowid(db_);
  t.Commit();
  return StoreResult::kOk;
}

StoreResult LabelStore::Undo(int64_t pair_id, const std::string& labeller, double now) {
  Transaction t(db_, path_);
  const auto pair = Pair(pair_id);
  if (!pair) return StoreResult::kNoSuchPair;
  if (!SessionOpen(pair->session_id)) return StoreResult::kSessionClosed;
  Statement find(db_,
                 "SELECT id FROM labels WHERE pair_id = ? AND labeller = ? AND retracted = 0",
                 path_);
  find.Bind(1, pair_id).Bind(2, labeller);
  if (!find.Step()) return StoreResult::kNothingToUndo;
  const int64_t label = find.Int(0);
  Statement(db_, "UPDATE labels SET retracted = 1 WHERE id = ?", path_).Bind(1, label).Step();
  Statement(db_, "INSERT INTO retractions(label_id, labeller, at) VALUES(?, ?, ?)", path_)
      .Bind(1, label)
      .Bind(2, labeller)
      .Bind(3, now)
      .Step();
  t.Commit();
  return StoreResult::kOk;
}

std::vector<StoredLabel> LabelStore::SessionLabels(int64_t session_id) const {
  Statement s(db_,
              "SELECT l.id, l.pair_id, l.labeller, l.choice, l.preference, l.shown_at, "
              "l.answered_at FROM labels l JOIN pairs p ON p.id = l.pair_id "
              "WHERE p.session_id = ? AND l.retracted = 0 ORDER BY p.position",
              path_);
  s.Bind(1, session_id);
  std::vector<StoredLabel> out;
  while (s.Step()) {
    StoredLabel l;
    l.id = s.Int(0);
    l.pair_id = s.Int(1);
    l.labeller = s.Text(2);
    l.choice = ParseScreenChoice(s.Text(3));
    l.preference = ParsePreference(s.Text(4));
    l.shown_at = s.Real(5);
    l.answered_at = s.Real(6);
    out.push_back(std::move(l));
  }
  return out;
}

LabelStore::Counts LabelStore::CountLabels() const {
  Counts c;
  Statement s(db_,
              "SELECT COALESCE(SUM(retracted = 0 AND choice <> 'skip'), 0), "
              "COALESCE(SUM(retracted = 0 AND choice = 'skip'), 0), "
              "(SELECT COUNT(*) FROM retractions) FROM labels",
              path_);
  if (s.Step()) {
    c.labels = s.Int(0);
    c.skips = s.Int(1);
    c.retractions = s.Int(2);
  }
  return c;
}

LabelStore::Progress LabelStore::SessionProgress(int64_t session_id) const {
  // Counts over the two indexes (pairs by session, active labels by session).
  Progress p;
  Statement asked(db_, "SELECT COUNT(*) FROM pairs WHERE session_id = ?", path_);
  asked.Bind(1, session_id);
  if (asked.Step()) p.asked = asked.Int(0);
  Statement answered(db_,
                     "SELECT COUNT(*), COALESCE(SUM(choice = 'skip'), 0) FROM labels "
                     "WHERE session_id = ? AND retracted = 0",
                     path_);
  answered.Bind(1, session_id);
  if (answered.Step()) {
    p.answered = answered.Int(0);
    p.skips = answered.Int(1);
  }
  if (!SessionOpen(session_id)) {  // withdrawals happen only at closing
    Statement w(db_, "SELECT COUNT(*) FROM pairs WHERE session_id = ? AND withdrawn = 1", path_);
    w.Bind(1, session_id);
    if (w.Step()) p.withdrawn = w.Int(0);
  }
  return p;
}

LabelStore::Agreement LabelStore::GoldConsistency() const {
  Agreement a;
  Statement s(db_,
              "SELECT COUNT(*), COALESCE(SUM(lg.preference = lo.preference), 0) "
              "FROM pairs g JOIN labels lg ON lg.pair_id = g.id AND lg.retracted = 0 "
              "JOIN labels lo ON lo.pair_id = g.gold_of AND lo.retracted = 0 "
              "WHERE g.gold_of IS NOT NULL AND lg.preference <> 'skip' "
              "AND lo.preference <> 'skip'",
              path_);
  if (s.Step()) {
    a.compared = s.Int(0);
    a.agreed = s.Int(1);
  }
  return a;
}

LabelStore::Agreement LabelStore::ModelAgreement() const {
  Agreement a;
  Statement s(db_,
              "SELECT COUNT(*), COALESCE(SUM((p.model_p > 0.5) = (l.preference = 'first')), 0) "
              "FROM pairs p JOIN labels l ON l.pair_id = p.id AND l.retracted = 0 "
              "WHERE p.model_p IS NOT NULL AND l.preference IN ('first', 'second')",
              path_);
  if (s.Step()) {
    a.compared = s.Int(0);
    a.agreed = s.Int(1);
  }
  return a;
}

std::vector<LabelStore::Row> LabelStore::AllLabels() const {
  std::string cols;
  for (const char* c : {"id", "session_id", "position", "first_episode", "first_start",
                        "first_length", "second_episode", "second_start", "second_length",
                        "swapped", "gold_of", "withdrawn", "model_p"}) {
    cols += std::string(cols.empty() ? "" : ", ") + "p." + c;
  }
  Statement s(db_,
              ("SELECT " + cols +
               ", l.id, l.labeller, l.choice, l.preference, l.shown_at, l.answered_at "
               "FROM labels l JOIN pairs p ON p.id = l.pair_id WHERE l.retracted = 0 "
               "ORDER BY l.id")
                  .c_str(),
              path_);
  std::vector<Row> out;
  while (s.Step()) {
    Row r;
    r.pair = ReadPair(s);
    r.label.id = s.Int(13);
    r.label.pair_id = r.pair.id;
    r.label.labeller = s.Text(14);
    r.label.choice = ParseScreenChoice(s.Text(15));
    r.label.preference = ParsePreference(s.Text(16));
    r.label.shown_at = s.Real(17);
    r.label.answered_at = s.Real(18);
    out.push_back(std::move(r));
  }
  return out;
}

std::string LabelStore::Dump() const {
  std::string out;
  for (const char* table :
       {"meta", "sessions", "pairs", "clips", "segment_data", "labels", "retractions"}) {
    out += std::string("# ") + table + "\n";
    const std::string name = table;
    // Clips and segment records appear by size, not by their bytes (they never change once published).
    const std::string sql =
        name == "meta"    ? "SELECT * FROM meta ORDER BY key"
        : name == "clips" ? "SELECT pair_id, side, width, height, frames, length(png) FROM clips "
                            "ORDER BY pair_id, side"
        : name == "segment_data"
            ? "SELECT pair_id, side, length(data) FROM segment_data ORDER BY pair_id, side"
            : "SELECT * FROM " + name + " ORDER BY id";
    Statement s(db_, sql.c_str(), path_);
    while (s.Step()) {
      for (int c = 0; c < s.Columns(); ++c) {
        out += (c ? "|" : "") + (s.IsNull(c) ? std::string("NULL") : s.Text(c));
      }
      out += "\n";
    }
  }
  return out;
}

}  // namespace seer
