find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: the pure control library, the ring geometry, the loop tracker and the experiment loader.
add_executable(jamlab_unit_tests test_control_law.cpp test_ring.cpp test_loop_tracker.cpp test_experiment.cpp)
target_link_libraries(jamlab_unit_tests PRIVATE jamlab_core GTest::gtest_main jamlab_settings)
gtest_discover_tests(jamlab_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Tests that run the real SUMO.
add_executable(jamlab_sumo_tests test_circuit_sumo.cpp test_cli.cpp)
target_link_libraries(jamlab_sumo_tests PRIVATE jamlab_core GTest::gtest_main jamlab_settings)
target_compile_definitions(jamlab_sumo_tests PRIVATE
  JAMLAB_BINARY="$<TARGET_FILE:jamlab>"
  JAMLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SUMO_BINARY="${SUMO_BINARY}")
add_dependencies(jamlab_sumo_tests jamlab)
gtest_discover_tests(jamlab_sumo_tests PROPERTIES LABELS sumo ENVIRONMENT "SUMO_HOME=${SUMO_HOME}" DISCOVERY_TIMEOUT 60)

# The committed networks are what netconvert makes of their plain XML.
add_test(NAME networks_up_to_date
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/make-networks --check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(networks_up_to_date PROPERTIES LABELS "unit;sumo" ENVIRONMENT "SUMO_HOME=${SUMO_HOME}")
