# Whole-system tests: spacs run with processes killed at random moments.
add_test(NAME integration_fault_injection
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fault_injection_test.sh $<TARGET_FILE:spacs> 6 1)
set_tests_properties(integration_fault_injection PROPERTIES LABELS integration TIMEOUT 300 RUN_SERIAL TRUE)
