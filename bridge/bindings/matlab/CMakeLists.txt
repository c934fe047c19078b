# spacs_mex for GNU Octave (mkoctfile --mex) beside its .m helpers, in
# ${CMAKE_BINARY_DIR}/matlab and PREFIX/share/spacs/matlab. MATLAB users build
# the same source with MATLAB's `mex` (README.md here).
find_program(SPACS_MKOCTFILE mkoctfile)
find_program(SPACS_OCTAVE NAMES octave-cli octave)
if(NOT SPACS_MKOCTFILE OR NOT SPACS_OCTAVE)
  message(STATUS "spacs: Octave MEX bindings skipped: no mkoctfile/octave (apt-get install octave liboctave-dev)")
  return()
endif()
message(STATUS "spacs: Octave MEX bindings with ${SPACS_MKOCTFILE}")

set(SPACS_MATLAB_BUILD_DIR ${CMAKE_BINARY_DIR}/matlab CACHE INTERNAL "")
set(mex_file ${SPACS_MATLAB_BUILD_DIR}/spacs_mex.mex)
# mkoctfile compiles with $CXXFLAGS instead of its defaults: C++20 and
# spacs's warnings (Octave's headers are included with -isystem, so they are not ours).
execute_process(COMMAND ${SPACS_MKOCTFILE} -p OCTINCLUDEDIR OUTPUT_VARIABLE octave_include
                OUTPUT_STRIP_TRAILING_WHITESPACE)
set(mex_flags "-std=c++20 -O2 -g -fPIC -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wold-style-cast")
if(SPACS_WERROR)
  string(APPEND mex_flags " -Werror")
endif()
add_custom_command(
  OUTPUT ${mex_file}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SPACS_MATLAB_BUILD_DIR}
  COMMAND ${CMAKE_COMMAND} -E env "CXXFLAGS=${mex_flags}"
          ${SPACS_MKOCTFILE} --mex -o ${mex_file}
          -isystem ${octave_include}/.. -isystem ${octave_include}
          -I${CMAKE_CURRENT_SOURCE_DIR}/../core
          -I${PROJECT_SOURCE_DIR}/bridge/include -I${PROJECT_SOURCE_DIR}/offsets/include
          ${CMAKE_CURRENT_SOURCE_DIR}/spacs_mex.cpp
          $<TARGET_FILE:spacs_bindings_core> $<TARGET_FILE:spacs_bridge> $<TARGET_FILE:spacs_offsets>
          -lpthread
  DEPENDS spacs_mex.cpp spacs_bindings_core spacs_bridge spacs_offsets
  WORKING_DIRECTORY ${SPACS_MATLAB_BUILD_DIR}
  COMMENT "mkoctfile --mex spacs_mex.cpp"
  VERBATIM)

set(m_files spacs_open.m spacs_close.m spacs_read.m spacs_write.m spacs_queue_read.m
            spacs_queue_write.m spacs_process.m spacs_wait_frame.m spacs_step.m spacs_offsets.m
            SpacsLockstep.m)
foreach(m ${m_files})
  configure_file(${m} ${SPACS_MATLAB_BUILD_DIR}/${m} COPYONLY)
endforeach()
add_custom_target(spacs_mex ALL DEPENDS ${mex_file})

install(FILES ${mex_file} ${m_files} DESTINATION ${CMAKE_INSTALL_DATADIR}/spacs/matlab)
install(FILES examples/pitch_hold.m DESTINATION ${CMAKE_INSTALL_DATADIR}/spacs/examples/matlab)
