#!/usr/bin/env bash
# Stops the team that scripts/start.sh started: exactly the PIDs recorded in its PID file (never processes
# found by name), SIGTERM first (each agent prints its summary and exits), SIGKILL for any still running
# after KICKLAB_KILL_TIMEOUT seconds (default 5). Waits until every one has ended, then removes the file.
#   scripts/kill.sh [TEAM]        (TEAM kicklab by default; KICKLAB_PIDFILE as for start.sh)
set -euo pipefail

[ $# -le 1 ] || { echo "usage: $0 [TEAM]" >&2; exit 2; }
team=${1:-kicklab}
pidfile=${KICKLAB_PIDFILE:-/tmp/kicklab-start-$team.pids}
grace=${KICKLAB_KILL_TIMEOUT:-5}
[ -f "$pidfile" ] || { echo "kill.sh: no PID file $pidfile (team '$team' not started by start.sh?)" >&2; exit 1; }

# Alive: the process exists and is not a zombie (an ended child that nobody has reaped yet is gone for us).
alive() {
  local state
  state=$(awk '{print $3}' "/proc/$1/stat" 2>/dev/null) || return 1
  [ -n "$state" ] && [ "$state" != Z ]
}

# Still the process start.sh started: a PID the system reused since belongs to somebody else.
ours() {
  tr '\0' ' ' < "/proc/$1/cmdline" 2>/dev/null | grep -q -- " agent .*--team $team " || return 1
}

pids=()
while read -r pid; do
  case $pid in ''|*[!0-9]*) continue ;; esac
  if alive "$pid" && ours "$pid"; then pids+=("$pid"); fi
done < "$pidfile"

wait_gone() {  # seconds
  local deadline=$((SECONDS + $1)) p left
  while :; do
    left=()
    for p in "${pids[@]}"; do alive "$p" && left+=("$p"); done
    pids=("${left[@]}")
    [ ${#pids[@]} -eq 0 ] && return 0
    [ $SECONDS -ge $deadline ] && return 1
    sleep 0.1
  done
}

if [ ${#pids[@]} -gt 0 ]; then
  kill -TERM "${pids[@]}" 2>/dev/null || true
  if ! wait_gone "$grace"; then
    echo "kill.sh: ${#pids[@]} agent(s) still running after ${grace} s: SIGKILL ${pids[*]}" >&2
    kill -KILL "${pids[@]}" 2>/dev/null || true
    wait_gone 5 || { echo "kill.sh: PIDs ${pids[*]} did not end" >&2; exit 1; }
  fi
fi
rm -f "$pidfile"
echo "kill.sh: team '$team' stopped"
