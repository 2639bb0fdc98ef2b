#pragma once
// `jamlab sweep-server`: one long-lived sweep process for `jamlab fit` (docs/fit.md), so that
// jamlab's start-up (the dynamic loader mapping libsumo and its libraries: 0.2-0.3 s of wall
// time) is paid once a fit instead of once a batch of candidates. Each request is a `jamlab
// sweep` command line, run in a process forked from the server without exec, as a sweep
// forks its runs: the request runs exactly what `jamlab sweep ARGUMENTS` runs, from a fresh
// copy of the server, with its output on its log and its exit status as the answer.
//
// Protocol, one JSON object a line:
//   stdin:  {"arguments": ["a.toml", "b.toml", "-j", "2"], "log": "/abs/batch.log"}
//   stdout: {"status": 0}       the exit status `jamlab sweep a.toml b.toml -j 2` would have had
// Requests run one at a time, in order. End of input ends the server (exit 0). SIGINT or
// SIGTERM go on to the request under way, whose sweep stops its runs; the server answers
// it and exits 128 + the signal's number. The server and its request die with the process
// that started it (PR_SET_PDEATHSIG), as a sweep's runs die with the sweep.

#include <functional>
#include <string>
#include <vector>

namespace jamlab::app {

// Runs a whole jamlab command line (argv[0] "jamlab"), returning its exit status.
using CommandLine = std::function<int(const std::vector<std::string>& arguments)>;

// Serves requests on stdin until its end; throws InputError for a line that is no request.
int serveSweeps(const CommandLine& run_command_line);

}  // namespace jamlab::app
