#!/usr/bin/env bash
# A run killed with SIGKILL and continued with --restart gives the files of the
# uninterrupted run: stress_strain.csv, the damage snapshots and summary.json
# (less its wall times, output directory and restart record); and a checkpoint
# of another run, another lattice or a corrupted one is refused naming the file.
#   restart_after_kill.sh PROGRAM WORKDIR      (PROGRAM: cylinder_tension)
set -euo pipefail
program=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
# The Voronoi lattice: 300 elements (the packed one needs more to reach its
# solid fraction), a run long enough to be killed halfway.
run=(--lattice voronoi --elements 300 --speed 0.2 --dt-ratio 0.1 --vtk-every 2000)
fail() { echo "restart_after_kill: $*" >&2; exit 1; }

# 1. The uninterrupted run.
set +e
"$program" "${run[@]}" --out "$work/whole" >"$work/whole.log" 2>&1
whole_rc=$?
set -e
[ "$whole_rc" -eq 0 ] || fail "the uninterrupted run failed ($whole_rc): $(cat "$work/whole.log")"

# 2. The same run with checkpoints, killed once a third of its curve is written
#    (past the peak) and a checkpoint exists.
"$program" "${run[@]}" --out "$work/killed" --checkpoint-every 500 >"$work/killed.log" 2>&1 &
pid=$!
rows_whole=$(wc -l <"$work/whole/stress_strain.csv")
while kill -0 "$pid" 2>/dev/null; do
  rows=$(wc -l <"$work/killed/stress_strain.csv" 2>/dev/null || echo 0)
  if [ -f "$work/killed/checkpoint.bin" ] && [ "$rows" -ge $((rows_whole / 3)) ]; then
    kill -KILL "$pid"
    break
  fi
  sleep 0.02
done
set +e
wait "$pid"
killed_rc=$?
set -e
[ "$killed_rc" -eq 137 ] || fail "the run was not killed (exit $killed_rc): it ended before it could be"
rows_left=$(wc -l <"$work/killed/stress_strain.csv")
[ "$rows_left" -lt "$rows_whole" ] || fail "the killed run's curve is complete ($rows_left rows)"

# 3. Continued from its checkpoint, into the same directory.
set +e
"$program" "${run[@]}" --out "$work/killed" --checkpoint-every 500 --restart "$work/killed/checkpoint.bin" \
  >"$work/restarted.log" 2>&1
restarted_rc=$?
set -e
[ "$restarted_rc" -eq "$whole_rc" ] || fail "restarted run: exit $restarted_rc, uninterrupted $whole_rc: $(cat "$work/restarted.log")"

# 4. The same files, byte for byte (the checkpoint aside).
(cd "$work/whole" && find . -type f ! -name summary.json | sort) >"$work/files.txt"
[ -s "$work/files.txt" ] || fail "the uninterrupted run wrote nothing"
while read -r f; do
  cmp -s "$work/whole/$f" "$work/killed/$f" || fail "$f differs from the uninterrupted run's"
done <"$work/files.txt"
python3 - "$work/whole/summary.json" "$work/killed/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
restart = b.pop("restart", None)
assert restart and restart["step"] > 0, "the restarted run's summary has no restart record"
for s in (a, b):
    for key in ("wall_s", "run_wall_s"):
        s.pop(key)
    s["options"].pop("out")
diff = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
assert not diff, "summary.json differs in " + ", ".join(diff)
print("restart_after_kill: continued from step", restart["step"], "- files and summary identical")
PY

# 5. Refusals, each naming the file.
refused() {  # why, expected text, options...
  local why=$1 text=$2
  shift 2
  set +e
  "$program" "$@" --out "$work/refused" >"$work/refused.log" 2>&1
  local rc=$?
  set -e
  [ "$rc" -eq 1 ] || fail "$why: exit $rc, not 1"
  grep -qF "$text" "$work/refused.log" || fail "$why: no '$text' in: $(cat "$work/refused.log")"
}
ckpt="$work/killed/checkpoint.bin"
refused "other options" "checkpoint '$ckpt' is of another run: it was written with 'speed = 0.2" \
  --lattice voronoi --elements 300 --speed 0.1 --dt-ratio 0.1 --restart "$ckpt"
refused "other lattice" "checkpoint '$ckpt' is of another lattice" --lattice voronoi --elements 300 --speed 0.2 \
  --dt-ratio 0.1 --seed 2 --restart "$ckpt"
cp "$ckpt" "$work/corrupted.bin"
size=$(stat -c %s "$work/corrupted.bin")
printf '\x5a' | dd of="$work/corrupted.bin" bs=1 seek=$((size / 2)) conv=notrunc status=none
refused "corrupted" "checkpoint '$work/corrupted.bin' is corrupted" "${run[@]}" --restart "$work/corrupted.bin"
refused "missing" "cannot open checkpoint '$work/none.bin'" "${run[@]}" --restart "$work/none.bin"
echo "restart_after_kill: refusals named the file"
