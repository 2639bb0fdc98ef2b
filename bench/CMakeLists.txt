find_package(benchmark REQUIRED)

# Kernels and one controlled SUMO step, per robot. Run: build/bench/jamlab_bench
add_executable(jamlab_bench bench_control.cpp bench_circuit_step.cpp)
target_link_libraries(jamlab_bench PRIVATE jamlab_core benchmark::benchmark_main jamlab_settings)
