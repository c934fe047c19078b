# Controller tests. Unit tests of the pure laws run against the plant's model
# library (the design model); closed-loop scenario tests (label closedloop) fly
# against the real plant through offsets.
add_executable(controller_mil_tool mil_tool.cpp)
target_link_libraries(controller_mil_tool PRIVATE spacs::controller)
target_include_directories(controller_mil_tool PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
spacs_target_warnings(controller_mil_tool)

add_executable(controller_loop_tool loop_tool.cpp)
target_link_libraries(controller_loop_tool PRIVATE spacs::controller spacs::plant_sim)
target_include_directories(controller_loop_tool PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
spacs_target_warnings(controller_loop_tool)
