# libFuzzer fuzzers of illum's file readers (docs/fuzzing.md). Built with ILLUM_FUZZ=ON (clang):
# every illum library is then compiled with -fsanitize=fuzzer-no-link,address,undefined
# (cmake/IllumWarnings.cmake) and only the io libraries are built.
foreach(target fuzz_scene_toml fuzz_obj fuzz_ply fuzz_texture fuzz_assimp)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE illum_io illum_options)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The texture fuzzer reads image headers itself (stbi_info_from_memory).
target_link_libraries(fuzz_texture PRIVATE PkgConfig::STB)
