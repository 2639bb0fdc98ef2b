#!/usr/bin/env bash
# scripts/score_claims.py on a small real sweep: the literal reading, 1-6 and 20 robots, two
# seeds, two values of damper.stopped_gain (two combinations), 1000 s each (the jam claims'
# window). Up to 6 robots the three controls drive alike (S1 met in both seeds); the literal
# reading never jams, so S5 and S6 find no congestion; S2 and S3 need counts the sweep lacks.
# The scores are the same twice, and the velocities are results.csv's. Then a sweep without
# the seed axis is scored as one seed.
# Usage: tests/score_claims_sweep.sh JAMLAB_BINARY
set -euo pipefail
jamlab="$1"
root="$(cd "$(dirname "$0")/.." && pwd)"
scorer="$root/scripts/score_claims.py"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
fail() { echo "score_claims_sweep: $*"; exit 1; }

cat > "$scratch/base.toml" <<TOML
scenario = "circuit"
duration = 1000.0  # s: the runs end here, completed, with the window the jam claims need
[output]
trajectory_until = 1000.0
TOML
cat > "$scratch/sweep.toml" <<TOML
experiment = "base.toml"
[[vary]]
key = "damper.stopped_gain"
values = [1.0, 2.0]
[[vary]]
key = "control"
values = ["previous", "acc1", "acc2"]
[[vary]]
key = "circuit.robots"
values = [1, 2, 3, 4, 5, 6, 20]
[[vary]]
key = "seed"
values = [1, 2]
TOML
"$jamlab" sweep "$scratch/sweep.toml" -j 2 --out "$scratch/sweep" 2> "$scratch/sweep.err" || { cat "$scratch/sweep.err"; fail "the sweep failed"; }

"$scorer" "$scratch/sweep" --jamlab "$jamlab" --json "$scratch/scores.json" --markdown "$scratch/scores.md" > "$scratch/table.txt"
"$scorer" "$scratch/sweep" --jamlab "$jamlab" --json "$scratch/again.json" > /dev/null
cmp -s "$scratch/scores.json" "$scratch/again.json" || fail "two scorings of one sweep differ"

/usr/bin/python3 - "$scratch/scores.json" "$scratch/sweep/results.csv" <<'PY' || fail "unexpected scores (above)"
import csv, json, sys
report = json.load(open(sys.argv[1]))
combinations = report["combinations"]
assert len(combinations) == 2, len(combinations)
assert sorted(c["axes"]["damper.stopped_gain"] for c in combinations) == ["1.0", "2.0"], [c["axes"] for c in combinations]
for c in combinations:
    assert c["seeds"] == ["1", "2"] and c["robot_counts"] == [1, 2, 3, 4, 5, 6, 20], c
    met = c["claims_met"]
    assert met["S1"] == 2 and met["S2"] == met["S3"] == met["S5"] == met["S6"] == 0, (c["combination"], met)
    assert c["collisions"] == 0, c
    claims = c["per_seed"]["1"]["claims"]
    assert claims["S2"]["reason"] == "not in the sweep: N = 7, 8, 9, 10, 11, 12", claims["S2"]
    assert claims["S5"]["reason"] == "no congestion", claims["S5"]
    dense = c["per_seed"]["1"]["quantities"]["dense"]
    assert dense["acc1"]["start_up_end"] is not None and dense["acc1"]["spacing_cv"] < 0.05, dense["acc1"]
    assert dense["acc2"]["moving_damper_steps"] is not None, dense["acc2"]  # the damper column was read
# The velocities are results.csv's.
rows = {(r["damper.stopped_gain"], r["control"], r["circuit.robots"], r["seed"]): float(r["mean_velocity"])
        for r in csv.DictReader(open(sys.argv[2]))}
for c in combinations:
    gain = c["axes"]["damper.stopped_gain"]
    for seed, result in c["per_seed"].items():
        for control, by_robots in result["quantities"]["velocities"].items():
            for robots, v in by_robots.items():
                assert v == rows[(gain, control, robots, seed)], (gain, control, robots, seed, v)
PY
grep -q '^## Strict claim scores' "$scratch/scores.md" || fail "no report section in scores.md"
test "$(wc -l < "$scratch/table.txt")" -eq 3 || { cat "$scratch/table.txt"; fail "the table should have a header and 2 rows"; }

# A sweep without the seed axis is one seed, labelled "-".
cat > "$scratch/no-seed.toml" <<TOML
experiment = "base.toml"
[set]
duration = 20.0
[[vary]]
key = "control"
values = ["previous", "acc1", "acc2"]
[[vary]]
key = "circuit.robots"
values = [1]
TOML
"$jamlab" sweep "$scratch/no-seed.toml" -j 2 --out "$scratch/no-seed" 2> "$scratch/no-seed.err" || { cat "$scratch/no-seed.err"; fail "the no-seed sweep failed"; }
"$scorer" "$scratch/no-seed" --jamlab "$jamlab" --json "$scratch/no-seed.json" > /dev/null || fail "a sweep without seeds was not scored"
/usr/bin/python3 -c "import json,sys; c=json.load(open(sys.argv[1]))['combinations'][0]; assert c['seeds']==['-'], c['seeds']" \
  "$scratch/no-seed.json" || fail "a sweep without seeds is not one seed"

# A directory that is no sweep is refused: one line, exit 2, nothing written.
status=0
"$scorer" "$scratch/sweep/runs" --jamlab "$jamlab" --json "$scratch/none.json" > "$scratch/none.out" 2> "$scratch/none.msg" || status=$?
test "$status" -eq 2 || fail "a directory without results.csv: exit $status, not 2"
test "$(wc -l < "$scratch/none.msg")" -eq 1 || fail "the refusal is not one line"
test ! -e "$scratch/none.json" || fail "a refused scoring wrote its JSON"
echo "score_claims: 2 combinations scored on a real sweep (S1 2/2, S5 and S6 no congestion), a sweep without seeds as one seed"
