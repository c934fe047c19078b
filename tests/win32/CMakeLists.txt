# Windows test programs (cross-built by preset mingw, run under Wine by
# tests/win32/run_wine_tests.sh): the SDK-style C client, unchanged from Linux.
add_executable(c_api_client ${PROJECT_SOURCE_DIR}/tests/bridge/c_api_client.c)
target_link_libraries(c_api_client PRIVATE spacs::fsuipc)
set_target_properties(c_api_client PROPERTIES LINKER_LANGUAGE CXX)
