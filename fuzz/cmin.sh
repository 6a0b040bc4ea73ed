#!/usr/bin/env bash
# Minimise fuzz/corpus/<target> (all targets without arguments), keeping the hand-written inputs
# (seed_*, edge_*, bad_*, regress_*) under their names: only what libFuzzer found (hex names) is
# merged back, and only where it adds coverage beyond the named inputs. Extra folders given after
# the target (e.g. a working corpus grown elsewhere) are merged in too.
# Needs `cargo +nightly fuzz build` (or RUSTC_BOOTSTRAP=1 cargo fuzz build) first.
set -euo pipefail
cd "$(dirname "$0")"
bin=target/x86_64-unknown-linux-gnu/release
if [ $# -eq 0 ]; then targets=(lammps_data csv_xy case_toml checkpoint); else targets=("$1"); fi
extra=("${@:2}")
for t in "${targets[@]}"; do
  found=$(mktemp -d)
  find "corpus/$t" -maxdepth 1 -type f ! -name 'seed_*' ! -name 'edge_*' ! -name 'bad_*' \
    ! -name 'regress_*' -exec mv -t "$found" {} +
  "$bin/$t" -set_cover_merge=1 -rss_limit_mb=512 -malloc_limit_mb=256 "corpus/$t" "$found" "${extra[@]}" \
    2>&1 | grep -E '^MERGE-OUTER: [0-9]+ new files|MERGE-OUTER: [0-9]+ files' || true
  rm -rf "$found"
  echo "$t: $(find "corpus/$t" -type f | wc -l) files, $(du -sk "corpus/$t" | cut -f1) KiB"
done
