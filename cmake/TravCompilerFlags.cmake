# Warnings and sanitizers for every trav target (not for consumers of the installed package).
add_library(trav_warnings INTERFACE)
target_compile_options(trav_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)

if(TRAV_SANITIZE AND TRAV_TSAN)
  message(FATAL_ERROR "TRAV_SANITIZE (ASan+UBSan) and TRAV_TSAN cannot be combined")
endif()
# Sanitizer builds compile at -O1 with line tables only (-g1): reports keep file:line stack traces, and a
# LibTorch translation unit compiles in 29 s instead of 56 s at RelWithDebInfo's -O2 -g (measured on
# src/learning/TraversabilityNet.cpp, ASan+UBSan): half of CI's time. These come after the build type's flags.
if(TRAV_SANITIZE OR TRAV_TSAN)
  add_compile_options(-O1 -g1)
endif()
if(TRAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TRAV_BUILD_FUZZERS)
  # Coverage for libFuzzer in every trav library, not only in the harnesses (which link -fsanitize=fuzzer).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(TRAV_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# trav_precompile_libtorch(TARGET SOURCE...): LibTorch's ATen/ATen.h precompiled once for the listed files of
# TARGET (those that include it, directly or through trav's headers); its other files skip the header. Parsing
# LibTorch is half of such a file's compile time (13 of 25 s in Release; more under the sanitizers).
# TRAV_PRECOMPILE_HEADERS=OFF turns it off (and checks that every file includes what it uses).
function(trav_precompile_libtorch target)
  if(NOT TRAV_PRECOMPILE_HEADERS)
    return()
  endif()
  target_precompile_headers(${target} PRIVATE <ATen/ATen.h>)
  get_target_property(sources ${target} SOURCES)
  foreach(source IN LISTS sources)
    if(NOT source IN_LIST ARGN)
      set_source_files_properties(${source} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
    endif()
  endforeach()
endfunction()
