#!/usr/bin/env bash
# cylinder_tension --protected-ends runs the paper's model and the energy-conjugate
# law (the two laws of the packed-lattice comparisons, docs/verification.md
# section 7), each with its own law: the summaries name it and their G_f differ;
# another --effects runs with protected ends too.
#   protected_ends_effects.sh PROGRAM WORKDIR      (PROGRAM: cylinder_tension)
set -euo pipefail
program=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
run=(--quick --lattice packed --protected-ends 0.005 --threads 1)
fail() { echo "protected_ends_effects: $*" >&2; exit 1; }
field() { sed -n "s/^ *\"$2\": *\"\{0,1\}\([^\",]*\)\"\{0,1\},\{0,1\}$/\1/p" "$work/$1/summary.json"; }

for law in all energy_conjugate; do
  "$program" "${run[@]}" --effects "$law" --out "$work/$law" >"$work/$law.log" 2>&1 ||
    fail "--effects $law with --protected-ends failed: $(cat "$work/$law.log")"
  [ "$(field "$law" effects)" = "$law" ] || fail "$law: summary.json has effects '$(field "$law" effects)'"
  [ "$(field "$law" energy_balance_holds)" = "true" ] || fail "$law: the energy balance broke"
  [ "$(field "$law" failed)" = "true" ] || fail "$law: no complete failure"
done
gf_all=$(field all Gf_J_m2)
gf_ec=$(field energy_conjugate Gf_J_m2)
[ -n "$gf_all" ] && [ -n "$gf_ec" ] || fail "no Gf_J_m2 in the summaries"
[ "$gf_all" != "$gf_ec" ] || fail "the two laws gave the same G_f ($gf_all): the variant was not run"

# Every model of the programs carries effect::damage_factor: another law runs
# with protected ends too, and says so.
"$program" "${run[@]}" --effects mode_I --out "$work/mode_I" >"$work/mode_I.log" 2>&1 ||
  fail "--effects mode_I with --protected-ends failed: $(cat "$work/mode_I.log")"
[ "$(field mode_I protected_ends_m)" = "0.005" ] || fail "mode_I: protected_ends_m is '$(field mode_I protected_ends_m)'"
[ "$(field mode_I energy_balance_holds)" = "true" ] || fail "mode_I: the energy balance broke"
echo "protected_ends_effects: G_f $gf_all (all) and $gf_ec (energy_conjugate) J/m^2; mode_I runs with them too"
