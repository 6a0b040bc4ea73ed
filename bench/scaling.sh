#!/usr/bin/env bash
# Cost against the number of discs at a fixed step count, and 1 against 2 threads.
# The column is widened at a fixed height (ρ̄ = 0.4, H = 250 D, W = 100 / 1000 / 10000 D, i.e.
# about 1.3e4 / 1.3e5 / 1.3e6 discs, fixed target, frictionless walls), so every width has the
# same physics per unit width and the time per particle-step should not change.
# Usage: bench/scaling.sh [STEPS=1000]
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-1000}
cargo build --release -q -p sandslug
bin=target/release/sandslug
run() { # threads width
  $bin bench --case dense --threads "$1" --steps "$steps" --set column.width="$2" --set column.height=250 |
    awk -v t="$1" -v w="$2" '
      /^discs/ {n=$2} /^seconds/ {s=$2} /^ns\/p-step/ {ns=$2}
      /^peak RSS/ {gsub(/[()]/, ""); b=$5}
      END {printf "| %d | %s | %d | %s | %.1f | %s |\n", t, w, n, s, ns, b}'
}
echo "steps $steps"
echo "| threads | W/D | discs | seconds | ns per particle-step | peak RSS bytes/disc |"
echo "| --- | --- | --- | --- | --- | --- |"
for w in 100 1000 10000; do run 2 "$w"; done
run 1 1000
