# Warning policy for spacs's own targets. Third-party headers are included as
# SYSTEM (imported targets do this by default), so Eigen's and Boost's warnings
# are not ours and never break -Werror.
#
# No -march=native anywhere: recorded offset logs must replay bit for bit on
# other x86-64 CPUs, so the floating-point code must not depend on the build
# machine's instruction set.

function(spacs_target_warnings target)
  if(MSVC)
    target_compile_options(${target} PRIVATE /W4)
    if(SPACS_WERROR)
      target_compile_options(${target} PRIVATE /WX)
    endif()
    return()
  endif()
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
    -Wcast-align -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
    $<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual>)
  if(SPACS_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# The same for C sources (the C API test program), where the C++-only flags do not apply.
function(spacs_c_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
  if(SPACS_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
