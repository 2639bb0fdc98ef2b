#!/usr/bin/env bash
# scripts/score_plant.py on a tiny real plant sweep (light tasks, 2 and 4 robots, 4 products, two
# seeds): the columns jamlab writes are the ones the script reads, and the claims that need
# robot counts or loads the sweep lacks are not met. The claims' outcomes on hand-made results:
# tests/test_score_plant.py.
# Usage: tests/score_plant_test.sh JAMLAB_BINARY
set -euo pipefail
jamlab="$1"
root="$(cd "$(dirname "$0")/.." && pwd)"
score="$root/scripts/score_plant.py"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
fail() { echo "score_plant_test: $*" >&2; exit 1; }

cat > "$scratch/base.toml" <<TOML
scenario = "plant"
[plant]
products = 4
TOML
cat > "$scratch/sweep.toml" <<TOML
experiment = "base.toml"
[set]
output.trajectory = false
[[vary]]
key = "plant.probability"
values = [0.3]
[[vary]]
key = "control"
values = ["previous", "acc1", "acc2"]
[[vary]]
key = "plant.robots"
values = [2, 4]
[[vary]]
key = "seed"
values = [1, 2]
TOML
"$jamlab" sweep "$scratch/sweep.toml" -j 2 --out "$scratch/real" 2> /dev/null
"$score" "$scratch/real" --json "$scratch/real.json" --markdown "$scratch/real.md" > /dev/null
/usr/bin/python3 - "$scratch/real.json" "$scratch/real/results.csv" <<'PY' || fail "the real sweep was not read as written (above)"
import csv, json, statistics, sys
r = json.load(open(sys.argv[1]))
assert r["seeds"] == [1, 2], r["seeds"]
assert r["claims"]["P1"]["reason"] == "no ACC (I) runs at 6 robots, light tasks", r["claims"]["P1"]
assert r["claims"]["P2"]["reason"].startswith("no previous runs at 10 robots, medium tasks"), r["claims"]["P2"]
assert not any(c["met"] for c in r["claims"].values()), r["claims"]
rows = [x for x in csv.DictReader(open(sys.argv[2])) if x["control"] == "acc1" and x["plant.robots"] == "4"]
expected = statistics.fmean(float(x["operation_time"]) for x in rows)
assert abs(r["means"]["0.3"]["4"]["acc1"]["operation_time"] - expected) < 1e-9, r["means"]["0.3"]["4"]
PY
grep -q '^| P1 | no |' "$scratch/real.md" || fail "markdown table missing"

# A directory that is no sweep: one line, exit 2, nothing written.
set +e
"$score" "$scratch/absent" --json "$scratch/absent.json" 2> "$scratch/absent.err"; status=$?
set -e
[[ $status -eq 2 && $(wc -l < "$scratch/absent.err") -eq 1 && ! -e "$scratch/absent.json" ]] || fail "bad input: exit $status"
echo "score_plant: a real sweep read, bad input refused"
