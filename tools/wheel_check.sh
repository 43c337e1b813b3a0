#!/usr/bin/env bash
# The wheel as a user gets it: built by maturin, installed into a fresh venv with no Rust
# toolchain on PATH, and run from a directory outside the checkout, so that nothing imports
# the source tree by accident. Prints the wheel's size and the time of `pip install` of the
# wheel plus the first `mtrrt plan` (the venv's own creation not counted).
#   tools/wheel_check.sh            (after the README's test command made .venv)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$root/.venv/bin/pip" install --quiet "maturin>=1.7,<2"
(cd "$root" && .venv/bin/maturin build --release --quiet --out "$work/dist")
wheel=$(ls "$work"/dist/mtrrt-*.whl)
echo "wheel: $(basename "$wheel"), $(du -k "$wheel" | cut -f1) KB"

# PATH without cargo, rustc or rustup: the user's machine has no Rust toolchain.
bare=$(tr ':' '\n' <<<"$PATH" | grep -v -e cargo -e rustup | paste -sd: -)
if PATH="$bare" command -v cargo >/dev/null || PATH="$bare" command -v rustc >/dev/null; then
  echo "wheel_check: cargo or rustc still on PATH" >&2
  exit 1
fi

cd "$work"
PATH="$bare" python3 -m venv venv
began=$(date +%s%N)  # the issue's measure: pip install of the wheel, then the first plan
PATH="$bare" venv/bin/pip install --quiet "$wheel"
PATH="$bare" venv/bin/mtrrt plan maze --planner mt-rrt --plot maze.png
echo "pip install + first plan: $(( ($(date +%s%N) - began) / 1000000 )) ms"
test -s maze.png

PATH="$bare" venv/bin/python - "$root" <<'PY'
import sys
from pathlib import Path
import mtrrt
root = Path(sys.argv[1])
assert root not in Path(mtrrt.__file__).resolve().parents, f"mtrrt imported from the checkout: {mtrrt.__file__}"
print(f"mtrrt {mtrrt.__version__} ({mtrrt.__commit__}) from {Path(mtrrt.__file__).parent}")
PY
PATH="$bare" venv/bin/pip install --quiet pytest
PATH="$bare" venv/bin/python -m pytest -q -p no:cacheprovider --rootdir "$root" \
  "$root/tests/test_planner.py" "$root/tests/test_provenance.py" "$root/tests/test_cli.py"
