# Tests of the plant emulator: the model library (physics against analytic
# solutions, the ISA table and the published F-16 check case), the sim loop
# over the local transport, and spacs-plant as a process against spacs-bridge.
spacs_add_gtest(plant_model_test
  SOURCES atmosphere_test.cpp rigid_body_test.cpp f16_test.cpp su30_test.cpp actuator_engine_test.cpp
          loader_test.cpp trim_test.cpp
  LIBS spacs::plant nlohmann_json::nlohmann_json)
target_compile_definitions(plant_model_test PRIVATE SPACS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data")
