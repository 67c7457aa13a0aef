#!/usr/bin/env bash
# One session's experiments, started and stopped the same way every time.
#
#   session.sh start END [DRIVER[:JOBS[:MINUTES[:idle]]]...]
#                                     END is when the session ends (anything `date -d` reads,
#                                     e.g. "09:43"). Sets up the machine, starts the keeper,
#                                     then each DRIVER (default: all of them, in the order
#                                     below) in the background, niced, with START_BEFORE = END
#                                     minus that driver's longest run under load plus a margin,
#                                     so no run is started that the end would cut off: a new
#                                     machine for the next session keeps only what is committed.
#                                     JOBS sets the driver's runs side by side (its own default
#                                     when left out); MINUTES replaces the default margin, e.g.
#                                     when only two runs share the two cores and each goes at
#                                     full speed (sokoban_1m:1:75: a 1M-step run alone takes
#                                     at most 51 minutes). `idle` runs the driver under
#                                     SCHED_IDLE (chrt -i 0): its runs take only CPU time the
#                                     others leave, a filler beside two runs that hold the cores
#                                     (craftenv:1:40:idle).
#   session.sh stop                   Stops every driver and run gracefully (runs write a
#                                     checkpoint: a machine kept for the next session resumes
#                                     them) and restarts the keeper so the checkpoints are kept.
#
# Logs: /tmp/session-<driver>.out. offline_data.sh is not among the defaults: a data task runs
# for hours and is started by hand when it fits (results/offline/data/README.md, change 1).
set -euo pipefail
cd "$(dirname "$0")/../.."

# driver, nice, minutes before the end after which it starts no run (its longest run's wall
# time with the machine shared, measured in sessions 16-25, plus 15 minutes to stop).
drivers="sokoban_1m:9:165 craftenv:9:75 baselines:9:105 offline_sweep:9:35 offline:9:40"

start() {
  local end
  end=$(date -d "$1" +%s)
  shift
  local want=("$@")
  # The drivers asked for, each by name, as given (NAME[:JOBS[:MINUTES[:idle]]]).
  local -A spec=()
  local w
  for w in "${want[@]}"; do
    [[ " $drivers " == *" ${w%%:*}:"* ]] ||
      { echo "session.sh: no driver '${w%%:*}' (drivers: $drivers)" >&2; exit 2; }
    spec[${w%%:*}]=$w
  done
  echo 0 > /proc/sys/kernel/sched_autogroup_enabled 2> /dev/null || true
  bash scripts/setup.sh > /tmp/session-setup.out 2>&1
  pgrep -f "keeper.sh watch" > /dev/null ||
    (setsid nohup bash scripts/experiments/keeper.sh watch > /tmp/keeper.out 2>&1 &)
  local d name nice before jobs minutes idle
  for d in $drivers; do
    IFS=: read -r name nice before <<< "$d"
    jobs='' minutes='' idle=''
    if [ ${#want[@]} -gt 0 ]; then
      [ -n "${spec[$name]+set}" ] || continue
      IFS=: read -r _ jobs minutes idle <<< "${spec[$name]}"
    fi
    before=${minutes:-$before}
    [ "$idle" = idle ] || idle=
    local cutoff=$((end - before * 60))
    if [ "$(date +%s)" -ge "$cutoff" ]; then
      echo "session.sh: $name not started: its runs would end after $(date -u -d @"$end" +%R)"
      continue
    fi
    (env START_BEFORE=$cutoff ${jobs:+JOBS=$jobs} setsid nohup ${idle:+chrt -i 0} \
      nice -n "$nice" bash "scripts/experiments/$name.sh" > "/tmp/session-$name.out" 2>&1 &)
    echo "session.sh: $name started; it starts no run after $(date -u -d @"$cutoff" +%R) UTC"
  done
}

stop() {
  local p
  for p in $(pgrep -f "^xargs -r -P" || true); do kill "$p" 2> /dev/null || true; done
  pkill -f "scripts/experiments/(sokoban_1m|offline_data|baselines|craftenv|offline|offline_sweep).sh" || true
  # SIGINT: a run writes its checkpoint, then stops. At normal priority, so it does so soon.
  for p in $(pgrep -f "build-[a-z0-9-]*/build/seer (train|dataset|offline)" || true); do
    renice -n 0 -p "$p" > /dev/null 2>&1 || true
    kill -INT "$p" 2> /dev/null || true
  done
  for _ in $(seq 1 120); do
    pgrep -f "build-[a-z0-9-]*/build/seer (train|dataset|offline)" > /dev/null || break
    sleep 2
  done
  # A driver's helpers that outlive it (lib_runs.sh's CPU sampler sleeping) still hold its lock
  # on fd 9, and the next start of that driver would refuse to run.
  local fd
  for fd in /proc/[0-9]*/fd/9; do
    if [[ "$(readlink "$fd" 2> /dev/null)" == */.driver.lock ]]; then
      p=${fd#/proc/}
      kill "${p%%/*}" 2> /dev/null || true
    fi
  done
  pkill -f "keeper.sh watch" || true
  (setsid nohup bash scripts/experiments/keeper.sh watch > /tmp/keeper.out 2>&1 &)
  bash scripts/experiments/status.sh | sed -n '/in flight/,$p'
}

case ${1:-} in
  start) [ $# -ge 2 ] || { echo "usage: session.sh start END [DRIVER[:JOBS[:MINUTES[:idle]]]...]" >&2; exit 2; }
         shift; start "$@" ;;
  stop) stop ;;
  *) echo "usage: session.sh start END [DRIVER[:JOBS[:MINUTES[:idle]]]...] | session.sh stop" >&2; exit 2 ;;
esac
