#!/usr/bin/python3
"""tests/folder_dependencies.py on small hand-made trees: a tree whose folders point one way
passes, and each way of pointing wrong is named.

    tests/test_folder_dependencies.py
"""

import importlib.util
import pathlib
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parent.parent
spec = importlib.util.spec_from_file_location("folder_dependencies", ROOT / "tests" / "folder_dependencies.py")
folder_dependencies = importlib.util.module_from_spec(spec)
spec.loader.exec_module(folder_dependencies)

# common at the bottom, analysis and sumo above it, config above analysis, sim above all.
FILES = {
    "common/errors.hpp": "#pragma once\n",
    "common/interrupt.cpp": '#include "common/errors.hpp"\n',
    "analysis/jam_metrics.cpp": '#include "common/errors.hpp"\n',
    "sumo/session.cpp": '#include "common/errors.hpp"\n#include <libsumo/libsumo.h>\n',
    "config/experiment.hpp": '#pragma once\n#include "analysis/jam_parameters.hpp"\n',
    "config/read_experiment.cpp": '#include "config/experiment.hpp"\n#include "jamlab/law_plugin.h"\n',
    "sim/run.cpp": '#include "config/experiment.hpp"\n#include "sumo/session.hpp"\n',
}
TARGETS = {
    "jamlab_common": (["common/interrupt.cpp"], ["jamlab_settings"]),
    "jamlab_analysis": (["analysis/jam_metrics.cpp"], ["$<LINK_ONLY:jamlab_common>"]),
    "jamlab_sumo": (["sumo/session.cpp"], ["jamlab_common", "$<LINK_ONLY:SUMO::libsumo>"]),
    "jamlab_config": (["config/read_experiment.cpp"], ["jamlab_analysis", "jamlab::law_plugin"]),
    "jamlab_sim": (["sim/run.cpp"], ["jamlab_config", "$<LINK_ONLY:jamlab_sumo>"]),
}


def manifest(targets):
    return "".join(f"{name}\t{','.join(sources)}\t{','.join(links)}\n" for name, (sources, links) in targets.items())


class FolderDependencies(unittest.TestCase):
    def check(self, files=None, targets=None):
        with tempfile.TemporaryDirectory() as scratch:
            src = pathlib.Path(scratch) / "src"
            for name, text in {**FILES, **(files or {})}.items():
                (src / name).parent.mkdir(parents=True, exist_ok=True)
                (src / name).write_text(text)
            return folder_dependencies.problems(src, manifest({**TARGETS, **(targets or {})}))

    def test_one_way_tree_passes(self):
        self.assertEqual(self.check(), [])

    def test_include_pointing_up(self):
        found = self.check(files={"config/resolve.cpp": '#include "sim/run.hpp"\n'},
                           targets={"jamlab_config": (["config/read_experiment.cpp", "config/resolve.cpp"],
                                                      ["jamlab_analysis"])})
        self.assertEqual(found, ["src/config/resolve.cpp includes sim/, of a row not below src/config/'s"])

    def test_include_sideways(self):
        found = self.check(files={"analysis/jam_metrics.hpp": '#include "sumo/session.hpp"\n'})
        self.assertEqual(found, ["src/analysis/jam_metrics.hpp includes sumo/, of a row not below src/analysis/'s"])

    def test_include_of_a_folder_not_linked(self):
        found = self.check(files={"sim/drivers.hpp": '#include "analysis/jam_metrics.hpp"\n'})
        self.assertEqual(found, ["src/sim/drivers.hpp includes analysis/, but no target of src/sim/ links jamlab_analysis"])

    def test_link_the_code_does_not_use(self):
        found = self.check(targets={"jamlab_sim": (["sim/run.cpp"], ["jamlab_config", "jamlab_sumo", "jamlab_analysis"])})
        self.assertEqual(found, ["src/sim/ links jamlab_analysis, but none of its files includes analysis/"])

    def test_link_pointing_up(self):
        found = self.check(targets={"jamlab_analysis": (["analysis/jam_metrics.cpp"], ["jamlab_common", "jamlab_config"])})
        self.assertEqual(found, ["jamlab_analysis links jamlab_config, of a row not below src/analysis/'s",
                                 "src/analysis/ links jamlab_config, but none of its files includes config/"])

    def test_sumo_linked_outside_the_adapter(self):
        found = self.check(targets={"jamlab_analysis": (["analysis/jam_metrics.cpp"], ["jamlab_common", "SUMO::libsumo"])})
        self.assertEqual(found, ["jamlab_analysis links SUMO::libsumo: only src/sumo/ may",
                                 "src/analysis/ reaches SUMO through its links; folders below sim's row build without it",
                                 "src/config/ reaches SUMO through its links; folders below sim's row build without it"])

    def test_sumo_reached_below_sim(self):
        # Rows alone allow config (row 2) on sumo (row 1); the adapter is for the kernel and up.
        found = self.check(files={"config/resolve.cpp": '#include "sumo/session.hpp"\n'},
                           targets={"jamlab_config": (["config/read_experiment.cpp", "config/resolve.cpp"],
                                                      ["jamlab_analysis", "jamlab_sumo"])})
        self.assertEqual(found, ["src/config/ reaches SUMO through its links; folders below sim's row build without it"])

    def test_file_in_no_target(self):
        found = self.check(files={"analysis/stray.cpp": ""})
        self.assertEqual(found, ["src/analysis/stray.cpp is in no target of src/CMakeLists.txt"])

    def test_target_across_folders(self):
        found = self.check(targets={"jamlab_analysis": (["analysis/jam_metrics.cpp", "common/interrupt.cpp"],
                                                        ["jamlab_common"])})
        self.assertEqual(found, ["jamlab_analysis is made of files of src/analysis/, src/common/: one folder, one library"])

    def test_folder_without_row(self):
        found = self.check(files={"extras/thing.hpp": "#pragma once\n"})
        self.assertEqual(found, ['src/extras/ has no row in tests/folder_dependencies.py (docs/architecture.md, "Folders")'])


if __name__ == "__main__":
    unittest.main()
