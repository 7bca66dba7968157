#!/bin/sh
# cgnscheck (cgns-convert) checks the .cgns files we write: cgns_sample writes a 2D and a 3D
# mesh with markers and fields, and the test fails on any ERROR line (cgnscheck exits 0 even
# then). Its warnings are printed, not failed on. Exits 77 (skipped) without cgnscheck.
# Usage: cgnscheck.sh <cgns_sample> <work directory>
set -u
sample=$1
dir=$2
if ! command -v cgnscheck >/dev/null 2>&1; then
  echo "cgnscheck: SKIP: cgnscheck not found (apt-get install cgns-convert)"
  exit 77
fi
rm -rf "$dir" && mkdir -p "$dir" || exit 1
"$sample" "$dir" || { echo "cgnscheck: cgns_sample failed"; exit 1; }
status=0
for name in square cube; do
  file="$dir/$name.cgns"
  out=$(cgnscheck "$file" 2>&1)
  rc=$?
  echo "== cgnscheck $name.cgns (exit $rc)"
  echo "$out" | grep -E '^(WARNING|ERROR)|^[0-9]+ (warnings|errors)' | sort | uniq -c
  if [ $rc -ne 0 ] || echo "$out" | grep -q 'ERROR' || ! echo "$out" | grep -q '^checking complete'; then
    echo "cgnscheck: $name.cgns FAILED; full output:"
    echo "$out"
    status=1
  fi
done
exit $status
