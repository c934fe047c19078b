# offsets/: the FSUIPC offset catalog and the codecs between raw FSUIPC values
# and SI. Depends on nothing of ours (DESIGN.md layers).
add_library(spacs_offsets
  src/catalog.cpp
  src/codec.cpp
  src/geodesy.cpp)
add_library(spacs::offsets ALIAS spacs_offsets)
set_target_properties(spacs_offsets PROPERTIES EXPORT_NAME offsets OUTPUT_NAME spacs_offsets)
target_include_directories(spacs_offsets PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(spacs_offsets PUBLIC cxx_std_20)
spacs_target_warnings(spacs_offsets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS spacs_offsets EXPORT spacsTargets)
