# One library per folder, jamlab_<folder>, its dependencies pointing one way, from the bottom
# row up (docs/architecture.md, "Folders"; tests/folder_dependencies.py fails on an include or
# a link that points up or sideways):
#
#   common ← control, plant, network, analysis, sumo ← config ← laws, output, scenario
#          ← circuit ← sim, sweep ← app ← python
#
# A library links PUBLIC the folders its headers include and PRIVATE those only its .cpp files
# include, each named directly rather than reached through another. Sources are listed, not
# globbed: a file is built because a line here names it, so a stray or half-moved file is never
# compiled in by accident, and adding one is a visible change to its folder's library.

# What every layer may use: errors and exit codes, number parsing and formatting, the CSV
# cell, the one interrupt flag, a run's limits and what a run process says when it dies
# (crash_report.hpp).
add_library(jamlab_common common/interrupt.cpp common/crash_report.cpp common/run_limits.cpp)
target_include_directories(jamlab_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_common PRIVATE fmt::fmt Threads::Threads jamlab_settings)

# The pure control library: the laws, the forward control area, the acceleration profile,
# and the robot's own behaviour applied to the law's commands. No SUMO.
add_library(jamlab_control control/control_law.cpp control/speed_law.cpp control/robot_behaviour.cpp)
target_include_directories(jamlab_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_control PUBLIC Eigen3::Eigen PRIVATE jamlab_common jamlab_settings)

# The plant's layout, route rule, tasks and assignment. No SUMO.
add_library(jamlab_plant plant/layout.cpp plant/tasks.cpp)
target_include_directories(jamlab_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_plant PRIVATE jamlab_settings)

# A SUMO network's loop (edges, internal lanes, lengths) read from the file with libxml2. No SUMO.
add_library(jamlab_network network/loop_network.cpp)
target_include_directories(jamlab_network PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_network PRIVATE LibXml2::LibXml2 fmt::fmt jamlab_settings)

# Jam metrics of any trajectory and its one reader (`jamlab analyze`). No SUMO.
add_library(jamlab_analysis analysis/jam_metrics.cpp)
target_include_directories(jamlab_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_analysis PUBLIC jamlab_common nlohmann_json::nlohmann_json PRIVATE fmt::fmt jamlab_settings)

# The one thin adapter over SUMO: session.cpp compiled once for in-process libsumo and once for
# libtraci (the live view in sumo-gui), whose header renames libsumo's namespace by macro.
# The only library that links SUMO.
add_library(jamlab_sumo_traci OBJECT sumo/session.cpp sumo/gui_process.cpp)
target_include_directories(jamlab_sumo_traci PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_sumo_traci PRIVATE SUMO::libtraci jamlab_common fmt::fmt jamlab_settings)
target_compile_definitions(jamlab_sumo_traci PRIVATE JAMLAB_SUMO_VIA_TRACI JAMLAB_SUMO_HOME="${SUMO_HOME}"
                           JAMLAB_SUMO_GUI="${SUMO_GUI_BINARY}")

add_library(jamlab_sumo sumo/session.cpp sumo/open_session.cpp $<TARGET_OBJECTS:jamlab_sumo_traci>)
target_include_directories(jamlab_sumo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_sumo PUBLIC jamlab_common PRIVATE SUMO::libsumo SUMO::libtraci fmt::fmt jamlab_settings)
target_compile_definitions(jamlab_sumo PRIVATE JAMLAB_SUMO_HOME="${SUMO_HOME}" JAMLAB_SUMO_GUI="${SUMO_GUI_BINARY}")

# Experiment files and their parameters: the parameter types of the folders below, filled from TOML.
add_library(jamlab_config
  config/read_experiment.cpp
  config/toml_value.cpp
  config/key_table.cpp
  config/fleets.cpp
  config/checks.cpp
  config/resolve.cpp
  config/placement.cpp
  config/resolved_configuration.cpp
  config/sumo_vocabulary.cpp
  config/law_choice.cpp
  config/file_digest.cpp)
