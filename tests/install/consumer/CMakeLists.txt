# A user's project, built against an installed spacs: find_package(spacs)
# and the exported targets, nothing from the spacs source tree.
cmake_minimum_required(VERSION 3.25)
project(spacs_consumer C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(spacs REQUIRED)

# An existing FSUIPC C program: only FSUIPC_User.h and spacs::fsuipc.
add_executable(c_api_client ${SPACS_C_CLIENT_SOURCE})
target_link_libraries(c_api_client PRIVATE spacs::fsuipc)

# A C++ program on the typed client.
add_executable(cpp_client cpp_client.cpp)
target_link_libraries(cpp_client PRIVATE spacs::bridge)
