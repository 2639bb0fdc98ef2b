#!/usr/bin/python3
"""The +-20 % sensitivity of a preset: for every numeric value of the preset that differs from
the literal reading, its main job (the preset's Figs. 5/8 sweep: 1-20 robots, the three controls,
its seeds) with that value alone moved to 0.8 and 1.2 times, scored by scripts/score_claims.py;
docs/reproduction.md (scripts/make_report.py) lists the claims each move loses.

    scripts/run_sensitivity.py PRESET_DIR [--config experiments/report.toml] [--out results/sensitivity]
                               [--jamlab build/src/jamlab] [-j 2] [--only KEY ...] [--plan]

The values that differ are read as the report reads them: from the resolved configurations of
the main jobs of `figures` (which must be PRESET_DIR's) and `literal` in the report
configuration. For each KEY it writes OUT/KEY/sweep.toml (PRESET_DIR's fig5-fig8-circuit.toml
with one more axis, KEY = [0.8 x, 1.2 x]), runs it into OUT/KEY/sweep and scores it into
OUT/KEY/claims.json. A sweep resumes, so a second call only runs what is missing.

A move jamlab refuses (`jamlab sweep --check`) is tried once more at the nearest whole number
when the preset's value is whole (a duration must be whole steps of a 1 s step: 0.8 x 28 s runs
as 22 s); a move refused even so (a gap below d_min, say) is not run. OUT/KEY/moves.json records
every move as run (its value, which may be the whole number) or refused (jamlab's reason), and
the report shows both. --plan writes the sweep files of the exact moves and prints them,
checking and running nothing. Bad input: one line, exit 2.
"""

import argparse
import importlib.util
import json
import math
import pathlib
import subprocess
import sys
import tempfile
import tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent
FACTORS = (0.8, 1.2)


