#!/usr/bin/env bash
# The viewer end to end (issue 4's acceptance): kicklab's own server and Debian's headless Chromium driven by
# playwright-core (viewer/node_modules), through tests/viewer/page_check.mjs:
#   1. a replay of a short game: `kicklab view` prints its URL first; the page's score, play mode and team
#      names at the end equal `kicklab replay --json`'s; robots and ball are drawn where the stream puts them;
#      seeking changes the clock; a screenshot is saved;
#   2. a live server (`kicklab server --http`) with standing players: the page follows the stream, and the
#      spot where the server beamed the left player shows the left team's colour;
#   3. a truncated replay: an error on the page and on the command line;
#   4. viewer/tools/snapshot.mjs (what `kicklab snapshot` runs): a PNG of the asked size from the replay at
#      6 s, and exit 1 naming the file for the truncated replay;
#   5. debug drawings: tests/viewer/draw_sender.mjs sends RoboViz datagrams to `kicklab server --draw-port`;
#      tests/viewer/draw_run_check.mjs sees the set in #draw-sets, its red sphere drawn, toggled off and on;
#   6. an optimization run: `kicklab view RUN_FOLDER`; the page shows history.jsonl's evaluations, best,
#      parameters and skipped line, and lines appended while it is open.
#   Steps 5 and 6 are skipped (with a note) by a kicklab without --draw-port / run folders.
# Usage: e2e_test.sh KICKLAB_BINARY OUTPUT_FOLDER. Exit 77 (ctest: skipped) when Chromium or playwright-core
# is missing.
set -euo pipefail
kicklab=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
chromium=${CHROMIUM:-/usr/bin/chromium}
if [ ! -x "$chromium" ]; then echo "SKIP: $chromium not installed (scripts/install-deps.sh installs it)"; exit 77; fi
if [ ! -d "$repo/viewer/node_modules/playwright-core" ]; then echo "SKIP: viewer/node_modules missing"; exit 77; fi
if [ ! -f "$(dirname "$kicklab")/viewer/index.html" ]; then echo "SKIP: the viewer page is not built"; exit 77; fi
mkdir -p "$out"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

# Starts "$@" in the background and sets URL to the first http:// URL it prints on stdout.
start_and_read_url() {
  local log=$1; shift
  # The background job truncates its log only when it starts: an old run's URL must not be read first.
  rm -f "$log" "$log.err"
  "$@" > "$log" 2> "$log.err" &
  pids+=($!)
  URL=""
  for _ in $(seq 1 200); do
    URL=$(grep -o -m1 'http://[0-9.]*:[0-9]*/' "$log" || true)
    [ -n "$URL" ] && return 0
    sleep 0.05
  done
  echo "no URL from $*: $(cat "$log" "$log.err")"; return 1
}

# 1. A replay.
replay="$out/game.log.gz"
"$kicklab" match --left stand --right wiggle --physics fast --half-time 4 --seed 3 --replay "$replay" --json > "$out/match.json"
expect=$(python3 - "$kicklab" "$replay" <<'PY'
import json, subprocess, sys
s = json.loads(subprocess.check_output([sys.argv[1], "replay", sys.argv[2], "--json"]))
print(json.dumps({"score": f"{s['score_left']} : {s['score_right']}", "play_mode": s["play_modes"][-1]["mode"],
                  "team_left": s["team_left"], "team_right": s["team_right"]}))
PY
)
start_and_read_url "$out/view.log" "$kicklab" view "$replay" --http 0
first=$(head -n1 "$out/view.log")
case "$first" in http://127.0.0.1:*/) ;; *) echo "kicklab view's first line is '$first', not its URL"; exit 1 ;; esac
node "$here/page_check.mjs" "$URL" --chromium "$chromium" --screenshot "$out/viewer-replay.png" --expect "$expect"
replay_url=$URL

# 2. Live: one standing left player beamed at (-3, 0) (scripted agents: rcssserver3d.md 2.2), one right.
start_and_read_url "$out/live.log" "$kicklab" server --no-listen --inprocess stand:1 --http 0 --no-noise
node "$here/page_check.mjs" "$URL" --chromium "$chromium" --screenshot "$out/viewer-live.png" \
  --expect '{"play_mode": "BeforeKickOff", "score": "0 : 0", "points": [{"x": -3.0, "y": 0.0, "z": 0.35, "side": "left"}]}'

