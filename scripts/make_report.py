#!/usr/bin/python3
"""Writes docs/reproduction.md: the paper's claims read strictly, each beside its sentence; the
strict scores (per claim and per seed) of the readings and presets named in a report
configuration, side by side; every value of the reported preset that differs from the literal
reading, how it was chosen and its +-20 % sensitivity; the figures. Copies the figures it shows
into docs/figures/ (the reported preset) and docs/figures/literal/.

    scripts/make-report        # runs the main job and the plant figures, then this script
    scripts/make_report.py [--config experiments/report.toml] [--docs docs]

The configuration (paths relative to it) names the preset whose figures and values the report
shows (`figures`), the literal reading (`literal`), the result directories to compare
(`[[compare]]`: name, results = a directory with claims.json of scripts/score_claims.py and
optionally plant-claim.json of scripts/score_plant.py), how each value was chosen (`[chosen]`)
the directory of the scored +-20 % moves (`sensitivity`, scripts/run_sensitivity.py's output) and
the claims no setting was found to meet together, each with its argument and failed searches
(`[[exclusion]]`, scripts/report_exclusions.py). Nothing in the report is typed in but
the paper's sentences: every number is read from the results.
"""

import argparse
import importlib.util
import json
import math
import pathlib
import shutil
import sys
import tomllib

import report_exclusions
from jamlab_files import FileProblem, read_results, read_summary

CONTROLS = ["previous", "acc1", "acc2"]
NAMES = {"previous": "previous", "acc1": "ACC (I)", "acc2": "ACC (II)"}
FIGURES = ["fig5-circulating-time", "fig6-tracks", "fig7-operation-time", "fig8-mean-velocity", "fig9-mean-velocity"]
PAPER_SAYS = {
    "fig5-circulating-time": "Fig. 5 — circulating time of 200 laps against 1–20 robots: the three controls agree up "
                             "to about 12 robots; beyond the phase transition the previous control takes far longer; "
                             "ACC (II) a little longer than ACC (I).",
    "fig6-tracks": "Fig. 6 — tracks of 20 robots over the first 1000 s: under the previous control a congestion "
                   "forms about 200 s in, is never solved and moves backwards at about 0.2 m/s; ACC (I) solves it "
                   "about 400 s in and then keeps equal intervals; ACC (II) never forms it, with occasional "
                   "decelerations.",
    "fig7-operation-time": "Fig. 7 — plant operation time against 2–20 robots for light, medium and heavy tasks "
                           "(mean of 5 runs): the ACCs earlier than the previous control; ACC (I) shortest, except "
                           "12 robots with heavy tasks.",
    "fig8-mean-velocity": "Fig. 8 — mean velocity against 1–20 robots: equal up to 6 robots, ACC (II) lowest up to "
                          "12, the previous control dropping sharply beyond 12 (0.21 m/s at 20, against 0.89 for "
                          "ACC (I) and 0.75 for ACC (II)).",
    "fig9-mean-velocity": "Fig. 9 — plant mean velocity: ACC (I) highest for light tasks, ACC (II) close to the "
                          "previous control; ACC (I) slightly higher for medium tasks; the three almost the same for "
                          "heavy tasks.",
}
# Keys of the resolved configuration that are no property of the robots or the simulation: what a run writes,
# which control and seed it ran, where the files are.
NOT_A_VALUE = ("output.", "seed", "control", "circuit.net", "plant.net", "plant.stations_file", "circuit.robots",
               "plant.robots", "plant.probability", "jam.")
MAJORITY = "met in most seeds"


class BadConfig(Exception):
    pass


