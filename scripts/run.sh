#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the verification
# examples at their small default size, and says where the results are.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DDBM_BUILD_TESTS=OFF -DDBM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build -j"$jobs"
results=${DBM_RESULTS:-results}
mkdir -p "$results"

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
echo "== cylinder in tension (paper 3.2), quick size: 600 elements at 50 mm/s, to its maximum strain"
build/examples/cylinder_tension --quick --vtk-every 5000 --out "$results/cylinder_tension"
/usr/bin/python3 scripts/plot_stress_strain.py "$results/cylinder_tension/stress_strain.csv" \
  "$results/cylinder_tension/stress_strain.png"

echo
echo "== tension, unloading, compression with and without closure (paper 3.3, Fig. 13), quick size"
build/examples/tension_compression --quick --out "$results/tension_compression"
/usr/bin/python3 scripts/plot_stress_strain.py "$results/tension_compression/closure/stress_strain.csv" \
  "$results/tension_compression/no_closure/stress_strain.csv" "$results/tension_compression/stress_strain.png"

echo
echo "== cylinder in compression, free ends (paper 3.3, Fig. 16), quick size: 600 elements at 250 mm/s"
build/examples/cylinder_compression --quick --ends free --out "$results/cylinder_compression"
/usr/bin/python3 scripts/plot_stress_strain.py "$results/cylinder_compression/stress_strain.csv" \
  "$results/cylinder_compression/stress_strain.png"

echo
echo "== convergence with the element count (paper Fig. 10-11), quick sizes: 300 and 600 elements, 2 seeds"
build/examples/convergence --quick --out "$results/convergence"

echo
echo "== Carpiuc single-notch plate in 2D (paper 4), quick size: 1500 elements"
build/examples/carpiuc --quick --notch single --out "$results/carpiuc"
/usr/bin/python3 scripts/plot_carpiuc.py "$results/carpiuc/forces.png" "$results/carpiuc"
/usr/bin/python3 scripts/plot_carpiuc.py --damage "$results/carpiuc/damage.png" "$results/carpiuc"

echo
echo "Results (CSV, summary.json, PNG, VTK) are in $(cd "$results" && pwd)/:"
for d in "$results"/*/; do echo "  $d"; done
