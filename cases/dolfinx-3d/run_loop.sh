#!/usr/bin/env bash
# The 3D adaptive loop: aftmesh meshes the unit cube (cases/cube/surface.mesh, size 0.1), then
# aftmesh adapt drives solve.py (dolfinx, Poisson with a thin curved layer) for 3 iterations,
# remeshing at complexities 3000 and 6000, then check_errors.py asserts that the L2 error
# against the exact solution is lower at the last iteration than at the first.
#   cases/dolfinx-3d/run_loop.sh [AFTMESH] [PYTHON] [OUT]
# Exit 77 (skipped) where dolfinx is not installed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo_root=$(cd "$here/../.." && pwd)
aftmesh=${1:-build/release/app/aftmesh}
python=${2:-/usr/bin/python3}
out=${3:-out/dolfinx-3d}
if ! "$python" -c "import dolfinx" 2>/dev/null; then
  echo "dolfinx is not importable by $python: skipped"
  exit 77
fi
rm -rf "$out"
mkdir -p "$out"
"$aftmesh" mesh "$repo_root/cases/cube/surface.mesh" --size 0.1 -o "$out/initial.xdmf"
# K = 3 solver runs, K - 1 = 2 remeshes: one complexity per remesh (the last is repeated).
"$aftmesh" adapt --solver "'$python' '$here/solve.py' {mesh} {solution} --errors '$out/errors.csv'" \
  --initial "$out/initial.xdmf" --iterations 3 --complexity 3000,6000 \
  --field u --hmax 0.2 --gradation 1.5 --max-aspect 20 -o "$out/loop"
"$python" "$here/check_errors.py" "$out/errors.csv" --min-rows 3
