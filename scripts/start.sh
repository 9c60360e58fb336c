#!/usr/bin/env bash
# Starts a team of 11 kicklab agents against a server (kicklab's or rcssserver3d):
#   scripts/start.sh HOST [PORT] [TEAM]          (PORT 3100, TEAM kicklab by default)
# Each player is one `kicklab agent` process with its uniform number 1..11 and a robot type that keeps the
# league's rules (at least 3 types, at most 7 of one type, any two types together at most 9): by default
# 0 1 2 3 0 1 2 3 0 1 2 for unums 1..11 (server/scripted_agent.hpp kLegalTeamTypes). The PIDs go to a file
# so that scripts/kill.sh TEAM stops exactly these processes, never others by name.
# Environment:
#   KICKLAB_BIN              the kicklab binary (default: build/kicklab in this repository)
#   KICKLAB_PIDFILE          where the PIDs go (default: /tmp/kicklab-start-TEAM.pids)
#   KICKLAB_LOGDIR           each player's output goes to LOGDIR/kicklab-TEAM-UNUM.log (default: /tmp)
#   KICKLAB_TYPES            11 robot types for unums 1..11, space-separated (checked against the rules)
#   KICKLAB_CONNECT_TIMEOUT  seconds each agent keeps retrying the connection (default 10)
#   KICKLAB_AGENT_ARGS       more arguments for every `kicklab agent` (e.g. "--params my.toml")
set -euo pipefail

usage() { echo "usage: $0 HOST [PORT] [TEAM]" >&2; exit 2; }
[ $# -ge 1 ] && [ $# -le 3 ] || usage
host=$1
port=${2:-3100}
team=${3:-kicklab}
case $port in ''|*[!0-9]*) echo "start.sh: port '$port' is not a number" >&2; exit 2 ;; esac
case $team in ''|*[!A-Za-z0-9_-]*) echo "start.sh: team '$team': letters, digits, '_' and '-' only" >&2; exit 2 ;; esac

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=${KICKLAB_BIN:-$repo/build/kicklab}
pidfile=${KICKLAB_PIDFILE:-/tmp/kicklab-start-$team.pids}
logdir=${KICKLAB_LOGDIR:-/tmp}
timeout=${KICKLAB_CONNECT_TIMEOUT:-10}
read -r -a types <<< "${KICKLAB_TYPES:-0 1 2 3 0 1 2 3 0 1 2}"
read -r -a extra <<< "${KICKLAB_AGENT_ARGS:-}"

[ -x "$bin" ] || { echo "start.sh: $bin is not an executable (build it, or set KICKLAB_BIN)" >&2; exit 1; }
mkdir -p "$logdir"

# The league's type rules (rcssserver3d.md 3.4), so a wrong KICKLAB_TYPES fails here, not at the server.
[ ${#types[@]} -eq 11 ] || { echo "start.sh: KICKLAB_TYPES needs 11 types, got ${#types[@]}" >&2; exit 2; }
count=(0 0 0 0 0)
for t in "${types[@]}"; do
  case $t in [0-4]) ;; *) echo "start.sh: robot type '$t' is not 0..4" >&2; exit 2 ;; esac
  count[t]=$((count[t] + 1))
done
distinct=0
for a in 0 1 2 3 4; do
  [ "${count[a]}" -gt 0 ] && distinct=$((distinct + 1))
  [ "${count[a]}" -le 7 ] || { echo "start.sh: ${count[a]} players of type $a (at most 7)" >&2; exit 2; }
  for b in 0 1 2 3 4; do
    if [ "$a" -lt "$b" ] && [ $((count[a] + count[b])) -gt 9 ]; then
      echo "start.sh: types $a and $b have $((count[a] + count[b])) players together (at most 9)" >&2; exit 2
    fi
  done
done
[ "$distinct" -ge 3 ] || { echo "start.sh: only $distinct robot types (at least 3)" >&2; exit 2; }

# A team already started (its processes alive) is not started twice: its PIDs would be lost.
if [ -f "$pidfile" ]; then
  while read -r pid; do
    if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
      echo "start.sh: team '$team' is running (PID $pid in $pidfile): scripts/kill.sh $team first" >&2
      exit 1
    fi
  done < "$pidfile"
fi

tmp="$pidfile.tmp.$$"
: > "$tmp"
for unum in $(seq 1 11); do
  log="$logdir/kicklab-$team-$unum.log"
  # `cmd &` forks a child that execs kicklab itself, so $! is the agent's own PID.
  "$bin" agent --host "$host" --port "$port" --team "$team" --unum "$unum" --type "${types[unum - 1]}" \
    --seed "$unum" --connect-timeout "$timeout" "${extra[@]}" > "$log" 2>&1 < /dev/null &
  echo $! >> "$tmp"
done
mv "$tmp" "$pidfile"
echo "start.sh: team '$team': 11 agents against $host:$port (types ${types[*]}); PIDs in $pidfile, logs $logdir/kicklab-$team-*.log"
