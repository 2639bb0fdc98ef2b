#!/usr/bin/python3
"""Each folder of src/ is a library whose dependencies point one way (docs/architecture.md, "Folders").

    tests/folder_dependencies.py SRC MANIFEST

MANIFEST is <build>/folder_manifest.tsv, which src/CMakeLists.txt writes: each target of src/,
its sources and the libraries it links. Prints one line per problem and exits 1 when
- a folder of src/ has no row below, a target's sources lie in more than one folder, or a
  folder's .cpp file is in no target;
- a file includes a header of a folder of its own row or a higher one (a dependency pointing
  sideways or up), or a target links such a folder's library;
- a file includes a header of a folder its folder's targets do not link (the link would then
  hold only through another library, by accident), or a target links a folder no file of its
  folder includes (a dependency the code does not have);
- a target outside src/sumo links SUMO, or a folder below sim's row reaches src/sumo through
  its links (SUMO sits behind the one adapter, and only the kernel and what runs it use it).
"""

import pathlib
import re
import sys

# The rows of docs/architecture.md: a folder may depend only on folders of lower rows.
ROWS = {
    "common": 0,
    "control": 1, "plant": 1, "network": 1, "analysis": 1, "sumo": 1,
    "config": 2,
    "laws": 3, "output": 3, "scenario": 3,
    "circuit": 4,
    "sim": 5, "sweep": 5,
    "app": 6,
    "python": 7,
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"(\w+)/', re.M)
LIBRARY = re.compile(r"^(?:\$<LINK_ONLY:)?(jamlab_\w+)>?$")
CODE = (".cpp", ".hpp", ".h")


def read_manifest(text):
    """{target: (sources, links)} from the manifest's lines."""
    targets = {}
    for line in text.splitlines():
        if line.strip():
            name, sources, links = (line.split("\t") + ["", ""])[:3]
            targets[name] = ([s for s in sources.split(",") if s], [l for l in links.split(",") if l])
    return targets


def folder_of(path):
    return pathlib.PurePosixPath(path).parts[0]


def problems(src, manifest_text):
    src = pathlib.Path(src)
    targets = read_manifest(manifest_text)
    found = []
    folders = sorted(p.name for p in src.iterdir() if p.is_dir())
    for folder in folders:
        if folder not in ROWS:
            found.append(f"src/{folder}/ has no row in tests/folder_dependencies.py (docs/architecture.md, \"Folders\")")

    target_folder = {}
    for name, (sources, _) in targets.items():
        homes = sorted({folder_of(s) for s in sources})
        if len(homes) > 1:
            found.append(f"{name} is made of files of {', '.join('src/' + h + '/' for h in homes)}: one folder, one library")
        if homes:
            target_folder[name] = homes[0]
    built = {s for sources, _ in targets.values() for s in sources}
    for path in sorted(src.rglob("*.cpp")):
        relative = path.relative_to(src).as_posix()
        if relative not in built:
            found.append(f"src/{relative} is in no target of src/CMakeLists.txt")

    links = {folder: set() for folder in folders}      # folder -> folders its targets link
    sumo_links = {folder: set() for folder in folders}  # folder -> SUMO libraries its targets link
    for name, (_, linked) in targets.items():
        home = target_folder.get(name)
        if home is None:
            continue
        for item in linked:
            library = LIBRARY.match(item)
            if library and library.group(1) in target_folder:
                dependency = target_folder[library.group(1)]
                if dependency != home:
                    links.setdefault(home, set()).add(dependency)
                    if home in ROWS and dependency in ROWS and ROWS[dependency] >= ROWS[home]:
                        found.append(f"{name} links {library.group(1)}, of a row not below src/{home}/'s")
            elif "SUMO::" in item:
                sumo_links.setdefault(home, set()).add(item)
                if home != "sumo":
                    found.append(f"{name} links {item}: only src/sumo/ may")

    for folder in folders:
        includes = set()
        for path in sorted(p for p in (src / folder).rglob("*") if p.suffix in CODE):
            for included in sorted(set(INCLUDE.findall(path.read_text()))):
                if included == folder or included not in ROWS:
                    continue
                includes.add(included)
                where = path.relative_to(src.parent).as_posix()
                if folder in ROWS and ROWS[included] >= ROWS[folder]:
                    found.append(f"{where} includes {included}/, of a row not below src/{folder}/'s")
                elif included not in links.get(folder, ()):
                    found.append(f"{where} includes {included}/, but no target of src/{folder}/ links jamlab_{included}")
        for unused in sorted(links.get(folder, set()) - includes):
            found.append(f"src/{folder}/ links jamlab_{unused}, but none of its files includes {unused}/")

    def reaches_sumo(folder, seen):
        if folder == "sumo" or sumo_links.get(folder):
            return True
        seen.add(folder)
        return any(reaches_sumo(d, seen) for d in links.get(folder, ()) if d not in seen)

    for folder in folders:
        if folder != "sumo" and ROWS.get(folder, ROWS["sim"]) < ROWS["sim"] and reaches_sumo(folder, set()):
            found.append(f"src/{folder}/ reaches SUMO through its links; folders below sim's row build without it")
    return found


def main(argv):
    if len(argv) != 3:
        print("usage: folder_dependencies.py SRC MANIFEST", file=sys.stderr)
        return 2
    found = problems(argv[1], pathlib.Path(argv[2]).read_text())
    for problem in found:
        print(f"folder_dependencies: {problem}", file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
