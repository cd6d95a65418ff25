# Sourced by the rapier scripts. `start_rapier_plant NAME PORT` builds the
# rapier plant and plate-ctl, makes the scratch directory $tmp, starts the
# plant on 127.0.0.1:PORT (its output in $tmp/plant.log) and has both
# removed when the script exits; it exits 3, naming NAME, if the plant does
# not start.
start_rapier_plant() {
  cargo build --release -q -p plate-sim -p plate-ctl --bin plant --bin plate-ctl
  tmp="$(mktemp -d)"
  target/release/plant --port "$2" > "$tmp/plant.log" 2>&1 &
  plant=$!
  trap 'kill "$plant" 2> /dev/null || true; rm -rf "$tmp"' EXIT
  sleep 1
  if ! kill -0 "$plant" 2> /dev/null; then
    echo "$1: the plant did not start:" >&2
    cat "$tmp/plant.log" >&2
    exit 3
  fi
}
