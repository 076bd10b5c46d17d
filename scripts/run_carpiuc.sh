#!/usr/bin/env bash
# The Carpiuc notched plates of paper section 4 (docs/verification.md, "Mixed-mode
# notched plates"): single and double notch, 7800 elements, five seeds each, the
# built-in loading paths; two runs at a time, one thread each (about 20 minutes on
# 2 cores), then the plots (scripts/plot_carpiuc.py -> docs/img/carpiuc_*.png).
#
#   scripts/run_carpiuc.sh [RESULTS_DIR] [ELEMENTS]   (default: results/carpiuc, 7800)
#
# DBM_BUILD_DIR=DIR uses an existing Release build instead of building build/.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/carpiuc}
n=${2:-7800}
build=${DBM_BUILD_DIR:-build}
if [ -z "${DBM_BUILD_DIR:-}" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DDBM_BUILD_TESTS=OFF -DDBM_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$build" -j2 --target carpiuc
fi
export OMP_NUM_THREADS=1
mkdir -p "$out"
for notch in single double; do
  for pair in "1 2" "3 4" "5"; do
    for s in $pair; do
      echo "== $notch notch, $n elements, seed $s"
      "$build/examples/carpiuc" --notch "$notch" --elements "$n" --seed "$s" \
        --out "$out/$notch/s$s" > "$out/${notch}_s$s.log" 2>&1 &
    done
    wait
  done
done
py=/usr/bin/python3
mkdir -p docs/img
for notch in single double; do
  $py scripts/plot_carpiuc.py "docs/img/carpiuc_${notch}_forces.png" "$out/$notch"/s{1,2,3,4,5}
  $py scripts/plot_carpiuc.py --damage "docs/img/carpiuc_${notch}_damage.png" "$out/$notch/s1"
done
$py scripts/report_carpiuc.py "$out" > "$out/table.md"
echo "Results in $out; table in $out/table.md"
