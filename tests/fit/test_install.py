"""`jamlab fit` after `cmake --install`: its driver and jamlab_fit find jamlab's one Python reader of
its files, python/jamlab_files.py, installed once beside them (share/jamlab/python), not a copy of
their own."""

import os
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def test_the_installed_fit_imports_the_installed_reader_of_jamlabs_files(tmp_path):
    build = os.environ.get("JAMLAB_BUILD_DIR")
    assert build, "JAMLAB_BUILD_DIR is not set (CTest sets it to the build under test)"
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)], check=True, capture_output=True)
    shipped = prefix / "share" / "jamlab" / "python"
    with open(shipped / "jamlab_files.py", "rb") as installed, open(os.path.join(ROOT, "python", "jamlab_files.py"),
                                                                   "rb") as source:
        assert installed.read() == source.read()
    assert not (shipped / "jamlab_fit" / "jamlab_files.py").exists()
    # The driver imports jamlab_fit, and it jamlab_files, before it reads the study: the study's own
    # one-line refusal, exit 2, shows both were found (a missing module is a traceback).
    done = subprocess.run([str(prefix / "bin" / "jamlab"), "fit", str(tmp_path / "missing.toml")],
                          capture_output=True, text=True)
    assert (done.returncode, done.stderr) == (2, f"jamlab: error: {tmp_path / 'missing.toml'}: no such study file\n")
    where = subprocess.run([sys.executable, "-c", "import jamlab_fit.objective as o; print(o.jamlab_files.__file__)"],
                           cwd=shipped, capture_output=True, text=True, check=True)
    assert where.stdout.strip() == str(shipped / "jamlab_files.py")
