add_test(NAME tools_log_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/log_cli_test.sh
         $<TARGET_FILE:spacs> $<TARGET_FILE:spacs-bridge> $<TARGET_FILE:c_api_client>)
set_tests_properties(tools_log_cli PROPERTIES LABELS integration TIMEOUT 60)
