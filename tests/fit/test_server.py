"""`jamlab sweep-server`, the fit's one sweep process (src/app/sweep_server.hpp): each request runs
what `jamlab sweep ARGUMENTS` runs, with the same output, log and exit status; bad input in one
request is that request's exit status 2 and the server goes on; a line that is no request ends it
with one line and exit 2; SIGINT stops the request under way as it stops a sweep."""

import json
import os
import subprocess

import jamlab_files
from conftest import RING
from test_cli import _wait_for


def write_sweep(directory, name, body):
    path = os.path.join(directory, f"{name}.toml")
    with open(path, "w") as f:
        f.write(f"experiment = {json.dumps(RING)}\nout = {json.dumps(name)}\n{body}")
    return path


SEEDS = '[[vary]]\nkey = "seed"\nvalues = [1, 2]\n'


def start_server(jamlab):
    return subprocess.Popen([jamlab, "sweep-server"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def request(server, arguments, log):
    server.stdin.write(json.dumps({"arguments": arguments, "log": log}) + "\n")
    server.stdin.flush()
    return json.loads(server.stdout.readline())


def results(path):
    """results.csv's rows without wall_time, which no two sweeps share."""
    _, rows = jamlab_files.read_results(path)
    return [{k: v for k, v in row.items() if k != "wall_time"} for row in rows]


def test_each_request_runs_what_jamlab_sweep_runs_and_bad_input_fails_only_its_request(jamlab, tmp_path):
    served, direct = tmp_path / "served", tmp_path / "direct"
    for d in (served, direct):
        d.mkdir()
        write_sweep(d, "good", SEEDS)
        write_sweep(d, "bad", '[set]\nrobot.no_such_key = 1\n')
    reference = subprocess.run([jamlab, "sweep", str(direct / "good.toml"), "-j", "2"], capture_output=True, text=True)
    assert reference.returncode == 0, reference.stderr
    refused = subprocess.run([jamlab, "sweep", str(direct / "bad.toml")], capture_output=True, text=True)
    assert refused.returncode == 2

    server = start_server(jamlab)
    assert request(server, [str(served / "bad.toml")], str(served / "bad.log")) == {"status": 2}
    assert request(server, [str(served / "good.toml"), "-j", "2"], str(served / "good.log")) == {"status": 0}
    # Run again: every run reused, as a second `jamlab sweep` reuses them.
    assert request(server, [str(served / "good.toml"), "-j", "2"], str(served / "again.log")) == {"status": 0}
    server.stdin.close()
    assert server.wait() == 0
    assert server.stdout.read() == "" and server.stderr.read() == ""

    assert results(served / "good" / "results.csv") == results(direct / "good" / "results.csv")
    assert [r["status"] for r in results(served / "good" / "results.csv")] == ["completed", "completed"]
    assert (served / "bad.log").read_text() == refused.stderr.replace(str(direct), str(served))
    assert not (served / "bad").exists()
    assert "2 skipped as finished" in (served / "again.log").read_text()


def test_a_line_that_is_no_request_is_one_line_and_exit_2(jamlab, tmp_path):
    server = start_server(jamlab)
    _, stderr = server.communicate('{"arguments": "good.toml"}\n')
    assert server.returncode == 2
    assert stderr == ('jamlab: error: sweep-server: request 1 is not {"arguments": [strings], "log": "file"} '
                      "on one line\n")


def test_sigint_stops_the_request_under_way_as_it_stops_a_sweep(jamlab, tmp_path):
    sweep = write_sweep(str(tmp_path), "long", '[set]\nduration = 1000000.0\n' + SEEDS)
    server = start_server(jamlab)
    server.stdin.write(json.dumps({"arguments": [sweep, "-j", "2"], "log": str(tmp_path / "long.log")}) + "\n")
    server.stdin.flush()
    _wait_for(str(tmp_path / "long" / "logs" / "seed=1.log"))
    server.send_signal(2)
    assert json.loads(server.stdout.readline()) == {"status": 130}
    assert server.wait() == 130
    assert "interrupted; run it again to finish the remaining runs" in (tmp_path / "long.log").read_text()
    runs = tmp_path / "long" / "runs"
    assert not runs.exists() or not [p for p in os.listdir(runs) if p.endswith(".partial")]
    assert not (tmp_path / "long" / "results.csv").exists()
