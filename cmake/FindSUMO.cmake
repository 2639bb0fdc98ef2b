# FindSUMO: locate SUMO's C++ client libraries, which Debian ships without CMake or
# pkg-config files (packages `sumo` and `sumo-tools`; headers in /usr/include/libsumo).
#
# Imported targets:
#   SUMO::libsumo   in-process simulation (libsumocpp)
#   SUMO::libtraci  the same API over a TraCI socket (libtracicpp)
# Variables:
#   SUMO_FOUND, SUMO_INCLUDE_DIR, SUMO_VERSION, SUMO_HOME (the data directory, for netconvert)
#   SUMO_BINARY, SUMO_NETCONVERT (the command-line programs)
#   SUMO_GUI_BINARY (sumo-gui, for `jamlab run --gui`; optional: where it would be if missing)

find_path(SUMO_INCLUDE_DIR NAMES libsumo/libsumo.h)
find_library(SUMO_LIBSUMO_LIBRARY NAMES sumocpp libsumocpp)
find_library(SUMO_LIBTRACI_LIBRARY NAMES tracicpp libtracicpp)
find_program(SUMO_BINARY NAMES sumo)
find_program(SUMO_NETCONVERT NAMES netconvert)
find_program(SUMO_GUI_BINARY NAMES sumo-gui)
if(NOT SUMO_GUI_BINARY AND SUMO_BINARY)
  # jamlab still builds; `--gui` then says that this program is missing.
  set(SUMO_GUI_BINARY "${SUMO_BINARY}-gui")
endif()

if(NOT SUMO_HOME)
  if(DEFINED ENV{SUMO_HOME})
    set(SUMO_HOME "$ENV{SUMO_HOME}")
  else()
    set(SUMO_HOME "/usr/share/sumo")
  endif()
endif()

if(SUMO_BINARY)
  execute_process(COMMAND "${SUMO_BINARY}" --version
                  OUTPUT_VARIABLE _sumo_version_text ERROR_QUIET
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(REGEX MATCH "Version ([0-9]+\\.[0-9]+\\.[0-9]+)" _ "${_sumo_version_text}")
  set(SUMO_VERSION "${CMAKE_MATCH_1}")
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SUMO
  REQUIRED_VARS SUMO_LIBSUMO_LIBRARY SUMO_LIBTRACI_LIBRARY SUMO_INCLUDE_DIR SUMO_BINARY SUMO_NETCONVERT
  VERSION_VAR SUMO_VERSION
  REASON_FAILURE_MESSAGE
    "jamlab needs SUMO's libsumo and libtraci: on Debian run `apt-get install sumo sumo-tools` (scripts/setup does it)")

if(SUMO_FOUND)
  if(NOT TARGET SUMO::libsumo)
    add_library(SUMO::libsumo UNKNOWN IMPORTED)
    set_target_properties(SUMO::libsumo PROPERTIES
      IMPORTED_LOCATION "${SUMO_LIBSUMO_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${SUMO_INCLUDE_DIR}")
  endif()
  if(NOT TARGET SUMO::libtraci)
    add_library(SUMO::libtraci UNKNOWN IMPORTED)
    set_target_properties(SUMO::libtraci PROPERTIES
      IMPORTED_LOCATION "${SUMO_LIBTRACI_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${SUMO_INCLUDE_DIR}")
  endif()
endif()

mark_as_advanced(SUMO_INCLUDE_DIR SUMO_LIBSUMO_LIBRARY SUMO_LIBTRACI_LIBRARY SUMO_BINARY SUMO_NETCONVERT SUMO_GUI_BINARY)
