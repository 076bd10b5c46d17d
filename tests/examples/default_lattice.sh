#!/usr/bin/env bash
# The cylinder programs' default lattice: packed spheres with protected end
# layers, E_mu and r_mu calibrated on the specimen at set-up (E_M and nu_M
# within 2% of Table 3's 39.4 GPa and 0.2), contacts on in tension and in
# compression; --lattice voronoi keeps its constants, no protected ends and no
# contacts.
#   default_lattice.sh TENSION_PROGRAM COMPRESSION_PROGRAM WORKDIR
set -euo pipefail
tension=$1
compression=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
"$tension" --quick --threads 1 --out "$work/tension" >"$work/tension.log" 2>&1 ||
  { echo "default_lattice: the quick tension failed: $(cat "$work/tension.log")" >&2; exit 1; }
"$tension" --quick --threads 1 --lattice voronoi --max-strain 3e-4 --out "$work/voronoi" >"$work/voronoi.log" 2>&1 ||
  { echo "default_lattice: the Voronoi tension failed: $(cat "$work/voronoi.log")" >&2; exit 1; }
"$compression" --quick --threads 1 --max-strain 5e-4 --out "$work/compression" >"$work/compression.log" 2>&1 ||
  { echo "default_lattice: the quick compression failed: $(cat "$work/compression.log")" >&2; exit 1; }
python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
t, v, c = (json.load(open(f"{w}/{d}/summary.json")) for d in ("tension", "voronoi", "compression"))
assert t["lattice"] == "packed_spheres", t["lattice"]
assert t["protected_ends_m"] == 0.005, t["protected_ends_m"]
cal = t["elastic_calibration"]
assert cal["at_setup"], cal
assert abs(cal["E_macro_Pa"] / 39.4e9 - 1) <= 0.02, cal
assert abs(cal["nu_macro"] / 0.2 - 1) <= 0.02, cal
assert t["E_mu_Pa"] != 1.993e11 and 0.5 < t["r_mu"] < 0.7, (t["E_mu_Pa"], t["r_mu"])
assert t["contacts"]["on"] and c["contacts"]["on"], (t["contacts"], c["contacts"])
assert t["stop_reason"] == "complete_failure", t["stop_reason"]
assert v["lattice"] == "voronoi" and v["protected_ends_m"] == 0 and not v["elastic_calibration"]["at_setup"], v
assert not v["contacts"]["on"], v["contacts"]
assert v["E_mu_Pa"] == 100.3e9 and v["r_mu"] == 0.4286, (v["E_mu_Pa"], v["r_mu"])
print(f"default_lattice: packed, E_mu {t['E_mu_Pa']:.4g} Pa, r_mu {t['r_mu']:.4f} -> E_M {cal['E_macro_Pa']:.4g}, "
      f"nu_M {cal['nu_macro']:.4f}; tension {t['stop_reason']}; contacts on, off on the Voronoi lattice")
PY
