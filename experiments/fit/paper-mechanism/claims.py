"""The paper's seven strict circuit claims (scripts/score_claims.py, docs/reproduction.md) as an
objective of `jamlab fit`: for each seed of a candidate's main job (the three controls, 1-20 robots),
how many of S1-S7 that seed misses (0 is the paper's picture, 7 none of it). The claims are the
scorer's own, unchanged: the fit searches against them, and a value it chooses is "searched"."""

import importlib.util
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[3]


def _scorer():
    # The scorer imports its neighbour jamlab_files, found beside it only when run as a script.
    if str(ROOT / "scripts") not in sys.path:
        sys.path.insert(0, str(ROOT / "scripts"))
    spec = importlib.util.spec_from_file_location("score_claims", ROOT / "scripts" / "score_claims.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def unmet_claims(directory, seeds):
    scorer = _scorer()
    combinations = scorer.read_sweep(pathlib.Path(directory))
    if len(combinations) != 1:
        raise ValueError(f"{directory}: {len(combinations)} combinations, the objective scores one main job")
    scorer.analyze_dense_runs(scorer.default_jamlab(), combinations, 1)
    scored = scorer.score_combination(*combinations[0])
    return {int(seed): float(len(scorer.CLAIM_NAMES) - sum(result["claims"][claim]["met"]
                                                          for claim in scorer.CLAIM_NAMES))
            for seed, result in scored["per_seed"].items() if int(seed) in seeds}