target_include_directories(jamlab_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_config PUBLIC jamlab_common jamlab_control jamlab_network jamlab_plant
                      nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt tomlplusplus::tomlplusplus OpenSSL::Crypto jamlab_settings)
target_compile_definitions(jamlab_config PRIVATE JAMLAB_DATA_DIR="${PROJECT_SOURCE_DIR}")
if(JAMLAB_FUZZ)
  # Coverage for libFuzzer in the code the fuzz target drives; elsewhere in this tree the
  # sanitizer runtime answers the coverage hooks.
  target_compile_options(jamlab_config PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(jamlab_control PRIVATE -fsanitize=fuzzer-no-link)
endif()

# Control choices made into law objects: the built-in laws and the user's.
add_library(jamlab_laws laws/make_law.cpp laws/law_check.cpp laws/plugin_law.cpp)
target_include_directories(jamlab_laws PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_laws PUBLIC jamlab_config jamlab_control jamlab::law_plugin
                      PRIVATE jamlab_common fmt::fmt ${CMAKE_DL_LIBS} jamlab_settings)
# Python laws: CPython embedded through pybind11, one interpreter per process. libpython is
# linked into jamlab's programs, which start the interpreter, but not into the Python module
# (a MODULE library, src/python), which runs inside a python3 that has the runtime already: a
# second libpython in that process would be a second runtime, never initialized.
target_sources(jamlab_laws PRIVATE laws/python_law.cpp)
target_link_libraries(jamlab_laws PRIVATE pybind11::pybind11
                      INTERFACE $<$<NOT:$<STREQUAL:$<TARGET_PROPERTY:TYPE>,MODULE_LIBRARY>>:Python3::Python>)

# trajectories.csv, summary.json and the run directory; the jam metrics of a run's trajectory
# with the definition of a jam from its summary.json (`jamlab analyze`, jamlab.analyze), which
# therefore needs no SUMO.
add_library(jamlab_output output/trajectory.cpp output/run_directory.cpp output/summary.cpp output/file_analysis.cpp)
target_include_directories(jamlab_output PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_output PUBLIC jamlab_analysis jamlab_config fmt::fmt nlohmann_json::nlohmann_json
                      PRIVATE jamlab_common jamlab_settings)
target_compile_definitions(jamlab_output PRIVATE JAMLAB_VERSION="${PROJECT_VERSION}")

# SUMO's input files both scenarios share (the robots' vType, the .sumocfg), as text.
add_library(jamlab_scenario scenario/sumo_files.cpp)
target_include_directories(jamlab_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_scenario PUBLIC jamlab_config PRIVATE fmt::fmt jamlab_settings)

# The circuit's ring geometry, loop tracker, placement and SUMO files.
add_library(jamlab_circuit circuit/ring.cpp circuit/loop_tracker.cpp circuit/scenario_files.cpp)
target_include_directories(jamlab_circuit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_circuit PUBLIC jamlab_config Eigen3::Eigen
                      PRIVATE jamlab_common jamlab_control jamlab_scenario fmt::fmt jamlab_settings)

# The stepping kernel, its drivers and its two scenarios, on top of the adapter.
add_library(jamlab_sim
  sim/law_groups.cpp
  sim/drivers.cpp
  sim/run.cpp
  sim/circuit_scenario.cpp
  sim/plant_scenario.cpp
  sim/scenarios.cpp)
target_include_directories(jamlab_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_sim PUBLIC jamlab_circuit jamlab_config jamlab_control jamlab_output jamlab_plant jamlab_sumo
                                        Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE jamlab_common jamlab_laws jamlab_scenario fmt::fmt jamlab_settings)

# `jamlab sweep`: the cross product as worker processes, resumable; on Slurm as a job array.
add_library(jamlab_sweep
  sweep/sweep.cpp
  sweep/results_csv.cpp
  sweep/run_reuse.cpp
  sweep/run_names.cpp
  sweep/sweep_lock.cpp
  sweep/slurm.cpp
  sweep/slurm_batch.cpp
  sweep/slurm_files.cpp
  sweep/slurm_queue.cpp
  sweep/slurm_tally.cpp
  sweep/slurm_wait.cpp
  sweep/external_program.cpp)
target_include_directories(jamlab_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_sweep PUBLIC jamlab_config nlohmann_json::nlohmann_json
                      PRIVATE jamlab_common jamlab_laws jamlab_output jamlab_sumo fmt::fmt tomlplusplus::tomlplusplus
                              jamlab_settings)

# The commands the program and the Python module share: one run (any scenario, through
# sim::Run) into its run directory and how it ends; `jamlab run` (its result line and
# progress); `jamlab sweep` on this machine; `jamlab analyze`'s output. The program itself is
# main.cpp over them, with `jamlab fit` and its sweep server.
add_library(jamlab_app
  app/run_experiment.cpp
  app/run_command.cpp
  app/terminal_progress.cpp
  app/sweep_command.cpp
  app/analyze_command.cpp)
target_include_directories(jamlab_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_app PUBLIC jamlab_analysis jamlab_common jamlab_config jamlab_output jamlab_sim jamlab_sumo
                                        jamlab_sweep fmt::fmt nlohmann_json::nlohmann_json
                      PRIVATE jamlab_scenario jamlab_settings)

add_executable(jamlab app/main.cpp app/fit_command.cpp app/sweep_server.cpp)
target_link_libraries(jamlab PRIVATE jamlab_app jamlab_common jamlab_output jamlab_sumo jamlab_sweep CLI11::CLI11 fmt::fmt
                                     jamlab_settings)
# `jamlab fit` execs its Python driver (python/, Optuna) with Debian's Python, found beside the
# binary at ../share/jamlab/python: a link to the checkout's python/ in the build tree, a copy
# after `cmake --install`.
target_compile_definitions(jamlab PRIVATE JAMLAB_PYTHON="${Python3_EXECUTABLE}")
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/jamlab)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/python ${PROJECT_BINARY_DIR}/share/jamlab/python SYMBOLIC)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/ DESTINATION ${CMAKE_INSTALL_DATADIR}/jamlab/python
        PATTERN __pycache__ EXCLUDE)

