# Sourced by the live-stream scripts. `live_addr FILE` waits up to 10 s for
# plate-ctl's "server on ws://HOST:PORT" line in FILE (its stderr) and
# prints HOST:PORT; it prints FILE and fails if the line never comes.
live_addr() {
  local addr=""
  for _ in $(seq 500); do
    addr="$(sed -n 's/.*server on ws:\/\/\([0-9.:]*\).*/\1/p' "$1" 2>/dev/null | head -n1)"
    [ -n "$addr" ] && { echo "$addr"; return 0; }
    sleep 0.02
  done
  cat "$1" >&2
  return 1
}
