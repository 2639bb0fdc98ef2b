find_package(benchmark REQUIRED)

# Kernels (control law, ring update), sensing from SUMO's state on a large ring, and one
# controlled SUMO step, per robot. Run: build/bench/jamlab_bench
add_executable(jamlab_bench bench_control.cpp bench_sensing.cpp bench_circuit_step.cpp)
target_link_libraries(jamlab_bench PRIVATE jamlab_sim benchmark::benchmark_main jamlab_settings)
target_compile_definitions(jamlab_bench PRIVATE JAMLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The cost per vehicle-step of a built-in law and of user laws (bench_laws.cpp): jamlab_bench_laws
add_executable(jamlab_bench_laws bench_laws.cpp)
target_link_libraries(jamlab_bench_laws PRIVATE jamlab_laws benchmark::benchmark_main jamlab_settings)
target_compile_definitions(jamlab_bench_laws PRIVATE JAMLAB_FOLLOWER_STOPPER="$<TARGET_FILE:follower_stopper>"
                           JAMLAB_PI_SATURATION="$<TARGET_FILE:pi_saturation>")
add_dependencies(jamlab_bench_laws follower_stopper pi_saturation)

# A Python law (examples/laws/) per vehicle-step beside the built-in acc1, at 20 and 1 000
# vehicles. Run: build/bench/jamlab_bench_python_law
add_executable(jamlab_bench_python_law bench_python_law.cpp)
target_link_libraries(jamlab_bench_python_law PRIVATE jamlab_laws benchmark::benchmark_main jamlab_settings)
target_compile_definitions(jamlab_bench_python_law PRIVATE JAMLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