# The Python module `jamlab` (docs/python.md). It is an extension loaded into Debian's python3,
# which carries no sanitizer runtime: a module built with JAMLAB_SANITIZE cannot load there
# (undefined __ubsan_*/__asan_* symbols), so the sanitized tree builds neither it nor its tests;
# scripts/run-tests runs them in the ordinary build.
if(NOT JAMLAB_SANITIZE)
  add_subdirectory(python)
endif()

# `cmake --install`: the program (its data, net/ and the rest, stay in this checkout).
install(TARGETS jamlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# What each target of src/ is made of and links, one line per target (name, sources, direct
# link libraries, tab-separated), for tests/folder_dependencies.py.
set(folder_manifest "")
get_property(python_directory DIRECTORY PROPERTY SUBDIRECTORIES)
foreach(directory ${CMAKE_CURRENT_SOURCE_DIR} ${python_directory})
  get_property(targets DIRECTORY ${directory} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    get_target_property(sources ${target} SOURCES)
    get_target_property(source_directory ${target} SOURCE_DIR)
    set(paths "")
    foreach(source IN LISTS sources)
      if(NOT source MATCHES "^\\$<")  # $<TARGET_OBJECTS:...>: another target's sources
        cmake_path(ABSOLUTE_PATH source BASE_DIRECTORY ${source_directory} OUTPUT_VARIABLE path)
        cmake_path(RELATIVE_PATH path BASE_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
        list(APPEND paths ${path})
      endif()
    endforeach()
    set(links "")
    foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(value ${target} ${property})
      if(value)
        list(APPEND links ${value})
      endif()
    endforeach()
    string(JOIN "," paths ${paths})
    string(JOIN "," links ${links})
    string(APPEND folder_manifest "${target}\t${paths}\t${links}\n")
  endforeach()
endforeach()
file(WRITE ${PROJECT_BINARY_DIR}/folder_manifest.tsv "${folder_manifest}")
