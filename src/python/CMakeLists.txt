# The Python module `jamlab` (docs/python.md): the package's Python sources and its extension
# `_jamlab` over the same libraries the jamlab program runs, side by side in
# <build>/python/jamlab, so that `PYTHONPATH=<build>/python python3 -c "import jamlab"` works
# from a fresh build. The extension links no libpython (src/CMakeLists.txt, jamlab_laws):
# python3 has the runtime already.
set(JAMLAB_PYTHON_PACKAGE ${PROJECT_BINARY_DIR}/python/jamlab)
pybind11_add_module(jamlab_python MODULE NO_EXTRAS jamlab_module.cpp)
set_target_properties(jamlab_python PROPERTIES OUTPUT_NAME _jamlab LIBRARY_OUTPUT_DIRECTORY ${JAMLAB_PYTHON_PACKAGE})
target_link_libraries(jamlab_python PRIVATE jamlab_app jamlab_common jamlab_config jamlab_output jamlab_sim jamlab_sumo
                                            jamlab_sweep fmt::fmt jamlab_settings)
target_compile_definitions(jamlab_python PRIVATE JAMLAB_DATA_DIR="${PROJECT_SOURCE_DIR}")

# The package's Python files, copied beside the extension (CMake copies them again when they change).
set(JAMLAB_PYTHON_SOURCES __init__.py results.py session.py gap_guard.py ring_env.py sweep.py)
foreach(source ${JAMLAB_PYTHON_SOURCES})
  configure_file(jamlab/${source} ${JAMLAB_PYTHON_PACKAGE}/${source} COPYONLY)
endforeach()
# jamlab's one Python reader of its files (python/jamlab_files.py, which jamlab fit and the
# scripts import too) is the package's as well: a link to it, not a copy that could drift.
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/python/jamlab_files.py ${JAMLAB_PYTHON_PACKAGE}/jamlab_files.py SYMBOLIC)