# 3. A truncated replay.
bad="$out/truncated.log.gz"
head -c 2000 "$replay" > "$bad"
start_and_read_url "$out/bad.log" "$kicklab" view "$bad" --http 0
node "$here/page_check.mjs" "$URL" --chromium "$chromium" --expect-error
grep -q "truncated.log.gz" "$out/bad.log.err" || { echo "kicklab view printed no error naming the file: $(cat "$out/bad.log.err")"; exit 1; }

# 4. Snapshots.
rm -f "$out/snapshot.png"
CHROMIUM=$chromium node "$repo/viewer/tools/snapshot.mjs" "$replay_url" 6 "$out/snapshot.png" 640 360
python3 - "$out/snapshot.png" <<'PY'
import struct, sys
b = open(sys.argv[1], "rb").read(24)
assert b[:8] == b"\x89PNG\r\n\x1a\n", "snapshot.png is not a PNG"
w, h = struct.unpack(">II", b[16:24])
assert (w, h) == (640, 360), f"snapshot.png is {w}x{h}, asked for 640x360"
PY
if CHROMIUM=$chromium node "$repo/viewer/tools/snapshot.mjs" "$URL" 1 "$out/bad.png" 640 360 2> "$out/snapshot-bad.err"; then
  echo "snapshot of a truncated replay exited 0"; exit 1
fi
grep -q "truncated.log.gz" "$out/snapshot-bad.err" || { echo "snapshot's error names no file: $(cat "$out/snapshot-bad.err")"; exit 1; }

# 5. Debug drawings, relayed from UDP to the page.
if "$kicklab" server --help 2>&1 | grep -q -- '--draw-port'; then
  start_and_read_url "$out/draw.log" "$kicklab" server --no-listen --inprocess stand:1 --http 0 --no-noise --draw-port 0
  draw_port=""
  for _ in $(seq 1 100); do
    draw_port=$(cat "$out/draw.log" "$out/draw.log.err" | grep -o -m1 'drawings on [0-9.]*:[0-9]*' | sed 's/.*://' || true)
    [ -n "$draw_port" ] && break
    sleep 0.05
  done
  [ -n "$draw_port" ] || { echo "kicklab server printed no drawing port: $(cat "$out/draw.log" "$out/draw.log.err")"; exit 1; }
  node "$here/draw_sender.mjs" 127.0.0.1 "$draw_port" 30 > "$out/draw_sender.log" &
  pids+=($!)
  node "$here/draw_run_check.mjs" "$URL" --chromium "$chromium" --screenshot "$out/viewer-drawings.png" \
    --drawings '{"set": "e2e.marks", "point": [-3, 2, 0.3]}'
else
  echo "step 5 skipped: this kicklab has no --draw-port"
fi

# 6. An optimization run's folder, growing while the page is open.
if "$kicklab" view --help 2>&1 | grep -q 'run folder'; then
  run="$out/run"
  rm -rf "$run" && mkdir -p "$run"
  python3 - "$run" <<'PY'
import json, random, sys
r = random.Random(4)
def line(i):
    return json.dumps({"eval": i, "fitness": round(r.uniform(0, 10), 4), "label": r.choice(["BEST", "EQUAL", "WORST"]),
                       "params": {"speed": round(r.uniform(0, 1), 4), "lean": round(r.uniform(-1, 1), 4)}}) + "\n"
with open(f"{sys.argv[1]}/history.jsonl", "w") as f:
    f.write("".join(line(i) for i in range(1, 31)) + "{not json\n")
with open(f"{sys.argv[1]}/more.jsonl", "w") as f:
    f.write("".join(line(i) for i in range(31, 41)))
PY
  start_and_read_url "$out/run.log" "$kicklab" view "$run" --http 0
  node "$here/draw_run_check.mjs" "$URL" --chromium "$chromium" --screenshot "$out/viewer-run.png" \
    --run "$run/history.jsonl" --append "$run/more.jsonl"
else
  echo "step 6 skipped: this kicklab's view takes no run folder"
fi
echo "viewer end to end: passed (screenshots in $out)"