def report_module():
    spec = importlib.util.spec_from_file_location("make_report", ROOT / "scripts" / "make_report.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def toml_value(value):
    """A TOML value of a string, number, boolean or list of them (JSON's spelling is TOML's for these)."""
    if isinstance(value, float) and not math.isfinite(value):
        return ("inf" if value > 0 else "-inf") if math.isinf(value) else "nan"
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    return json.dumps(value)


def moved(value, factor):
    """value x factor, to 12 significant digits (0.8 x 18 is 14.4, not 14.400000000000002); a whole number stays one."""
    return round(value * factor) if isinstance(value, int) else float(f"{value * factor:.12g}")


def sweep_text(report, preset, key, values):
    """PRESET_DIR's main-job sweep with KEY varied over `values` as its first axis."""
    path = preset / "fig5-fig8-circuit.toml"
    sweep = tomllib.loads(path.read_text())
    lines = [f"# {key} moved by -20 % and +20 % in {path} (scripts/run_sensitivity.py)",
             f"experiment = {toml_value(str((preset / sweep['experiment']).resolve()))}"]
    if sweep.get("set"):
        lines.append("[set]")
        lines += [f"{k} = {toml_value(v)}" for k, v in report.flatten(sweep["set"])]
    lines += ["[[vary]]", f"key = {toml_value(key)}", f"values = {toml_value(values)}"]
    for axis in sweep.get("vary", []):
        lines.append("[[vary]]")
        lines += [f"{k} = {toml_value(v)}" for k, v in axis.items()]
    return "\n".join(lines) + "\n"


def refusal(jamlab, sweep_file_text):
    """jamlab's one-line reason for refusing a sweep (its --check), or None when every run is accepted."""
    with tempfile.TemporaryDirectory() as scratch:
        path = pathlib.Path(scratch) / "sweep.toml"
        path.write_text(sweep_file_text)
        done = subprocess.run([str(jamlab), "sweep", str(path), "--check"], capture_output=True, text=True)
    if done.returncode == 0:
        return None
    lines = done.stderr.strip().splitlines()
    return lines[-1].split(": ")[-1] if lines else f"jamlab exited with {done.returncode}"


def checked_moves(jamlab, report, preset, key, now):
    """Each move of `now` as {"factor", "value"} when jamlab accepts it (retried at the nearest whole number when
    `now` is whole), else {"factor", "value", "refused": reason}."""
    moves = []
    for factor in FACTORS:
        value = moved(now, factor)
        reason = refusal(jamlab, sweep_text(report, preset, key, [value]))
        if reason is not None and float(now).is_integer() and not float(value).is_integer():
            whole = float(round(value))
            if refusal(jamlab, sweep_text(report, preset, key, [whole])) is None:
                value, reason = whole, None
        moves.append({"factor": factor, "value": value, **({"refused": reason} if reason else {})})
    return moves


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("preset", type=pathlib.Path, metavar="PRESET_DIR")
    parser.add_argument("--config", type=pathlib.Path, default=ROOT / "experiments" / "report.toml")
    parser.add_argument("--out", type=pathlib.Path, default=ROOT / "results" / "sensitivity")
    parser.add_argument("--jamlab", type=pathlib.Path, default=ROOT / "build" / "src" / "jamlab")
    parser.add_argument("-j", "--jobs", type=int, default=2)
    parser.add_argument("--only", nargs="+", metavar="KEY", help="move only these values")
    parser.add_argument("--plan", action="store_true", help="write the sweep files, print the plan, run nothing")
    args = parser.parse_args()
    report = report_module()
    try:
        config = report.load_config(args.config)
    except report.BadConfig as error:
        print(f"run_sensitivity: {error}", file=sys.stderr)
        return 2
    preset_values, literal_values = report.configuration(config["figures"]), report.configuration(config["literal"])
    problem = None
    if not (args.preset / "fig5-fig8-circuit.toml").is_file():
        problem = f"{args.preset}: no fig5-fig8-circuit.toml (not a preset directory)"
    elif preset_values is None or literal_values is None:
        problem = f"{args.config}: the main jobs of figures and literal have not run (scripts/run-main)"
    if problem:
        print(f"run_sensitivity: {problem}", file=sys.stderr)
        return 2
    numeric = [(key, now) for key, _, now in report.differing_values(preset_values, literal_values)
               if isinstance(now, (int, float)) and not isinstance(now, bool) and math.isfinite(now) and now != 0]
    if args.only:
        unknown = sorted(set(args.only) - {key for key, _ in numeric})
        if unknown:
            print(f"run_sensitivity: {', '.join(unknown)}: not a numeric value that differs from the literal reading "
                  f"(those are: {', '.join(key for key, _ in numeric)})", file=sys.stderr)
            return 2
        numeric = [(key, now) for key, now in numeric if key in args.only]
    status = 0
    for key, now in numeric:
        directory = args.out / key
        directory.mkdir(parents=True, exist_ok=True)
        if args.plan:
            values = [moved(now, f) for f in FACTORS]
            (directory / "sweep.toml").write_text(sweep_text(report, args.preset.resolve(), key, values))
            print(f"{key} = {now:g}: {', '.join(f'{v:g}' for v in values)} -> {directory}")
            continue
        moves = checked_moves(args.jamlab, report, args.preset.resolve(), key, now)
        (directory / "moves.json").write_text(json.dumps(moves, indent=2) + "\n")
        values = [m["value"] for m in moves if "refused" not in m]
        print(f"{key} = {now:g}: " + ", ".join(f"{m['value']:g}" + (f" (refused: {m['refused']})" if "refused" in m
                                                                    else "") for m in moves) + f" -> {directory}")
        if not values:
            continue
        (directory / "sweep.toml").write_text(sweep_text(report, args.preset.resolve(), key, values))
        done = subprocess.run([str(args.jamlab), "sweep", str(directory / "sweep.toml"), "-j", str(args.jobs),
                               "--out", str(directory / "sweep")])
        status = status or done.returncode
        scored = subprocess.run([str(ROOT / "scripts" / "score_claims.py"), str(directory / "sweep"), "--jamlab",
                                 str(args.jamlab), "--json", str(directory / "claims.json")])
        status = status or scored.returncode
    return status


if __name__ == "__main__":
    sys.exit(main())
