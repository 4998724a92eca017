#!/usr/bin/env bash
# `rig run` with the live view on and one Foxglove WebSocket client attached for
# the whole run, subscribed to every channel (what measures the live view's cost:
# docs/live.md, "Cost"):
#
#   tests/rig_live/ws_client/run_attached.sh SCENARIO [rig run options...]
#
# Starts `build/bin/rig run SCENARIO --live 127.0.0.1:0 OPTIONS`, waits for
# RUN/live.json (the run folder is --out's, which must be given), attaches
# live_client.mjs (its messages go to RUN.live-messages.jsonl, its summary to
# RUN.live-client.json) and exits with the rig's exit code. Needs scripts/setup.
# CLIENT_NICE=N runs the client at that niceness: with 19 it takes only the CPU
# the rig and the autonomy leave idle, as a viewer on another machine would.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
out=""
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  if [ "${args[$i]}" = "--out" ]; then out="${args[$((i + 1))]}"; fi
done
if [ -z "$out" ]; then
  echo "run_attached.sh: give --out DIR (the client reads DIR/live.json)" >&2
  exit 2
fi
rm -f "$out/live.json"
"$root/build/bin/rig" run "$@" --live 127.0.0.1:0 &
rig=$!
for _ in $(seq 600); do
  [ -f "$out/live.json" ] && break
  kill -0 "$rig" 2>/dev/null || break
  sleep 0.05
done
url=$(sed -n 's/.*"url": *"\([^"]*\)".*/\1/p' "$out/live.json")
nice -n "${CLIENT_NICE:-0}" node "$here/live_client.mjs" "$url" "$out.live-messages.jsonl" '/*' >"$out.live-client.json" &
client=$!
code=0
wait "$rig" || code=$?
wait "$client" || true
exit "$code"
