"""The report's "Claims that pull against each other" (scripts/make_report.py): for each group of
claims no setting was found to meet together, the argument why and the searches that failed,
each search's strict scores read from its claims.json (scripts/score_claims.py), never typed in.

In the report configuration:

    [[exclusion]]
    title = "ACC (II) the slowest against a jam-free ACC (II)"
    claims = ["S2", "S4", "S7"]
    argument = "Why these claims pull against each other, in plain words."
    [[exclusion.search]]
    name = "eq. (2) in mode 2 as well"
    results = "../results/searches/moving-modes"   # a directory with claims.json
    select = "damper.moving_modes=modes_two_and_three"  # optional: the combination with this axis value
    how = "build/src/jamlab sweep experiments/mechanism/searches/moving-modes.toml"  # optional: how to rerun it
"""

import json


def load(config, path, directory, bad):
    """The [[exclusion]] tables of a parsed report configuration, checked; `directory` resolves a path, `bad`
    builds the error to raise."""
    exclusions = []
    for k, entry in enumerate(config.get("exclusion", [])):
        where = f"{path}: [[exclusion]] {k + 1}"
        if not isinstance(entry, dict) or not all(key in entry for key in ("title", "claims", "argument")):
            raise bad(f"{where} needs title, claims and argument")
        if not (isinstance(entry["claims"], list) and entry["claims"] and all(isinstance(c, str) for c in entry["claims"])):
            raise bad(f"{where}: claims must list claim names")
        searches = []
        for j, search in enumerate(entry.get("search", [])):
            if not isinstance(search, dict) or "name" not in search or "results" not in search:
                raise bad(f"{where}: search {j + 1} needs name and results")
            searches.append({"name": search["name"], "results": directory(search["results"], "exclusion.search.results"),
                             "select": search.get("select"), "how": search.get("how")})
        if not searches:
            raise bad(f"{where}: no search (an exclusion is an argument plus the search that failed)")
        exclusions.append({"title": entry["title"], "claims": entry["claims"], "argument": entry["argument"],
                           "searches": searches})
    return exclusions


def scored_combination(search):
    """The search's scored combination (the one its `select` names, else its only one), or None when not scored."""
    path = search["results"] / "claims.json"
    if not path.is_file():
        return None
    combinations = json.loads(path.read_text())["combinations"]
    if search["select"]:
        key, _, value = search["select"].partition("=")
        combinations = [c for c in combinations if str(c.get("axes", {}).get(key)) == value]
    if len(combinations) != 1:
        raise ValueError(f"{path}: {len(combinations)} combinations match "
                         f"{search['select'] or 'no select'}; name one with select = \"key=value\"")
    return combinations[0]


def section(w, exclusions, fmt, controls, majority):
    """`fmt` formats a velocity, `controls` orders them, `majority(combination, claim)` says whether most seeds
    meet the claim: make_report.py's own, so both sections read scores alike."""
    if not exclusions:
        return
    w("## Claims that pull against each other\n")
    w("Where no setting was found that meets some claims together, and keeps them with each of its values moved "
      "by -20 % and +20 %: the argument why, and the searches that failed, each scored by the same scorer from "
      "its own results (the main job with the change named; seeds meeting each claim, **bold**: most seeds). An "
      "argument plus a failed search is not a proof that no setting exists; it says where we looked.\n")
    for exclusion in exclusions:
        claims = exclusion["claims"]
        w(f"### {exclusion['title']}\n")
        w(exclusion["argument"] + "\n")
        w("| search | claims met in most seeds | " + " | ".join(claims) + " | at 20 robots, prev / I / II [m/s] |")
        w("|---|---|" + "---|" * len(claims) + "---|")
        for search in exclusion["searches"]:
            combination = scored_combination(search)
            if combination is None:
                how = f" (`{search['how']}`)" if search["how"] else ""
                w(f"| {search['name']} | not scored yet{how} |" + " |" * (len(claims) + 1))
                continue
            seeds = len(combination["seeds"])
            met = combination["claims_met"]
            most = [c for c in met if majority(combination, c)]
            cells = [f"**{met[c]}/{seeds}**" if majority(combination, c) else f"{met[c]}/{seeds}" for c in claims]
            velocities = " / ".join(fmt(combination["mean_velocities"][c].get("20")) for c in controls)
            w(f"| {search['name']} | {len(most)} of {len(met)} ({', '.join(most) or 'none'}) | "
              + " | ".join(cells) + f" | {velocities} |")
        w("")
