# What every layer may use: what a run process says when it dies (common/crash_report.hpp).
add_library(jamlab_common common/crash_report.cpp common/run_limits.cpp)
target_include_directories(jamlab_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_common PRIVATE fmt::fmt Threads::Threads jamlab_settings)

# The pure control library: the laws, the forward control area, the acceleration profile,
# and the robot's own behaviour applied to the law's commands.
add_library(jamlab_control control/control_law.cpp control/speed_law.cpp control/robot_behaviour.cpp)
target_include_directories(jamlab_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_control PUBLIC Eigen3::Eigen PRIVATE jamlab_settings)

# The plant's layout, route rule, tasks and assignment, free of SUMO.
add_library(jamlab_plant plant/layout.cpp plant/tasks.cpp)
target_include_directories(jamlab_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_plant PRIVATE jamlab_settings)

# A SUMO network's loop (edges, internal lanes, lengths) from the file, free of SUMO.
add_library(jamlab_network network/loop_network.cpp)
target_include_directories(jamlab_network PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_network PRIVATE LibXml2::LibXml2 fmt::fmt jamlab_settings)

# Experiment files and their parameters.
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
target_link_libraries(jamlab_config PUBLIC jamlab_control jamlab_plant jamlab_network nlohmann_json::nlohmann_json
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
target_link_libraries(jamlab_laws PUBLIC jamlab_control jamlab_config jamlab::law_plugin
                      PRIVATE fmt::fmt ${CMAKE_DL_LIBS} jamlab_common jamlab_settings)
# Python laws: CPython embedded through pybind11, one interpreter per process. libpython is
# linked into jamlab's programs, which start the interpreter, but not into the Python module
# (a MODULE library, src/python), which runs inside a python3 that has the runtime already: a
# second libpython in that process would be a second runtime, never initialized.
target_sources(jamlab_laws PRIVATE laws/python_law.cpp)
target_link_libraries(jamlab_laws PRIVATE pybind11::pybind11
                      INTERFACE $<$<NOT:$<STREQUAL:$<TARGET_PROPERTY:TYPE>,MODULE_LIBRARY>>:Python3::Python>)

# The thin adapter over SUMO: session.cpp compiled once for in-process libsumo and once for
# libtraci (the live view in sumo-gui), whose header renames libsumo's namespace by macro.
add_library(jamlab_sumo_traci OBJECT sumo/session.cpp sumo/gui_process.cpp)
target_include_directories(jamlab_sumo_traci PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_sumo_traci PRIVATE SUMO::libtraci fmt::fmt jamlab_settings)
target_compile_definitions(jamlab_sumo_traci PRIVATE JAMLAB_SUMO_VIA_TRACI JAMLAB_SUMO_HOME="${SUMO_HOME}"
                           JAMLAB_SUMO_GUI="${SUMO_GUI_BINARY}")

add_library(jamlab_sumo sumo/session.cpp sumo/open_session.cpp $<TARGET_OBJECTS:jamlab_sumo_traci>)
target_include_directories(jamlab_sumo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_sumo PRIVATE SUMO::libsumo SUMO::libtraci fmt::fmt jamlab_settings)
target_compile_definitions(jamlab_sumo PRIVATE JAMLAB_SUMO_HOME="${SUMO_HOME}" JAMLAB_SUMO_GUI="${SUMO_GUI_BINARY}")

# Outputs, the stepping kernel and its two scenarios on top of the adapter.
add_library(jamlab_core
  circuit/ring.cpp
  circuit/loop_tracker.cpp
  circuit/scenario_files.cpp
  sim/law_groups.cpp
  sim/drivers.cpp
  sim/run.cpp
  sim/circuit_scenario.cpp
  sim/plant_scenario.cpp
  sim/scenarios.cpp
  scenario/sumo_files.cpp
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
  sweep/external_program.cpp
  common/interrupt.cpp
  analysis/jam_metrics.cpp
  output/trajectory.cpp
  output/run_directory.cpp
  output/summary.cpp)
target_include_directories(jamlab_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_core PUBLIC jamlab_common jamlab_control jamlab_config jamlab_laws jamlab_sumo fmt::fmt nlohmann_json::nlohmann_json
                      PRIVATE tomlplusplus::tomlplusplus jamlab_settings)
target_compile_definitions(jamlab_core PRIVATE JAMLAB_VERSION="${PROJECT_VERSION}")

# A run into its run directory, and how it ends (completed, failed, interrupted); `jamlab run`
# and `jamlab sweep` on this machine; the jam metrics of a trajectory file (`jamlab analyze`):
# the program's commands the Python module runs as well.
add_library(jamlab_runner app/run_experiment.cpp app/run_command.cpp app/terminal_progress.cpp app/sweep_command.cpp
            app/analyze_command.cpp)
target_include_directories(jamlab_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_runner PUBLIC jamlab_core PRIVATE fmt::fmt jamlab_settings)

add_executable(jamlab app/main.cpp app/fit_command.cpp)
target_link_libraries(jamlab PRIVATE jamlab_runner CLI11::CLI11 fmt::fmt jamlab_settings)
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
