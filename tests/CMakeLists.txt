find_package(GTest REQUIRED)
include(GoogleTest)

# The tests mirror src/: tests/unit/<module> need no SUMO (label unit), tests/sumo/<module>
# run the real SUMO (label sumo), both with the shared helpers of tests/support. Every
# test_*.cpp in those folders is built, so a new test file needs no line here.
file(GLOB unit_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*/test_*.cpp)
file(GLOB sumo_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sumo/*/test_*.cpp)

add_executable(jamlab_unit_tests ${unit_test_sources})
target_include_directories(jamlab_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_unit_tests PRIVATE jamlab_app jamlab_laws jamlab_sweep GTest::gtest_main jamlab_settings)
target_compile_definitions(jamlab_unit_tests PRIVATE JAMLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# User laws through the C ABI: the example laws and a law in plain C (tests/laws/test_law.c),
# also built for another ABI version and without one of its functions, for the loader's refusals.
enable_language(C)
jamlab_add_law(test_law laws/test_law.c)
jamlab_add_law(test_law_other_abi laws/test_law.c)
target_compile_definitions(test_law_other_abi PRIVATE TEST_LAW_ABI_VERSION=99u)
jamlab_add_law(test_law_without_destroy laws/test_law.c)
target_compile_definitions(test_law_without_destroy PRIVATE TEST_LAW_WITHOUT_DESTROY)
# Warnings, but not jamlab_settings: its sanitizer flags would have the C compiler (gcc in the
# clang-sanitized tree) link a second ASan runtime into the law.
foreach(law test_law test_law_other_abi test_law_without_destroy)
  target_compile_options(${law} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
endforeach()
target_compile_definitions(jamlab_unit_tests PRIVATE
  JAMLAB_FOLLOWER_STOPPER="$<TARGET_FILE:follower_stopper>"
  JAMLAB_PI_SATURATION="$<TARGET_FILE:pi_saturation>"
  JAMLAB_TEST_LAW="$<TARGET_FILE:test_law>"
  JAMLAB_TEST_LAW_OTHER_ABI="$<TARGET_FILE:test_law_other_abi>"
  JAMLAB_TEST_LAW_WITHOUT_DESTROY="$<TARGET_FILE:test_law_without_destroy>")
add_dependencies(jamlab_unit_tests follower_stopper pi_saturation test_law test_law_other_abi test_law_without_destroy)
gtest_discover_tests(jamlab_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# test_faults removes a robot through libsumo mid-run, hence SUMO::libsumo.
add_executable(jamlab_sumo_tests ${sumo_test_sources})
target_include_directories(jamlab_sumo_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_sumo_tests PRIVATE jamlab_app jamlab_laws jamlab_sweep SUMO::libsumo GTest::gtest_main jamlab_settings)
target_compile_definitions(jamlab_sumo_tests PRIVATE
  JAMLAB_BINARY="$<TARGET_FILE:jamlab>"
  JAMLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SUMO_BINARY="${SUMO_BINARY}")
# A C++ law that throws out through the C ABI (tests/laws/throwing_law.cpp, sumo/app/test_faults.cpp).
jamlab_add_law(throwing_law laws/throwing_law.cpp)
target_compile_definitions(jamlab_sumo_tests PRIVATE JAMLAB_THROWING_LAW="$<TARGET_FILE:throwing_law>")
# A C law and a Python law that crash, abort, exit, hang or grow mid-run (sumo/app/test_crash.cpp).
jamlab_add_law(faulty_law laws/faulty_law.c)
target_compile_options(faulty_law PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
target_compile_definitions(jamlab_sumo_tests PRIVATE JAMLAB_FAULTY_LAW="$<TARGET_FILE:faulty_law>")
add_dependencies(jamlab_sumo_tests jamlab follower_stopper throwing_law faulty_law)
# The one-AV ring's FollowerStopper run (sumo/sim/test_fleet_sumo.cpp).
target_compile_definitions(jamlab_sumo_tests PRIVATE JAMLAB_FOLLOWER_STOPPER="$<TARGET_FILE:follower_stopper>")
gtest_discover_tests(jamlab_sumo_tests PROPERTIES LABELS sumo ENVIRONMENT "SUMO_HOME=${SUMO_HOME}" DISCOVERY_TIMEOUT 60)

# Each folder of src/ is one library, and its includes and links point one way (down the rows
# of docs/architecture.md; nothing below sim reaches SUMO): the check on this tree, from what
# src/CMakeLists.txt configured, and the check itself on hand-made trees that break each rule.
# The tree's check runs in the ordinary build only: the sanitized one leaves src/python out
# (src/CMakeLists.txt), so its manifest is not the whole tree.
if(NOT JAMLAB_SANITIZE)
  add_test(NAME folder_dependencies COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/folder_dependencies.py
                                            ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/folder_manifest.tsv)
  set_tests_properties(folder_dependencies PROPERTIES LABELS unit)
endif()
add_test(NAME folder_dependencies_rules COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_folder_dependencies.py)
set_tests_properties(folder_dependencies_rules PROPERTIES LABELS unit)

# The committed networks are what netconvert makes of their plain XML; the check leaves no
# scratch directory behind (rmdir fails on a TMPDIR that is not empty).
add_test(NAME networks_up_to_date
         COMMAND sh -c "tmp=$(mktemp -d) && TMPDIR=$tmp '${PROJECT_SOURCE_DIR}/scripts/make-networks' --check && rmdir $tmp"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(networks_up_to_date PROPERTIES LABELS "unit;sumo" ENVIRONMENT "SUMO_HOME=${SUMO_HOME}")

# A reduced sweep through to the figures: what the main job does, on a few robots and laps.
add_test(NAME pipeline_smoke COMMAND ${PROJECT_SOURCE_DIR}/tests/pipeline_smoke.sh $<TARGET_FILE:jamlab>)
set_tests_properties(pipeline_smoke PROPERTIES LABELS sumo ENVIRONMENT "SUMO_HOME=${SUMO_HOME}")

# Sweeps on a real single-node Slurm cluster: tests/slurm/cluster starts munged, slurmctld and
# slurmd under the build tree (127.0.0.1 only) before these tests and stops them after.
set(JAMLAB_SLURM_CLUSTER ${CMAKE_CURRENT_BINARY_DIR}/slurm-cluster)
add_test(NAME slurm_cluster_start COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/cluster start ${JAMLAB_SLURM_CLUSTER})
add_test(NAME slurm_cluster_stop COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/cluster stop ${JAMLAB_SLURM_CLUSTER})
set_tests_properties(slurm_cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster LABELS slurm)
set_tests_properties(slurm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster LABELS slurm)
add_executable(jamlab_slurm_tests slurm/test_slurm.cpp slurm/test_slurm_together.cpp)
# support/csv.hpp reads with common/csv.hpp.
target_include_directories(jamlab_slurm_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(jamlab_slurm_tests PRIVATE GTest::gtest_main fmt::fmt jamlab_settings)
target_compile_definitions(jamlab_slurm_tests PRIVATE
  JAMLAB_BINARY="$<TARGET_FILE:jamlab>"
  JAMLAB_SLURM_CONF="${JAMLAB_SLURM_CLUSTER}/slurm.conf"
  JAMLAB_FAULTY_LAW="$<TARGET_FILE:faulty_law>")
add_dependencies(jamlab_slurm_tests jamlab faulty_law)
gtest_discover_tests(jamlab_slurm_tests PROPERTIES LABELS slurm FIXTURES_REQUIRED slurm_cluster
                     ENVIRONMENT "SUMO_HOME=${SUMO_HOME}" DISCOVERY_TIMEOUT 60)

# The plant claims' scoring (scripts/score_plant.py): hand-made outcomes of every claim, refusals, a real sweep.
add_test(NAME score_plant_synthetic COMMAND ${PROJECT_SOURCE_DIR}/tests/test_score_plant.py)
set_tests_properties(score_plant_synthetic PROPERTIES LABELS unit)
add_test(NAME score_plant COMMAND ${PROJECT_SOURCE_DIR}/tests/score_plant_test.sh $<TARGET_FILE:jamlab>)
set_tests_properties(score_plant PROPERTIES LABELS sumo ENVIRONMENT "SUMO_HOME=${SUMO_HOME}")

# The report (scripts/make_report.py) and the sensitivity runner's plan (scripts/run_sensitivity.py) on hand-made results.
add_test(NAME make_report COMMAND ${PROJECT_SOURCE_DIR}/tests/test_make_report.py)
set_tests_properties(make_report PROPERTIES LABELS unit)

# The plot scripts (scripts/plot_tracks.py, scripts/plot_figures.py) on hand-made trajectories and
# results: a bare CSV's perimeter from `jamlab analyze`, colour scale, fleet groups, time units, exit 2.
add_test(NAME PlotScripts COMMAND ${PROJECT_SOURCE_DIR}/tests/test_plot_scripts.py $<TARGET_FILE:jamlab>)
set_tests_properties(PlotScripts PROPERTIES LABELS unit)

# The claim scorer (scripts/score_claims.py): on hand-made sweep outputs whose outcomes are
# known by construction (jams found by the real `jamlab analyze`, no SUMO), and on a tiny real sweep.
add_test(NAME score_claims_synthetic COMMAND ${PROJECT_SOURCE_DIR}/tests/test_score_claims.py $<TARGET_FILE:jamlab>)
set_tests_properties(score_claims_synthetic PROPERTIES LABELS unit)
add_test(NAME score_claims_sweep COMMAND ${PROJECT_SOURCE_DIR}/tests/score_claims_sweep.sh $<TARGET_FILE:jamlab>)
set_tests_properties(score_claims_sweep PROPERTIES LABELS sumo ENVIRONMENT "SUMO_HOME=${SUMO_HOME}")

# README and docs name only files a clone holds, and nothing outside the repository.
add_test(NAME docs_self_contained COMMAND ${PROJECT_SOURCE_DIR}/tests/docs_self_contained.py)
set_tests_properties(docs_self_contained PROPERTIES LABELS unit)

# The example laws built out of tree with the documented commands (the CMake package from this
# build tree and from an install, and scripts/build-law), each driving a small ring in SUMO.
add_test(NAME law_plugins_out_of_tree
         COMMAND ${PROJECT_SOURCE_DIR}/tests/law_plugins_out_of_tree.sh $<TARGET_FILE:jamlab> ${PROJECT_BINARY_DIR})
set_tests_properties(law_plugins_out_of_tree PROPERTIES LABELS "sumo;slow" ENVIRONMENT "SUMO_HOME=${SUMO_HOME}")

# `jamlab fit` (tests/fit, pytest through tests/fit/run-pytest): the study file, objective parts
# worked out by hand, the result fields it knows against real runs, and whole fits of a small
# ring (outputs, bad input, failed trials, resume after SIGINT and kill -9, a changed study),
# and the fit's sweep server.
foreach(suite units fields cli studies server)
  add_test(NAME fit_${suite} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fit/run-pytest ${CMAKE_CURRENT_SOURCE_DIR}/fit/test_${suite}.py)
  set_tests_properties(fit_${suite} PROPERTIES LABELS "fit;sumo" ENVIRONMENT
                       "SUMO_HOME=${SUMO_HOME};JAMLAB_BINARY=$<TARGET_FILE:jamlab>;PYTHONDONTWRITEBYTECODE=1")
endforeach()
set_tests_properties(fit_units PROPERTIES LABELS "fit;unit")
# `jamlab fit` from an install prefix, with jamlab's one Python reader of its files installed beside it.
add_test(NAME fit_install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fit/run-pytest ${CMAKE_CURRENT_SOURCE_DIR}/fit/test_install.py)
set_tests_properties(fit_install PROPERTIES LABELS "fit;unit" ENVIRONMENT
                     "JAMLAB_BUILD_DIR=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
# The shipped studies; the IDM recovery alone is 184 short runs (about 2 CPU-minutes).
set_tests_properties(fit_studies PROPERTIES LABELS "fit;sumo;slow")
add_test(NAME fit_slurm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fit/run-pytest ${CMAKE_CURRENT_SOURCE_DIR}/fit/test_slurm.py)
set_tests_properties(fit_slurm PROPERTIES LABELS "fit;slurm" FIXTURES_REQUIRED slurm_cluster ENVIRONMENT
                     "SUMO_HOME=${SUMO_HOME};JAMLAB_BINARY=$<TARGET_FILE:jamlab>;PYTHONDONTWRITEBYTECODE=1;SLURM_CONF=${JAMLAB_SLURM_CLUSTER}/slurm.conf")

# The Python module (tests/python, pytest through tests/fit/run-pytest): load, run and
# analyze and sweep against the jamlab program on the same experiments; step-wise sessions; the one-AV
# ring environment; the ARS example (examples/learning).
# Not in the sanitized tree, which does not build the module (src/CMakeLists.txt).
if(NOT JAMLAB_SANITIZE)
  foreach(suite api session ring_env learning sweep)
    add_test(NAME python_${suite} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fit/run-pytest
                                          ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${suite}.py)
    set_tests_properties(python_${suite} PROPERTIES LABELS "python;sumo" ENVIRONMENT
                         "SUMO_HOME=${SUMO_HOME};JAMLAB_BINARY=$<TARGET_FILE:jamlab>;PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
