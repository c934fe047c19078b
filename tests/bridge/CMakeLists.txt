spacs_add_gtest(bridge_test SOURCES batch_test.cpp host_test.cpp handoff_test.cpp local_transport_test.cpp
                LIBS spacs::bridge)

# Multi-process tests against the real daemon.
spacs_add_gtest(bridge_shm_test SOURCES shm_test.cpp LIBS spacs::bridge LABELS integration TIMEOUT 180)
target_include_directories(bridge_shm_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(bridge_shm_test PRIVATE SPACS_BRIDGE_EXE="$<TARGET_FILE:spacs-bridge>")
add_dependencies(bridge_shm_test spacs-bridge)
