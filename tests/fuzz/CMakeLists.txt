# libFuzzer on the experiment loader: any text, with or without overrides, must load or be
# refused with an InputError; anything else (a crash, a sanitizer report, another
# exception) is a bug. Seed inputs: corpus/.
add_executable(jamlab_fuzz_experiment fuzz_experiment.cpp)
target_link_libraries(jamlab_fuzz_experiment PRIVATE jamlab_config jamlab_settings)
target_compile_options(jamlab_fuzz_experiment PRIVATE -fsanitize=fuzzer)
target_link_options(jamlab_fuzz_experiment PRIVATE -fsanitize=fuzzer)
target_compile_definitions(jamlab_fuzz_experiment PRIVATE JAMLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
