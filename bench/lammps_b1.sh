#!/usr/bin/env bash
# Compare sandslug with LAMMPS on case B1 (the identical initial state, the same step count),
# alternating the two programs. Usage: bench/lammps_b1.sh [ROUNDS] [STEPS]
# Needs `lmp` and `mpirun` (apt-get install -y lammps) and a release build of sandslug.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
steps=${2:-20000}
command -v lmp >/dev/null || { echo "lmp not found: apt-get install -y lammps" >&2; exit 1; }
cargo build --release -q -p sandslug
bin=target/release/sandslug
work=$(mktemp -d)
deck=../shared/lammps/in.case.force
[ -f "$deck" ] || deck=bench/in.case.force
dt=$($bin bench --steps 1 --write-data "$work/b1.data" | sed -n 's/.*dt = \([0-9.e+-]*\) s.*/\1/p')
for r in $(seq "$rounds"); do
  s=$($bin bench --threads 2 --steps "$steps" | awk '/^seconds/ {print $2}')
  start=$(date +%s.%N)
  mpirun --allow-run-as-root -np 2 lmp -log none -screen none -in "$deck" -var data "$work/b1.data" \
    -var gp 1859050.98 -var gw 1314547.56 -var dt "$dt" -var mu 0.7 -var mu_side 0.0 -var sides 1 \
    -var nsteps "$steps" -var every 1000 >/dev/null
  l=$(echo "$(date +%s.%N) - $start" | bc -l)
  printf 'round %d: sandslug %.2f s, LAMMPS %.2f s, ratio %.2f\n' "$r" "$s" "$l" "$(echo "$l / $s" | bc -l)"
done
rm -rf "$work"
