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
if(TRAV_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