def scorer(name):
    """One of the scorers beside this script, as a module: the claims' sentences and definitions come from there."""
    spec = importlib.util.spec_from_file_location(name, pathlib.Path(__file__).resolve().parent / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def read_json(path):
    return json.loads(path.read_text()) if path.is_file() else None


def fmt(x, digits=2):
    return "–" if x is None else f"{x:.{digits}f}"


def cell(text):
    return str(text).replace("|", "\\|")


def load_config(path):
    try:
        config = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as error:
        raise BadConfig(f"{path}: {error}") from None
    base = path.parent

    def directory(value, what):
        if not isinstance(value, str):
            raise BadConfig(f"{path}: {what} must be a path")
        return (base / value).resolve()

    compare = []
    for k, entry in enumerate(config.get("compare", [])):
        if not isinstance(entry, dict) or "name" not in entry or "results" not in entry:
            raise BadConfig(f"{path}: [[compare]] {k + 1} needs name and results")
        compare.append({"name": entry["name"], "results": directory(entry["results"], "compare.results"),
                        "about": entry.get("about", "")})
    if not compare:
        raise BadConfig(f"{path}: no [[compare]] entry")
    sensitivity = directory(config["sensitivity"], "sensitivity") if "sensitivity" in config else None
    chosen = config.get("chosen", {})
    for key, how in chosen.items():
        if not (isinstance(how, list) and len(how) == 2 and how[0] in ("argued", "searched")):
            raise BadConfig(f"{path}: chosen.\"{key}\" must be [\"argued\" or \"searched\", \"why\"]")
    return {"figures": directory(config.get("figures", "../results"), "figures"),
            "literal": directory(config.get("literal", "../results/literal"), "literal"),
            "preset_name": config.get("preset_name", "the preset"), "compare": compare, "chosen": chosen,
            "sensitivity": sensitivity, "sensitivity_centre": config.get("sensitivity_centre"),
            "exclusions": report_exclusions.load(config, path, directory, BadConfig)}


# --- reading results ---------------------------------------------------------------------

def circuit_scores(results):
    """The one combination of results/claims.json (the main job's sweep), or None."""
    scores = read_json(results / "claims.json")
    if not scores:
        return None, None
    return scores, scores["combinations"][0]


def majority(entry, claim):
    return 2 * entry["claims_met"][claim] > len(entry["seeds"])


def flatten(table, prefix=""):
    for key, value in table.items():
        if isinstance(value, dict):
            yield from flatten(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value


def configuration(results):
    """The resolved configuration of the main job's ACC (I) run at 20 robots (its first seed), flattened."""
    path = results / "fig5-fig8-circuit" / "results.csv"
    if not path.is_file():
        return None
    try:
        rows = [r for r in read_results(path)[1] if r.get("control") == "acc1" and r.get("circuit.robots") == "20"]
        return dict(flatten(read_summary(path.parent / rows[0]["run"])["configuration"])) if rows else None
    except FileProblem:
        return None


def differing_values(preset, literal):
    """Every key of the preset's resolved configuration that differs from the literal reading's."""
    keys = sorted(set(preset) | set(literal))
    return [(k, literal.get(k), preset.get(k)) for k in keys
            if not k.startswith(NOT_A_VALUE) and preset.get(k) != literal.get(k)]


def build_of(results):
    """The jamlab build (GNU build-id) the main job's sweep of these results ran on, from its first run."""
    sweep = results / "fig5-fig8-circuit"
    for run in sorted((sweep / "runs").glob("*/summary.json")) if (sweep / "runs").is_dir() else []:
        try:
            return read_summary(run.parent).get("jamlab_build")
        except FileProblem:
            return None
    return None


def copy_figures(results, target):
    """Copies the figures the results hold; removes an earlier copy of one they do not, so none is stale."""
    target.mkdir(parents=True, exist_ok=True)
    copied = []
    for name in FIGURES:
        source = results / f"{name}.png"
        if source.exists():
            shutil.copy(source, target / source.name)
            copied.append(name)
        else:
            (target / source.name).unlink(missing_ok=True)
    return copied


# --- sections ----------------------------------------------------------------------------

def verdict_section(w, config, compared):
    w("## What is and is not reproduced\n")
    for entry in compared:
        circuit, plant = entry["circuit"], entry["plant"]
        if not circuit:
            w(f"- **{entry['name']}**: not scored yet (`scripts/run-main`).")
            continue
        claims = list(circuit["claims_met"])
        met = [c for c in claims if majority(circuit, c)]
        missed = [c for c in claims if c not in met]
        line = (f"- **{entry['name']}** ({len(circuit['seeds'])} seed{'s' if len(circuit['seeds']) > 1 else ''}): "
                f"reproduces {len(met)} of {len(claims)} strict circuit claims ({', '.join(met) or 'none'}); does "
                f"not reproduce {', '.join(missed) or 'none'}")
        if plant:
            plant_met = [c for c, r in plant["claims"].items() if r["met"]]
            plant_missed = [c for c, r in plant["claims"].items() if not r["met"]]
            line += (f"; plant: {len(plant_met)} of {len(plant['claims'])} ({', '.join(plant_met) or 'none'}; not "
                     f"{', '.join(plant_missed) or 'none'})")
        else:
            line += "; plant not scored"
        w(line + ".")
    w("")


def definitions_section(w, circuit_definitions, plant_definitions):
    w("## The claims, read strictly from the paper's sentences\n")
    w("Each definition and tolerance was fixed before any result was looked at and is a named constant of the "
      "scorer (`scripts/score_claims.py` for the circuit, `scripts/score_plant.py` for the plant); a circuit claim is "
      "met when most seeds meet it. A congestion is `jamlab analyze`'s cluster of at least 3 robots slower than the "
      "run's `damper.stopped_speed`, neighbours within the run's `jam.cluster_gap` (5 m: less than two minimum "
      "safety distances, so no moving robot fits between two of them), counted from its first step. The start-up "
      "ends when every robot has entered and moved. In S5, the robots forming the first congestion stop before it "
      "is there (it needs three), so before t_jam the claim forbids a robot that stopped *and moved again*.\n")
    w("| claim | the paper | met in a seed when |")
    w("|---|---|---|")
    for claim, d in circuit_definitions.items():
        w(f"| **{claim}** | {cell(d['paper'])} | {cell(d['definition'])} |")
    w("")
    w("Plant (`scripts/score_plant.py`, Figs. 7 and 9, 2–20 robots by 2, p = 0.3 / 0.6 / 0.9): an advantage of "
      "one control over another at a robot count counts when a one-sided paired t-test over the seeds (seed k "
      "against seed k: the same tasks and stop times) gives p < 0.05; a control's own curve and similar "
      "velocities are read on the means over the seeds; the paper's one named exception (12 robots, heavy tasks) "
      "is the only one allowed.\n")
    w("| claim | the paper | met when |")
    w("|---|---|---|")
    for claim, d in plant_definitions.items():
        w(f"| **{claim}** | {cell(d['paper'])} | {cell(d['definition'])} |")
    w("")


def scores_section(w, compared):
    w("## Strict scores side by side\n")
    scored = [e for e in compared if e["circuit"]]
    if not scored:
        w("Nothing scored yet (`scripts/run-main`).\n")
        return
    w("Circuit: seeds meeting each claim (**bold**: met in most seeds), from each one's main job (1–20 robots × the "
      "three controls, 200 laps).\n")
    w("| claim | " + " | ".join(e["name"] for e in scored) + " |")
    w("|---|" + "---|" * len(scored))
    for claim in scored[0]["circuit"]["claims_met"]:
        cells = []
        for e in scored:
            k, n = e["circuit"]["claims_met"][claim], len(e["circuit"]["seeds"])
            cells.append(f"**{k}/{n}**" if 2 * k > n else f"{k}/{n}")
        w(f"| {claim} | " + " | ".join(cells) + " |")
    w("| met in most seeds | " + " | ".join(f"{e['circuit']['claims_met_in_majority']} of "
                                          f"{len(e['circuit']['claims_met'])}" for e in scored) + " |")
    w("| mean velocity at 20 robots, prev / I / II [m/s] (paper 0.21 / 0.89 / 0.75) | " + " | ".join(
        " / ".join(fmt(e["circuit"]["mean_velocities"][c].get("20")) for c in CONTROLS) for e in scored) + " |")
    w("| collisions | " + " | ".join(str(e["circuit"]["collisions"]) for e in scored) + " |")
    w("| jamlab build | " + " | ".join(f"`{e['build'][:12]}`" if e["build"] else "–" for e in scored) + " |")
    w("")
    plants = [e for e in compared if e["plant"]]
    if plants:
        w(f"Plant ({', '.join(e['name'] + ': seeds ' + ', '.join(map(str, e['plant']['seeds'])) for e in plants)}):\n")
        w("| claim | " + " | ".join(e["name"] for e in plants) + " |")
        w("|---|" + "---|" * len(plants))
        for claim in plants[0]["plant"]["claims"]:
            w(f"| {claim} | " + " | ".join(("**met**: " if e["plant"]["claims"][claim]["met"] else "not met: ") +
                                         cell(e["plant"]["claims"][claim]["reason"]) for e in plants) + " |")
        w("")
    for e in scored:
        circuit = e["circuit"]
        w(f"### {e['name']}, per seed\n")
        if e["about"]:
            w(e["about"] + "\n")
        claims = list(circuit["claims_met"])
        w("| seed | " + " | ".join(claims) + " |")
        w("|---|" + "---|" * len(claims))
        for seed, result in circuit["per_seed"].items():
            w(f"| {seed} | " + " | ".join(("**yes**: " if result["claims"][c]["met"] else "no: ") +
                                        cell(result["claims"][c]["reason"]) for c in claims) + " |")
        w("")


def values_section(w, config, preset, literal, centre):
    w("## Values that differ from the literal reading\n")
    if preset is None or literal is None:
        w("Not run yet (`scripts/run-main` writes both readings' 20-robot runs).\n")
        return
    differing = differing_values(preset, literal)
    searched = [k for k, _, _ in differing if config["chosen"].get(k, ["?"])[0] == "searched"]
    w(f"{config['preset_name'].capitalize()} differs from the literal reading in **{len(differing)} values** (read "
      f"from the two readings' resolved configurations); {len(searched)} of them were chosen by searching against the "
      "claims, the others argued from the paper or from physics. Sensitivity: the claims met in most seeds that are "
      "lost when the value alone is moved by −20 % or +20 %, against the centre"
      f"{' (' + config['sensitivity_centre'] + ')' if config['sensitivity_centre'] else ''}.\n")
    w("| value | literal | preset | how chosen | why | −20 % | +20 % |")
    w("|---|---|---|---|---|---|---|")
    moved = moved_values(config)
    for key, was, now in differing:
        how, why = config["chosen"].get(key, ["not stated", ""])
        low, high = sensitivity_cells(moved, key, now, centre)
        w(f"| `{key}` | {cell(was)} | {cell(now)} | {how} | {cell(why)} | {low} | {high} |")
    w("")


def moved_values(config):
    """{key: {"combinations": {value: combination}, "moves": [move]}} from the sensitivity directory
    (scripts/run_sensitivity.py writes, per value moved, a claims.json of its sweep varying that key and a
    moves.json of the moves it ran or jamlab refused)."""
    moved = {}
    if config["sensitivity"] is None or not config["sensitivity"].is_dir():
        return moved
    for path in sorted(config["sensitivity"].glob("*/claims.json")):
        for combination in read_json(path)["combinations"]:
            for key, value in combination["axes"].items():
                moved.setdefault(key, {"combinations": {}, "moves": []})["combinations"][float(value)] = combination
    for path in sorted(config["sensitivity"].glob("*/moves.json")):
        moved.setdefault(path.parent.name, {"combinations": {}, "moves": []})["moves"] = read_json(path)
    for key, entry in moved.items():
        entry["unscored"] = unscored_runs(config["sensitivity"] / key / "sweep" / "runs", key)
    return moved


def unscored_runs(runs, key):
    """{value: (runs finished, [(run, error) of the failed ones])} of a move's sweep that ran in part and was
    never scored (stopped before its results.csv): what its finished runs say, read from their summaries."""
    finished = {}
    for directory in sorted(runs.glob("*")) if runs.is_dir() else []:
        if directory.suffix == ".partial":
            continue
        try:
            summary = read_summary(directory)
        except FileProblem:
            continue
        value = dict(flatten(summary["configuration"])).get(key)
        if not isinstance(value, (int, float)):
            continue
        count, failed = finished.get(float(value), (0, []))
        if summary["results"].get("status") != "completed":
            failed = failed + [(directory.name, summary["results"].get("error") or "no error recorded")]
        finished[float(value)] = (count + 1, failed)
    return finished


def sensitivity_cells(moved, key, centre_value, centre):
    """The −20 % and +20 % cells of one value: the claims lost against the centre, or why there is none. A move
    run at another value than exactly ±20 % (a whole number of steps) names its value and its percentage."""
    if not isinstance(centre_value, (int, float)) or isinstance(centre_value, bool) or not math.isfinite(centre_value):
        return "– (not a finite number)", "– (not a finite number)"
    cells = []
    entry = moved.get(key, {"combinations": {}, "moves": []})
    for factor in (0.8, 1.2):
        move = next((m for m in entry["moves"] if math.isclose(m["factor"], factor)), None)
        value = move["value"] if move else centre_value * factor
        shown = f"{value:g}"
        if not math.isclose(value, centre_value * factor, rel_tol=1e-6):
            shown += f" ({(value / centre_value - 1) * 100:+.0f} %)"
        if move and "refused" in move:
            cells.append(f"{shown}: refused by jamlab ({move['refused']}), not run")
            continue
        combination = next((c for v, c in entry["combinations"].items() if math.isclose(v, value, rel_tol=1e-6)),
                           None)
        unscored = next((u for v, u in entry.get("unscored", {}).items() if math.isclose(v, value, rel_tol=1e-6)),
                        None)
        if combination is None and unscored is not None:
            count, failed = unscored
            cells.append(f"{shown}: run in part and not scored ({count} runs finished, {len(failed)} failed"
                         + (f": {failed[0][1]}, in {failed[0][0]}" + (f" and {len(failed) - 1} more" if len(failed) > 1 else "")
                            if failed else "") + ")")
            continue
        if combination is None or centre is None:
            cells.append(f"{shown}: not run")
            continue
        lost = [c for c in centre["claims_met"] if majority(centre, c) and not majority(combination, c)]
        gained = [c for c in centre["claims_met"] if majority(combination, c) and not majority(centre, c)]
        cells.append(f"{shown}: loses {', '.join(lost) or 'none'}{'; gains ' + ', '.join(gained) if gained else ''}"
                     f"{' (' + str(combination['collisions']) + ' collisions)' if combination['collisions'] else ''}")
    return cells


def figures_section(w, config, preset_figures, literal_figures):
    w("## Figures: the preset beside the literal reading\n")
    for name in FIGURES:
        w(f"**Paper.** {PAPER_SAYS[name]}\n")
        w((f"**{config['preset_name'].capitalize()}.**\n\n" + f"![{name}](figures/{name}.png)\n")
          if name in preset_figures else f"**{config['preset_name'].capitalize()}.** not run yet.\n")
        w(("**Literal reading.**\n\n" + f"![{name} (literal)](figures/literal/{name}.png)\n") if name in literal_figures
          else "**Literal reading.** not run yet.\n")


def literal_section(w, literal_scores):
    w("## The literal reading\n")
    w("Every option off (experiments/*.toml): robot length 0.5 m measured bumper to bumper, t_r = 1 s, mode 2 "
      "stopping d_min short of the leader, Δt = 1 s, robots exactly evenly spaced at rest, no noise. Identical robots "
      "that start evenly spaced stay synchronous under a deterministic, simultaneous update, settling where the "
      "objective control area just fits the spacing; nothing jams, so the three controls barely differ, and ACC acts "
      "only once a robot stands." + (" Its mean velocities at 20 robots: " + ", ".join(
          f"{NAMES[c]} {fmt(literal_scores['mean_velocities'][c].get('20'))} m/s" for c in CONTROLS) +
          " (paper 0.21 / 0.89 / 0.75)." if literal_scores else "") + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    root = pathlib.Path(__file__).resolve().parent.parent
    parser.add_argument("--config", type=pathlib.Path, default=root / "experiments" / "report.toml")
    parser.add_argument("--docs", type=pathlib.Path, default=root / "docs")
    args = parser.parse_args()
    try:
        config = load_config(args.config)
    except BadConfig as error:
        print(f"make_report: {error}", file=sys.stderr)
        return 2
    compared = []
    circuit_definitions = {c: {"paper": s, "definition": d} for c, (s, d) in scorer("score_claims").CLAIMS.items()}
    plant_definitions = {c: {"paper": s, "definition": d} for c, (s, d) in scorer("score_plant").CLAIMS.items()}
    for entry in config["compare"]:
        _, circuit = circuit_scores(entry["results"])
        plant = read_json(entry["results"] / "plant-claim.json")
        compared.append({**entry, "circuit": circuit, "plant": plant, "build": build_of(entry["results"])})
    _, figures_scores = circuit_scores(config["figures"])
    _, literal_scores = circuit_scores(config["literal"])
    out = []
    w = out.append
    w("# Reproduction report\n")
    named = args.config.resolve()
    named = named.relative_to(root) if named.is_relative_to(root) else named
    w("Generated by `scripts/make-report` (`scripts/make_report.py` on the results named in "
      f"`{named}`). Every number below is read from the results; the paper's figures did not survive its "
      "text extraction, so each claim stands beside the paper's own sentence, and each of our figures beside what "
      "the paper's text says of it.\n")
    verdict_section(w, config, compared)
    definitions_section(w, circuit_definitions, plant_definitions)
    scores_section(w, compared)
    values_section(w, config, configuration(config["figures"]), configuration(config["literal"]), figures_scores)
    try:
        report_exclusions.section(w, config["exclusions"], fmt, CONTROLS, majority)
    except ValueError as error:
        print(f"make_report: {error}", file=sys.stderr)
        return 2
    preset_figures = copy_figures(config["figures"], args.docs / "figures")
    literal_figures = copy_figures(config["literal"], args.docs / "figures" / "literal")
    figures_section(w, config, preset_figures, literal_figures)
    literal_section(w, literal_scores)
    text = "\n".join(out) + "\n"
    (args.docs / "reproduction.md").write_text(text)
    print(f"wrote {args.docs / 'reproduction.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
