#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the verification
# examples at their small default size, and ends with the table of what they
# reproduced against the paper (DIR/summary.md, written by summarize_results.py
# from the runs' summary.json files).  DBM_RESULTS=DIR changes where the
# results go (default results/).
#
# Every program exits 0 when its scene ran, whatever the physics did (its
# summary.json says how it ended); a non-zero status is an error, and stops
# the job here.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DDBM_BUILD_TESTS=OFF -DDBM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build -j"$jobs"
results=${DBM_RESULTS:-results}
mkdir -p "$results"
plot=(/usr/bin/python3 scripts/plot_stress_strain.py)
start=$(date +%s)

echo "== single beam in mixed mode (paper 2.6, Fig. 5)"
build/examples/single_beam_mixed_mode --out "$results/single_beam"
/usr/bin/python3 scripts/plot_single_beam.py "$results/single_beam/single_beam.csv" \
  "$results/single_beam/single_beam.png"

echo
echo "== specimen lattice of the paper's cylinder (paper 3.2), with a VTK snapshot"
build/examples/specimen_info --quick --vtk --out "$results/specimen"

echo
echo "== elastic calibration of r_mu and E_mu (paper 3.1, Table 3), 1700 elements"
build/examples/calibrate --quick --out "$results/calibrate"

echo
echo "== cylinder in tension (paper 3.2, Fig. 7), quick size"
build/examples/cylinder_tension --quick --vtk-every 5000 --out "$results/cylinder_tension"
"${plot[@]}" --title "Cylinder in tension (quick size)" --paper "4.1:paper peak 4.1 MPa (Fig. 9, 5700 elements)" \
  -o "$results/cylinder_tension/stress_strain.png" "$results/cylinder_tension/stress_strain.csv=this run"

echo
echo "== tension, unloading, compression with and without closure (paper 3.3, Fig. 13), quick size"
build/examples/tension_compression --quick --out "$results/tension_compression"
"${plot[@]}" --title "Cylinder in tension, unloading, compression (Fig. 13)" \
  -o "$results/tension_compression/stress_strain.png" \
  "$results/tension_compression/closure/stress_strain.csv=with closure (eq 13-14)" \
  "$results/tension_compression/no_closure/stress_strain.csv=without closure"

echo
echo "== cylinder in compression, free ends (paper 3.3, Fig. 16), quick size"
build/examples/cylinder_compression --quick --ends free --out "$results/cylinder_compression"
"${plot[@]}" --title "Cylinder in compression, free ends (quick size)" --compression \
  --paper "43:paper peak 43 MPa (Fig. 16, 5700 elements)" \
  -o "$results/cylinder_compression/stress_strain.png" "$results/cylinder_compression/stress_strain.csv=this run"

echo
echo "== convergence with the element count (paper Fig. 10-11), quick sizes"
build/examples/convergence --quick --out "$results/convergence"
curves=()
for d in "$results"/convergence/n*_s*/; do
  name=$(basename "$d")
  name=${name#n}
  curves+=("$d/stress_strain.csv=${name/_s/ elements, seed }")
done
"${plot[@]}" --title "Convergence: cylinder in tension by element count (Fig. 10)" \
  --paper "4.1:paper peak 4.1 MPa (Fig. 9, 5700 elements)" -o "$results/convergence/stress_strain.png" \
  "${curves[@]}"

echo
echo "== Carpiuc single-notch plate in 2D (paper 4), quick size: 1500 elements"
build/examples/carpiuc --quick --notch single --out "$results/carpiuc"
/usr/bin/python3 scripts/plot_carpiuc.py "$results/carpiuc/forces.png" "$results/carpiuc"
/usr/bin/python3 scripts/plot_carpiuc.py --damage "$results/carpiuc/damage.png" "$results/carpiuc"

echo
echo "{\"runs_wall_s\": $(($(date +%s) - start)), \"threads\": $jobs}" >"$results/main_job.json"
/usr/bin/python3 scripts/summarize_results.py "$results"
