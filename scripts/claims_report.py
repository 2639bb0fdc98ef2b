"""scripts/score_claims.py's outputs: the ranking as a text table and a Markdown report section (the claims'
definitions beside the paper's sentences, each seed's outcomes), written whole or not at all."""

from claims_definitions import CLAIM_NAMES, CLAIMS, CONTROLS, DENSE_ROBOTS


def fmt(value, digits=3):
    return "-" if value is None else f"{value:.{digits}f}"


def ranking_rows(scored):
    rows = []
    for r in scored:
        n = len(r["seeds"])
        dense = " / ".join(fmt(r["mean_velocities"][c].get(str(DENSE_ROBOTS)), 2) for c in CONTROLS)
        rows.append([str(r["rank"]), r["combination"]] + [f"{r['claims_met'][c]}/{n}" for c in CLAIM_NAMES] +
                    [str(r["claims_met_in_majority"]), f"{r['score']:.2f}", dense,
                     f"{r['collisions']} COLLISION" if r["collisions"] else "0", str(r["not_completed"])])
    return rows


RANKING_HEADER = (["rank", "combination"] + list(CLAIM_NAMES) +
                  ["majority", "score", f"v{DENSE_ROBOTS} prev / I / II [m/s]", "collisions", "not completed"])


def text_table(scored):
    rows = [RANKING_HEADER] + ranking_rows(scored)
    widths = [max(len(row[k]) for row in rows) for k in range(len(RANKING_HEADER))]
    return "\n".join("  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows) + "\n"


def definitions_markdown():
    """The claims, each beside the sentence of the paper it scores."""
    lines = ["| claim | the paper | met in a seed when |", "|---|---|---|"]
    lines += [f"| **{c}** | {sentence} | {definition} |" for c, (sentence, definition) in CLAIMS.items()]
    return "\n".join(lines) + "\n"


def markdown(scored):
    lines = ["## Strict claim scores", "",
             "Per combination, how many seeds meet each claim; majority = claims met in more than half the seeds; "
             "score = sum over claims of the fraction of seeds; a combination with a collision is ranked last.", "",
             "| " + " | ".join(RANKING_HEADER) + " |", "|" + "---|" * len(RANKING_HEADER)]
    lines += ["| " + " | ".join(row) + " |" for row in ranking_rows(scored)]
    lines += ["", definitions_markdown()]
    for r in scored:
        lines += [f"### {r['rank']}. {r['combination']}", "", "| seed | " + " | ".join(CLAIM_NAMES) + " |",
                  "|---|" + "---|" * len(CLAIM_NAMES)]
        for seed, result in r["per_seed"].items():
            cells = [("**yes**: " if result["claims"][c]["met"] else "no: ") + result["claims"][c]["reason"]
                     for c in CLAIM_NAMES]
            lines.append(f"| {seed} | " + " | ".join(cells) + " |")
        lines.append("")
        for seed, result in r["per_seed"].items():
            for run in result["quantities"]["not_completed"]:
                lines.append(f"- seed {seed}: {run['control']} with {run['robots']} robots {run['status']}"
                             f"{': ' + run['error'] if run['error'] else ''}")
        if r["not_completed"]:
            lines.append("")
    return "\n".join(lines)


def write_whole(path, text):
    """Written beside and renamed into place, so no half-written output is left."""
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(path.name + ".partial")
    partial.write_text(text)
    partial.replace(path)
