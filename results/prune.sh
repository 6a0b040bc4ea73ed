#!/usr/bin/env bash
# Prune a `sandslug paper` output folder to what its figures and checks read, so that it can be
# committed under results/ and re-judged by rerunning the same `sandslug paper` command on it
# (finished points are recognised by their summary.json; nothing runs again).
#
#   results/prune.sh results/quick
#   results/prune.sh results/sandwich-core-strength      # a `sandslug sweep` folder
#
# Every point keeps case.toml and summary.json. timeseries.csv is kept for the sweeps whose
# figures draw time histories (A_5b, B_M, C_*); profiles.csv for the points Fig. 7 draws
# (A_e or A_e_w at v̄0 = 0.304, e = 0.99 and the largest e ≤ 0.5, i.e. 0.5). In a sweep
# folder (points/ at its top) every point keeps case.toml, summary.json and timeseries.csv.
# Reports, the points' own figures and checkpoints go.
set -euo pipefail
dir=${1:?usage: results/prune.sh DIR}
if [ -d "$dir/points" ] && [ ! -d "$dir/runs" ]; then
    for p in "$dir"/points/*/; do
        for f in "$p"* "$p".[!.]*; do
            [ -e "$f" ] || continue
            case $(basename "$f") in
                case.toml|summary.json|timeseries.csv) ;;
                *) rm -rf -- "$f" ;;
            esac
        done
    done
    exit 0
fi
[ -d "$dir/runs" ] || { echo "prune.sh: $dir has neither runs/ nor points/" >&2; exit 2; }
for p in "$dir"/runs/*/points/*/; do
    sweep=$(basename "$(dirname "$(dirname "$p")")")
    name=$(basename "$p")
    keep="case.toml summary.json"
    case $sweep in
        A_5b|B_M|C_*) keep="$keep timeseries.csv" ;;
    esac
    case $sweep/$name in
        A_e/*normalised_velocity=0.304_restitution=0.99|A_e/*normalised_velocity=0.304_restitution=0.5|\
        A_e_w/*normalised_velocity=0.304_restitution=0.99|A_e_w/*normalised_velocity=0.304_restitution=0.5)
            keep="$keep profiles.csv" ;;
    esac
    for f in "$p"* "$p".[!.]*; do
        [ -e "$f" ] || continue
        b=$(basename "$f")
        case " $keep " in
            *" $b "*) ;;
            *) rm -rf -- "$f" ;;
        esac
    done
done
