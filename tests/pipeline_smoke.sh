#!/usr/bin/env bash
# End to end, reduced: a small sweep, the curve and track plots, and the files they make.
# Usage: tests/pipeline_smoke.sh JAMLAB_BINARY
set -euo pipefail
jamlab="$1"
root="$(cd "$(dirname "$0")/.." && pwd)"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT

cat > "$scratch/base.toml" <<TOML
scenario = "circuit"
[circuit]
laps = 3
TOML
cat > "$scratch/sweep.toml" <<TOML
experiment = "base.toml"
[[vary]]
key = "control"
values = ["previous", "acc1", "acc2"]
[[vary]]
key = "circuit.robots"
values = [1, 8, 20]
TOML
"$jamlab" sweep "$scratch/sweep.toml" -j 2 --out "$scratch/out" 2> "$scratch/sweep.err"
test "$(wc -l < "$scratch/out/results.csv")" -eq 10 || { echo "results.csv should have 9 runs"; exit 1; }
if grep -q -v -e ',completed,' -e '^control,' "$scratch/out/results.csv"; then
  echo "a run did not complete:"; cat "$scratch/out/results.csv"; exit 1
fi

"$root/scripts/plot_figures.py" circuit "$scratch/out/results.csv" -o "$scratch/figures"
"$root/scripts/plot_tracks.py" "$scratch/out/runs/control=previous_robots=20" "$scratch/out/runs/control=acc2_robots=20" \
  -o "$scratch/figures/tracks" --until 200
for f in fig5-circulating-time fig8-mean-velocity tracks; do
  for suffix in png svg; do
    test -s "$scratch/figures/$f.$suffix" || { echo "missing $f.$suffix"; exit 1; }
  done
done
head -c 8 "$scratch/figures/tracks.png" | od -An -c | grep -q 'P   N   G' || { echo "tracks.png is not a PNG"; exit 1; }
grep -q '<svg' "$scratch/figures/fig5-circulating-time.svg" || { echo "fig5 svg is not an SVG"; exit 1; }
echo "pipeline: sweep, results.csv and plots fine"
