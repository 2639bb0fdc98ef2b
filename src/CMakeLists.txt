# The pure control library: the laws, the forward control area, the acceleration profile.
add_library(jamlab_control control/control_law.cpp)
target_include_directories(jamlab_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_control PUBLIC Eigen3::Eigen PRIVATE jamlab_settings)

# Experiment files and their parameters.
add_library(jamlab_config config/experiment.cpp)
target_include_directories(jamlab_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_config PUBLIC jamlab_control nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt tomlplusplus::tomlplusplus jamlab_settings)
target_compile_definitions(jamlab_config PRIVATE JAMLAB_DATA_DIR="${PROJECT_SOURCE_DIR}")

# The thin adapter over SUMO (in-process libsumo).
add_library(jamlab_sumo sumo/session.cpp)
target_include_directories(jamlab_sumo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_sumo PRIVATE SUMO::libsumo fmt::fmt jamlab_settings)

# Outputs and the circuit scenario on top of the adapter.
add_library(jamlab_core
  circuit/ring.cpp
  circuit/loop_tracker.cpp
  circuit/scenario_files.cpp
  circuit/circuit_run.cpp
  output/trajectory.cpp
  output/run_directory.cpp
  output/summary.cpp)
target_include_directories(jamlab_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamlab_core PUBLIC jamlab_control jamlab_config jamlab_sumo fmt::fmt nlohmann_json::nlohmann_json
                      PRIVATE jamlab_settings)
target_compile_definitions(jamlab_core PRIVATE JAMLAB_VERSION="${PROJECT_VERSION}")

add_executable(jamlab app/main.cpp)
target_link_libraries(jamlab PRIVATE jamlab_core CLI11::CLI11 fmt::fmt jamlab_settings)
