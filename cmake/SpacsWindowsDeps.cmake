# The Windows cross-build uses Debian's own headers of the header-only
# libraries (Boost.Asio/Interprocess, Eigen, spdlog with fmt, nlohmann-json,
# CLI11). /usr/include cannot be put on the mingw include path (glibc's
# headers would shadow mingw's), so each library's directory is staged, as a
# symlink, into one include root of its own.
set(SPACS_WIN_INCLUDE ${CMAKE_BINARY_DIR}/windows-deps/include)
file(MAKE_DIRECTORY ${SPACS_WIN_INCLUDE})
foreach(item boost spdlog fmt nlohmann CLI)
  if(NOT EXISTS /usr/include/${item})
    message(FATAL_ERROR "the Windows build needs Debian's /usr/include/${item} (install its -dev package)")
  endif()
  file(CREATE_LINK /usr/include/${item} ${SPACS_WIN_INCLUDE}/${item} SYMBOLIC)
endforeach()
file(CREATE_LINK /usr/include/eigen3/Eigen ${SPACS_WIN_INCLUDE}/Eigen SYMBOLIC)
file(CREATE_LINK /usr/include/eigen3/unsupported ${SPACS_WIN_INCLUDE}/unsupported SYMBOLIC)

function(spacs_header_only_target name)
  add_library(${name} INTERFACE IMPORTED GLOBAL)
  set_target_properties(${name} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${SPACS_WIN_INCLUDE}
                                           INTERFACE_SYSTEM_INCLUDE_DIRECTORIES ${SPACS_WIN_INCLUDE})
endfunction()
spacs_header_only_target(Boost::headers)
spacs_header_only_target(Eigen3::Eigen)
spacs_header_only_target(nlohmann_json::nlohmann_json)
spacs_header_only_target(CLI11::CLI11)
spacs_header_only_target(fmt::fmt)
spacs_header_only_target(spdlog::spdlog)
set_property(TARGET fmt::fmt APPEND PROPERTY INTERFACE_COMPILE_DEFINITIONS FMT_HEADER_ONLY)
set_property(TARGET spdlog::spdlog APPEND PROPERTY INTERFACE_COMPILE_DEFINITIONS
             SPDLOG_HEADER_ONLY SPDLOG_FMT_EXTERNAL FMT_HEADER_ONLY)
# Asio on Windows: Winsock, and Windows 7 as the oldest target.
set_property(TARGET Boost::headers APPEND PROPERTY INTERFACE_COMPILE_DEFINITIONS _WIN32_WINNT=0x0601)
set_property(TARGET Boost::headers APPEND PROPERTY INTERFACE_LINK_LIBRARIES ws2_32 mswsock)
