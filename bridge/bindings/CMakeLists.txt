# bridge/bindings/: the bridge's client API in other languages, Python
# (pybind11) and MATLAB/Octave (MEX). Each is built when its Debian
# dependencies are present, and skipped with a status message otherwise.
# Depends on bridge and offsets only.

if(SPACS_SANITIZE OR SPACS_FUZZ)
  # An instrumented extension cannot load into an uninstrumented python3 or octave.
  message(STATUS "spacs: Python and MEX bindings skipped in a sanitizer/fuzz build")
  return()
endif()

# What both share: naming offsets, owned read replies, errors, log series.
# Static and position-independent (CMAKE_POSITION_INDEPENDENT_CODE is on for
# the whole project), so it links into a Python extension and a MEX file alike.
add_library(spacs_bindings_core STATIC core/session.cpp core/log_series.cpp)
target_include_directories(spacs_bindings_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core)
target_link_libraries(spacs_bindings_core PUBLIC spacs::bridge spacs::offsets)
spacs_target_warnings(spacs_bindings_core)

add_subdirectory(python)
add_subdirectory(matlab)
