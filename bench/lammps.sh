#!/usr/bin/env bash
# Compare sandslug with LAMMPS on a benchmark case (the identical initial state, the same step
# count), alternating the two programs ROUNDS times and printing each ratio and the median.
# Usage: bench/lammps.sh [--kernel K[,K...]|all] [CASE=b1|dense] [ROUNDS=3] [STEPS=case default]
# Needs `lmp` and `mpirun` (apt-get install -y lammps) and builds sandslug in release mode.
# --kernel names sandslug's passes (default auto, the fastest this processor runs; `all`: every
# kernel it runs, each timed in every round beside the same LAMMPS run). Both programs are timed
# as whole processes (start to exit, the generation of the column included for sandslug).
# The LAMMPS deck and its data file come from `sandslug export lammps` on the benchmark's case
# (the same generator, seed and physics as `sandslug bench --case CASE`). sandslug runs on 2
# threads, LAMMPS on 2 MPI ranks split across the width (`processors 2 1 1`). The CPU, the kernel
# and the pair pass that ran are printed with the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
kernels=auto
if [ "${1:-}" = --kernel ]; then
  kernels=${2:?--kernel needs a name}
  shift 2
fi
case=${1:-b1}
rounds=${2:-3}
steps=${3:-}
threads=2
command -v lmp >/dev/null || { echo "lmp not found: apt-get install -y lammps" >&2; exit 1; }
command -v mpirun >/dev/null || { echo "mpirun not found: apt-get install -y lammps" >&2; exit 1; }
# The benchmark's case as a case file: what `sandslug bench --case CASE` builds in.
case $case in
  b1) height=1000; density=0.2; default_steps=20000 ;;
  dense) height=500; density=0.4; default_steps=24000 ;;
  *) echo "case must be b1 or dense" >&2; exit 2 ;;
esac
steps=${steps:-$default_steps}
cargo build --release -q -p sandslug
bin=target/release/sandslug
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/case.toml" <<TOML
[column]
velocity = 500.0
seed = 1
sides = "walls"
width = 100
height = $height
relative_density = $density
[side_walls]
friction = 0.0
TOML
$bin export lammps "$work/case.toml" "$work/lmp" >/dev/null
# The exported deck with the benchmark's step count, 2 ranks across the width, and no output
# but every 1000 steps.
sed -i -e 's/^atom_style sphere$/atom_style sphere\nprocessors 2 1 1/' \
  -e "s/^run .*/run $steps/" -e 's/^thermo [0-9]*$/thermo 1000/' "$work/lmp/in.sandslug"
grep -q '^processors 2 1 1$' "$work/lmp/in.sandslug" || { echo "unexpected deck layout" >&2; exit 1; }
mpiflags=()
[ "$(id -u)" = 0 ] && mpiflags+=(--allow-run-as-root)
cpu=$(lscpu | sed -n 's/^Model name: *//p' | head -n 1)
avx512=$(grep -qw avx512f /proc/cpuinfo && echo "AVX-512F" || echo "no AVX-512F")
if [ "$kernels" = all ]; then
  kernels=""
  for k in scalar avx2 avx512 neon; do
    $bin bench --case "$case" --steps 1 --kernel "$k" >/dev/null 2>&1 && kernels+="${kernels:+,}$k"
  done
fi
IFS=, read -ra kernel_list <<<"$kernels"
names=()
for k in "${kernel_list[@]}"; do
  names+=("$($bin bench --case "$case" --steps 1 --kernel "$k" | sed -n 's/^pair pass *//p')")
done
echo "CPU: $cpu ($avx512), Linux $(uname -r); sandslug kernels: ${names[*]}"
elapsed() { local t0; t0=$(date +%s.%N); "$@" >/dev/null; echo "$(date +%s.%N) - $t0" | bc -l; }
declare -A ratios
for r in $(seq "$rounds"); do
  l=$(cd "$work/lmp" && elapsed mpirun "${mpiflags[@]}" -np "$threads" lmp -log none -screen none -in in.sandslug)
  for i in "${!kernel_list[@]}"; do
    s=$(elapsed "$bin" bench --case "$case" --threads "$threads" --steps "$steps" --kernel "${kernel_list[$i]}")
    ratio=$(echo "$l / $s" | bc -l)
    ratios[${names[$i]}]+="$ratio "
    printf 'round %d: %s %s steps, sandslug (%s) %.2f s, LAMMPS %.2f s, ratio %.2f\n' \
      "$r" "$case" "$steps" "${names[$i]}" "$s" "$l" "$ratio"
  done
done
for name in "${names[@]}"; do
  median=$(printf '%s\n' ${ratios[$name]} | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}')
  printf 'median ratio (LAMMPS time / sandslug time), %s kernel, over %d rounds: %.2f\n' "$name" "$rounds" "$median"
done
