# Installs and consumes the package like a user's project would. Not in
# sanitizer builds: their static libraries need the sanitizer runtime, which
# a user's project does not link.
if(NOT SPACS_SANITIZE)
  add_test(NAME install_find_package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
           ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_find_package PROPERTIES LABELS integration TIMEOUT 300)
endif()
