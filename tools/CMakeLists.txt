# tools/: the `spacs` command-line program behind tools/spacs.
add_executable(spacs
  cli/main.cpp
  cli/offsets_command.cpp
  cli/run_command.cpp
  cli/run_support.cpp
  cli/child_process.cpp
  cli/log_command.cpp
  cli/log_decoding.cpp
  cli/log_diff_command.cpp
  cli/replay_command.cpp
  cli/watch_command.cpp)
target_include_directories(spacs PRIVATE cli)
target_link_libraries(spacs PRIVATE spacs::bridge spacs::plant spacs::plant_sim spacs::controller CLI11::CLI11 nlohmann_json::nlohmann_json
                      spdlog::spdlog)
target_compile_definitions(spacs PRIVATE SPACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
spacs_target_warnings(spacs)
install(TARGETS spacs RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
