spacs_add_gtest(bridge_test SOURCES batch_test.cpp host_test.cpp LIBS spacs::bridge)
