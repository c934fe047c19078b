# Replay tests: recorded flights as regression tests (README "Recording and replay").
set(golden ${PROJECT_SOURCE_DIR}/tests/data/golden)
add_test(NAME replay_golden_logs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden_replay_test.sh $<TARGET_FILE:spacs> ${golden})
add_test(NAME replay_fresh_recording
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/record_replay_test.sh $<TARGET_FILE:spacs> ${golden}/golden-symmetric.json)
add_test(NAME replay_same_log_at_any_pacing
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pacing_test.sh $<TARGET_FILE:spacs> ${golden}/golden-symmetric.json)
set_tests_properties(replay_golden_logs replay_fresh_recording replay_same_log_at_any_pacing
                     PROPERTIES LABELS "integration;replay" TIMEOUT 180)
# The pacing test suspends processes on a timer: alone, so a loaded machine does not trip the watchdogs.
set_tests_properties(replay_same_log_at_any_pacing PROPERTIES RUN_SERIAL TRUE)
