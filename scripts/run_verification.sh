#!/usr/bin/env bash
# Reruns every specimen test that docs/verification.md reports (paper section 3),
# then makes its plots (scripts/plot_verification.py -> docs/img/verification_*.png).
# About 25 minutes on one core for sections 1-7, one run at a time, one thread; sections 8
# and 9 (the paper's speed) add about 40 minutes on one thread and 90 on two.
#
#   scripts/run_verification.sh [RESULTS_DIR]      (default: results/verification)
#
# DBM_BUILD_DIR=DIR uses an existing Release build instead of building build/.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/verification}
build=${DBM_BUILD_DIR:-build}
if [ -z "${DBM_BUILD_DIR:-}" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DDBM_BUILD_TESTS=OFF -DDBM_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$build" -j2 --target cylinder_tension convergence tension_compression cylinder_compression
fi
bin=$build/examples
export OMP_NUM_THREADS=1
mkdir -p "$out"
log() { echo "== $*"; }
# The tension programs default to dt = 0.5 dt_crit (docs/accuracy-cost.md); the
# runs docs/verification.md reports at the paper's 0.1 keep it.
paper_dt=(--dt-ratio 0.1)
# The programs default to the packed lattice, and compression and the
# tension-unload-compression test to contacts between unbonded elements; the
# runs docs/verification.md reports here are on the Voronoi lattice, without contacts.
voronoi=(--lattice voronoi)
no_contacts=(--contacts off)

# 1. Tension (Fig. 7-9, Table 4): 600 elements at 50 mm/s, five seeds; 1700 elements, seed 1;
#    5700 elements, seeds 1-3.
for s in 1 2 3 4 5; do
  log "tension 600 elements, seed $s"
  "$bin/cylinder_tension" "${voronoi[@]}" "${paper_dt[@]}" --elements 600 --speed 0.05 --seed "$s" --out "$out/tension/n600_s$s" || true
done
log "tension 1700 elements, seed 1"
"$bin/cylinder_tension" "${voronoi[@]}" "${paper_dt[@]}" --elements 1700 --speed 0.05 --seed 1 --out "$out/tension/n1700_s1" || true
for s in 1 2 3; do
  log "tension 5700 elements, seed $s"
  "$bin/cylinder_tension" "${voronoi[@]}" "${paper_dt[@]}" --elements 5700 --speed 0.05 --seed "$s" --out "$out/tension/n5700_s$s" || true
done

# 2. Loading rate of the tension test: 600 elements, seed 1, at 25 and 100 mm/s (50 above).
for v in 0.025 0.1; do
  log "tension 600 elements at $v m/s"
  "$bin/cylinder_tension" "${voronoi[@]}" "${paper_dt[@]}" --elements 600 --speed "$v" --seed 1 --out "$out/rate/v$v" || true
done

# 3. eps_e,I for f_t = 4 MPa: f_t is linear in eps_e,I at fixed elastic parameters
#    (paper 3.2), so the mean peak of the five 600-element runs gives the factor.
eps=$(/usr/bin/python3 - "$out" <<'EOF'
import json, sys
p = [json.load(open(f"{sys.argv[1]}/tension/n600_s{s}/summary.json"))["peak_stress_Pa"] for s in range(1, 6)]
print(f"{8e-5 * 4e6 / (sum(p) / len(p)):.4g}")
EOF
)
log "tension 600 elements, seed 1, eps_e,I = $eps (derived for f_t = 4 MPa)"
"$bin/cylinder_tension" "${voronoi[@]}" "${paper_dt[@]}" --elements 600 --speed 0.05 --seed 1 --eps-e "$eps" --out "$out/eps_e/n600_s1" || true

# 4. Alpha in tension (Fig. 12): 1700 elements at 100 mm/s, alpha 1, 2, 4 (no beam raised
#    against snap-back) and 8 (the convergence run below).
for a in 1 2 4; do
  log "tension 1700 elements, alpha $a"
  "$bin/cylinder_tension" "${voronoi[@]}" "${paper_dt[@]}" --elements 1700 --speed 0.1 --seed 1 --alpha "$a" --out "$out/alpha_tension/a$a" || true
done

# 5. Tension, unloading, compression (Fig. 13), with and without closure: 600 elements at 50 mm/s.
log "tension-unload-compression 600 elements"
"$bin/tension_compression" "${voronoi[@]}" "${no_contacts[@]}" --elements 600 --speed 0.05 --seed 1 --out "$out/tension_compression" || true

# 6. Compression (Fig. 14-19): 600 elements at 250 mm/s, free and clamped ends, seeds 1-3 free;
#    alpha 1, 2, 16 free (Fig. 19); free at 100, 50, 25 and 12.5 mm/s for the loading rate.
for s in 1 2 3; do
  log "compression free, seed $s"
  "$bin/cylinder_compression" "${voronoi[@]}" "${no_contacts[@]}" --elements 600 --speed 0.25 --seed "$s" --ends free --out "$out/compression/free_s$s" || true
done
log "compression clamped, seed 1"
"$bin/cylinder_compression" "${voronoi[@]}" "${no_contacts[@]}" --elements 600 --speed 0.25 --seed 1 --ends clamped --out "$out/compression/clamped_s1" || true
for a in 1 2 16; do
  log "compression free, alpha $a"
  "$bin/cylinder_compression" "${voronoi[@]}" "${no_contacts[@]}" --elements 600 --speed 0.25 --seed 1 --alpha "$a" --out "$out/compression/free_a$a" || true
done
for v in 0.1 0.05 0.025 0.0125; do
  log "compression free at $v m/s"
  "$bin/cylinder_compression" "${voronoi[@]}" "${no_contacts[@]}" --elements 600 --speed "$v" --seed 1 --out "$out/compression/free_v$v" || true
done

# 7. Convergence (Fig. 10-11) at 100 mm/s: 300, 600, 1700 elements, 3 seeds each; 5700, one seed.
log "convergence 300, 600, 1700 elements x 3 seeds"
"$bin/convergence" "${voronoi[@]}" "${paper_dt[@]}" --sizes 300,600,1700 --seeds 3 --speed 0.1 --out "$out/convergence" || true
log "convergence 5700 elements, seed 1"
"$bin/convergence" "${voronoi[@]}" "${paper_dt[@]}" --sizes 5700 --seeds 1 --speed 0.1 --out "$out/convergence_5700" || true

# 8. The paper's speed, 1.6 mm/s (tension; docs/verification.md, "At the paper's speed"):
#    600 elements x 5 seeds, 1700 x 1, 5700 x 1 (about 40 minutes more on one thread).
for s in 1 2 3 4 5; do
  log "tension 600 elements at 1.6 mm/s, seed $s"
  "$bin/cylinder_tension" "${voronoi[@]}" "${paper_dt[@]}" --elements 600 --speed 0.0016 --seed "$s" --out "$out/paper_speed/n600_s$s" || true
done
for n in 1700 5700; do
  log "tension $n elements at 1.6 mm/s, seed 1"
  "$bin/cylinder_tension" "${voronoi[@]}" "${paper_dt[@]}" --elements "$n" --speed 0.0016 --seed 1 --out "$out/paper_speed/n${n}_s1" || true
done

# 9. The paper's speed.  Compression of 600 elements from 12.5 down to 1.6 mm/s (dt = 0.1
#    dt_crit: at 3.2 mm/s, 0.5 gave a 18% higher peak), seeds 1-3, clamped and alpha 1, 2, 16
#    at 1.6 mm/s; then the convergence sizes in tension at 1.6 mm/s with dt = 0.5 dt_crit
#    (docs/accuracy-cost.md, "dt at the paper's speed": at 5700 elements the same peak to 4
#    digits and G_f within 1% of dt = 0.1, for a fifth of the steps): 1700 (3 seeds), 5700
#    (5 seeds), 13000 and 22000 (one each), two threads.  About 90 minutes more on two cores.
for v in 0.0125 0.0032 0.0016; do
  log "compression free at $v m/s"
  "$bin/cylinder_compression" "${voronoi[@]}" "${no_contacts[@]}" --elements 600 --speed "$v" --seed 1 --out "$out/paper_speed/compression/free_v$v" || true
done
for s in 2 3; do
  log "compression free at 1.6 mm/s, seed $s"
  "$bin/cylinder_compression" "${voronoi[@]}" "${no_contacts[@]}" --elements 600 --speed 0.0016 --seed "$s" --out "$out/paper_speed/compression/free_s${s}_v0.0016" || true
done
log "compression clamped at 1.6 mm/s"
"$bin/cylinder_compression" "${voronoi[@]}" "${no_contacts[@]}" --elements 600 --speed 0.0016 --seed 1 --ends clamped --out "$out/paper_speed/compression/clamped_v0.0016" || true
for a in 1 2 16; do
  log "compression free at 1.6 mm/s, alpha $a"
  "$bin/cylinder_compression" "${voronoi[@]}" "${no_contacts[@]}" --elements 600 --speed 0.0016 --seed 1 --alpha "$a" --out "$out/paper_speed/compression/free_a${a}_v0.0016" || true
done
# The time-step checks of compression (docs/verification.md section 5).
for r in 0.05 0.3 0.5; do
  "$bin/cylinder_compression" "${voronoi[@]}" "${no_contacts[@]}" --elements 600 --speed 0.0032 --seed 1 --dt-ratio "$r" --out "$out/paper_speed/compression_dt/free_v0.0032_dt$r" || true
done
for r in 0.05 0.5; do
  "$bin/cylinder_compression" "${voronoi[@]}" "${no_contacts[@]}" --elements 600 --speed 0.0125 --seed 1 --dt-ratio "$r" --out "$out/paper_speed/compression_dt/free_v0.0125_dt$r" || true
done
for r in 0.05 0.1 0.5; do
  "$bin/cylinder_compression" "${voronoi[@]}" "${no_contacts[@]}" --elements 600 --speed 0.0125 --seed 1 --ends clamped --dt-ratio "$r" --out "$out/paper_speed/compression_dt/clamped_v0.0125_dt$r" || true
done
"$bin/cylinder_compression" "${voronoi[@]}" "${no_contacts[@]}" --elements 600 --speed 0.0016 --seed 2 --dt-ratio 0.5 --out "$out/paper_speed/compression_dt/free_s2_v0.0016_dt0.5" || true
"$bin/cylinder_compression" "${voronoi[@]}" "${no_contacts[@]}" --elements 600 --speed 0.0016 --seed 1 --ends clamped --dt-ratio 0.5 --out "$out/paper_speed/compression_dt/clamped_v0.0016_dt0.5" || true
# Where the tensile band forms: end groups one and three layers deep (section 1).
for d in 1 3; do
  "$bin/cylinder_tension" "${voronoi[@]}" "${paper_dt[@]}" --elements 1700 --speed 0.05 --seed 1 --end-depth "$d" --out "$out/end_depth/n1700_d$d" || true
done
/usr/bin/python3 scripts/band_height.py "$out/end_depth/n1700_d1" "$out/end_depth/n1700_d3" || true
for ns in 1700:3 5700:5 13000:1 22000:1; do
  log "convergence at 1.6 mm/s: ${ns%:*} elements x ${ns#*:} seeds"
  "$bin/convergence" "${voronoi[@]}" --sizes "${ns%:*}" --seeds "${ns#*:}" --speed 0.0016 --dt-ratio 0.5 --threads 2 --out "$out/paper_speed/convergence_${ns%:*}" || true
done

/usr/bin/python3 scripts/plot_verification.py "$out" docs/img
