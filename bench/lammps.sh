#!/usr/bin/env bash
# Compare sandslug with LAMMPS on a benchmark case (the identical initial state, the same step
# count), alternating the two programs ROUNDS times and printing each ratio and the median.
# Usage: bench/lammps.sh [CASE=b1|dense] [ROUNDS=3] [STEPS=case default]
# Needs `lmp` and `mpirun` (apt-get install -y lammps) and builds sandslug in release mode.
# sandslug runs on 2 threads, LAMMPS on 2 MPI ranks split across the width (the deck's
# `processors 2 1 1`).
set -euo pipefail
cd "$(dirname "$0")/.."
case=${1:-b1}
rounds=${2:-3}
steps=${3:-}
threads=2
command -v lmp >/dev/null || { echo "lmp not found: apt-get install -y lammps" >&2; exit 1; }
command -v mpirun >/dev/null || { echo "mpirun not found: apt-get install -y lammps" >&2; exit 1; }
if [ -z "$steps" ]; then
  case $case in b1) steps=20000 ;; dense) steps=24000 ;; *) echo "case must be b1 or dense" >&2; exit 2 ;; esac
fi
cargo build --release -q -p sandslug
bin=target/release/sandslug
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
deck=../shared/lammps/in.case.force
[ -f "$deck" ] || deck=bench/in.case.force
dt=$($bin bench --case "$case" --steps 1 --write-data "$work/state.data" | sed -n 's/.*dt = \([0-9.e+-]*\) s.*/\1/p')
mpiflags=()
[ "$(id -u)" = 0 ] && mpiflags+=(--allow-run-as-root)
ratios=()
for r in $(seq "$rounds"); do
  s=$($bin bench --case "$case" --threads "$threads" --steps "$steps" | awk '/^seconds/ {print $2}')
  start=$(date +%s.%N)
  mpirun "${mpiflags[@]}" -np "$threads" lmp -log none -screen none -in "$deck" -var data "$work/state.data" \
    -var gp 1859050.98 -var gw 1314547.56 -var dt "$dt" -var mu 0.7 -var mu_side 0.0 -var sides 1 \
    -var nsteps "$steps" -var every 1000 >/dev/null
  l=$(echo "$(date +%s.%N) - $start" | bc -l)
  ratio=$(echo "$l / $s" | bc -l)
  ratios+=("$ratio")
  printf 'round %d: %s %s steps, sandslug %.2f s, LAMMPS %.2f s, ratio %.2f\n' "$r" "$case" "$steps" "$s" "$l" "$ratio"
done
median=$(printf '%s\n' "${ratios[@]}" | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}')
printf 'median ratio (LAMMPS time / sandslug time) over %d rounds: %.2f\n' "$rounds" "$median"
