#!/usr/bin/env bash
# The adaptive loop of #7 point 5: aftmesh adapt drives solve.py (dolfinx) for 6 iterations at
# complexities 1000, 2000, ..., 16000, then check_errors.py asserts that the error against the
# exact solution falls at every iteration. A ctest (case.dolfinx_boundary_layer) runs it.
#   cases/dolfinx-boundary-layer/run_loop.sh [AFTMESH] [PYTHON] [OUT]
# Exit 77 (skipped) where dolfinx is not installed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
aftmesh=${1:-build/release/app/aftmesh}
python=${2:-/usr/bin/python3}
out=${3:-out/dolfinx-boundary-layer}
if ! "$python" -c "import dolfinx" 2>/dev/null; then
  echo "dolfinx is not importable by $python: skipped"
  exit 77
fi
rm -rf "$out"
mkdir -p "$out"
"$aftmesh" mesh "$here/domain.json" -o "$out/initial.xdmf"
"$aftmesh" adapt --solver "'$python' '$here/solve.py' {mesh} {solution} --errors '$out/errors.csv'" \
  --initial "$out/initial.xdmf" --iterations 6 --complexity 1000,2000,4000,8000,16000 \
  --field u --hmax 0.1 --gradation 1.5 --max-aspect 1000 -o "$out/loop"
"$python" "$here/check_errors.py" "$out/errors.csv" --min-rows 6
