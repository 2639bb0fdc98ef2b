cmake_minimum_required(VERSION 3.25)
project(jamlab VERSION 0.1.0 LANGUAGES CXX)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(JAMLAB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(JAMLAB_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(JAMLAB_SANITIZE "Build every jamlab target with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(JAMLAB_FUZZ "Build the libFuzzer target on the experiment loader (clang, with JAMLAB_SANITIZE)" OFF)

if(JAMLAB_FUZZ AND NOT (CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND JAMLAB_SANITIZE))
  message(FATAL_ERROR "JAMLAB_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++) and JAMLAB_SANITIZE=ON")
endif()

find_package(SUMO REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(LibXml2 REQUIRED)  # reading a loop's lengths from its SUMO network
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of a user law's library or script (summary.json)
find_package(Threads REQUIRED)  # the thread that watches a run's --run-timeout and --run-memory
# Python laws (control = "python:..."): CPython embedded through pybind11. Debian's python3
# by default, the one python3-numpy installs numpy for (a python3 earlier on PATH, pyenv's
# say, may have no numpy).
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python whose libpython jamlab embeds for Python laws")
# The jamlab Python module (src/python) is an extension of the same Python (Development.Module).
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Embed Development.Module)
find_package(pybind11 2.6 REQUIRED CONFIG)

# Shared compile settings: C++20 and warnings on every jamlab target.
add_library(jamlab_settings INTERFACE)
target_compile_features(jamlab_settings INTERFACE cxx_std_20)
target_compile_options(jamlab_settings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# Position-independent code in every library, since the Python extension (src/python) links
# them into a shared object; without semantic interposition, so that GCC still inlines and
# optimizes within a translation unit as it does for the programs' position-independent executables.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
target_compile_options(jamlab_settings INTERFACE -fno-semantic-interposition)
# A build-id in every program: summary.json records it, and a sweep reuses a run only if it matches.
target_link_options(jamlab_settings INTERFACE -Wl,--build-id=sha1)
if(JAMLAB_SANITIZE)
  # Any report fails the program (no recovering from UB); frame pointers for readable
  # stacks. libsumo and the other Debian libraries are not instrumented.
  target_compile_options(jamlab_settings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer)
  target_link_options(jamlab_settings INTERFACE -fsanitize=address,undefined)
endif()

# The C ABI of user laws (include/jamlab/law_plugin.h) as target jamlab::law_plugin, and the
# package that builds a law out of tree: find_package(jamlab), jamlab_add_law() (docs/laws.md),
# from this build tree (jamlabConfig.cmake here) or after `cmake --install`.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
add_library(jamlab_law_plugin INTERFACE)
add_library(jamlab::law_plugin ALIAS jamlab_law_plugin)
set_target_properties(jamlab_law_plugin PROPERTIES EXPORT_NAME law_plugin)
target_include_directories(jamlab_law_plugin INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
include(jamlabAddLaw)
file(STRINGS include/jamlab/law_plugin.h abi_line REGEX "^#define JAMLAB_LAW_ABI_VERSION ")
string(REGEX REPLACE "^#define JAMLAB_LAW_ABI_VERSION ([0-9]+)u$" "\\1" JAMLAB_LAW_ABI_VERSION "${abi_line}")
export(TARGETS jamlab_law_plugin NAMESPACE jamlab:: FILE ${PROJECT_BINARY_DIR}/jamlabTargets.cmake)
configure_file(cmake/jamlabConfig.cmake.in ${PROJECT_BINARY_DIR}/jamlabConfig.cmake @ONLY)
configure_file(cmake/jamlabAddLaw.cmake ${PROJECT_BINARY_DIR}/jamlabAddLaw.cmake COPYONLY)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/jamlabConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES include/jamlab/law_plugin.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/jamlab)
install(TARGETS jamlab_law_plugin EXPORT jamlabTargets)
install(EXPORT jamlabTargets NAMESPACE jamlab:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/jamlab)
install(FILES ${PROJECT_BINARY_DIR}/jamlabConfig.cmake ${PROJECT_BINARY_DIR}/jamlabConfigVersion.cmake
              cmake/jamlabAddLaw.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/jamlab)
install(PROGRAMS scripts/build-law DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME jamlab-build-law)

add_subdirectory(src)
# The example laws (docs/laws.md), built here for the tests and benchmarks as they build out of tree.
add_subdirectory(examples/laws)

if(JAMLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(JAMLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(JAMLAB_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
