# Sourced before lib_runs.sh by scripts/experiments/human.sh: run_train for runs whose labels
# come from the label server (LABELLER=1). The trainer (pref.teacher=human) publishes each
# feedback session to RUN/labels.sqlite; `seer label serve RUN` serves it on a free loopback
# port; seer_standin_labeller (the oracle) logs in with the printed URL and answers every pair
# through the server's HTTP endpoints until the trainer exits. The login URL goes to a temporary
# file, never into the run directory. Then the store's answers are exported to RUN/labels.csv
# (the store itself, with its PNG clips, is not committed). Without LABELLER, a plain run.
run_train() {
  local dir=$1
  shift
  if [ "${LABELLER:-0}" != 1 ]; then
    nice -n 10 "$BIN" train "$@" >> "$ROOT/driver.log" 2>&1
    return
  fi
  local labeller_bin rc=0 trainer server="" person="" urlfile url
  labeller_bin=$(dirname "$BIN")/seer_standin_labeller
  nice -n 10 "$BIN" train "$@" >> "$ROOT/driver.log" 2>&1 &
  trainer=$!
  while [ ! -f "$dir/labels.sqlite" ] && kill -0 "$trainer" 2> /dev/null; do sleep 0.5; done
  if kill -0 "$trainer" 2> /dev/null; then
    urlfile=$(mktemp)
    nice -n 10 "$BIN" label serve "$dir" --port 0 > "$urlfile" 2>> "$ROOT/driver.log" &
    server=$!
    while ! grep -q 'token=' "$urlfile" && kill -0 "$server" 2> /dev/null; do sleep 0.2; done
    url=$(grep -o 'http://[^ ]*token=[0-9a-f]*' "$urlfile" || true)
    rm -f "$urlfile"
    nice -n 10 "$labeller_bin" --url "$url" \
      --store "$dir/labels.sqlite" --pid "$trainer" >> "$dir/standin.log" 2>> "$ROOT/driver.log" &
    person=$!
    # A stand-in that has stopped while the trainer waits for answers would leave it waiting
    # for ever: stop the trainer then (SIGTERM: it checkpoints; the next start resumes).
    while kill -0 "$trainer" 2> /dev/null; do
      if ! kill -0 "$person" 2> /dev/null; then
        echo "$(date -u +%FT%TZ) the stand-in stopped; stopping the trainer" >> "$ROOT/driver.log"
        kill -TERM "$trainer" 2> /dev/null || true
        break
      fi
      sleep 1
    done
  fi
  wait "$trainer" || rc=$?
  [ -n "$person" ] && { wait "$person" || true; }
  [ -n "$server" ] && { kill "$server" 2> /dev/null; wait "$server" 2> /dev/null || true; }
  # Every answer the store holds (gold pairs and retractions included), for the record.
  /usr/bin/python3 - "$dir" <<'PY' || true
import csv, sqlite3, sys
run = sys.argv[1]
db = sqlite3.connect(f"file:{run}/labels.sqlite?mode=ro", uri=True)
rows = db.execute(
    "SELECT l.id, p.id, s.step, p.position, p.swapped, p.gold_of IS NOT NULL, l.labeller, "
    "l.choice, l.preference, l.shown_at, l.answered_at, l.retracted, p.gold_of FROM labels l "
    "JOIN pairs p ON p.id = l.pair_id JOIN sessions s ON s.id = p.session_id ORDER BY l.id")
with open(f"{run}/labels.csv", "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["label_id", "pair_id", "session_step", "position", "swapped", "gold",
                "labeller", "choice", "preference", "shown_at", "answered_at", "retracted",
                "gold_of"])
    w.writerows(rows)
PY
  return "$rc"
}
