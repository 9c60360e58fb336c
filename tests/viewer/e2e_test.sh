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
#      6 s, and exit 1 naming the file for the truncated replay.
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
echo "viewer end to end: passed (screenshots in $out)"
