# Warnings and sanitizers as INTERFACE targets, linked by every illum target (pbrt's way).
add_library(illum_warnings INTERFACE)
target_compile_options(illum_warnings INTERFACE
  -Wall          # the common set
  -Wextra        # unused parameters, sign comparisons
  -Wconversion   # silent narrowing, e.g. double -> float, int64 -> int
  -Wno-sign-conversion  # too noisy with size_t indices into std::vector
)

add_library(illum_options INTERFACE)
target_link_libraries(illum_options INTERFACE illum_warnings)
if(ILLUM_SANITIZE)
  target_compile_options(illum_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(illum_options INTERFACE -fsanitize=address,undefined)
endif()
if(ILLUM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ILLUM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for libFuzzer in every illum library; the fuzzers link -fsanitize=fuzzer (fuzz/).
  target_compile_options(illum_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(illum_options INTERFACE -fsanitize=address,undefined)
endif()
if(ILLUM_TSAN)
  target_compile_options(illum_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(illum_options INTERFACE -fsanitize=thread)
endif()
