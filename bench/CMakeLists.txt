find_package(benchmark REQUIRED)

# Kernels (control law, ring update), sensing from SUMO's state on a large ring, and one
# controlled SUMO step, per robot. Run: build/bench/jamlab_bench
add_executable(jamlab_bench bench_control.cpp bench_sensing.cpp bench_circuit_step.cpp)
target_link_libraries(jamlab_bench PRIVATE jamlab_core benchmark::benchmark_main jamlab_settings)
target_compile_definitions(jamlab_bench PRIVATE JAMLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
