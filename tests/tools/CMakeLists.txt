add_test(NAME tools_log_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/log_cli_test.sh
         $<TARGET_FILE:spacs> $<TARGET_FILE:spacs-bridge> $<TARGET_FILE:c_api_client>)
set_tests_properties(tools_log_cli PROPERTIES LABELS integration TIMEOUT 60)

# 16 clients at 1 kHz for 10 s: nothing lost or corrupted, fair service.
# A longer run: build/bin/spacs-load --clients 16 --seconds 600 (README "Reliability").
add_test(NAME tools_load_16_clients COMMAND $<TARGET_FILE:spacs-load> --clients 16 --seconds 10)
set_tests_properties(tools_load_16_clients PROPERTIES LABELS integration TIMEOUT 120 RUN_SERIAL TRUE)
