cmake_minimum_required(VERSION 3.25)
project(illum VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ILLUM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ILLUM_BUILD_TESTS "Build the tests" ON)
option(ILLUM_BUILD_BENCH "Build the benchmarks" ON)
option(ILLUM_BUILD_VIEWER "Build illum-view, the OpenGL viewer (GLFW, libepoxy, Dear ImGui)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(IllumWarnings)

find_package(PkgConfig REQUIRED)
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(glm REQUIRED)
find_package(OpenEXR 3 REQUIRED)  # target OpenEXR::OpenEXR: EXR images in src/io
find_package(embree 3 REQUIRED)  # target embree: ray intersection for src/trace

add_subdirectory(src/core)
add_subdirectory(src/scene)
add_subdirectory(src/shading)
add_subdirectory(src/image)
add_subdirectory(src/io)
add_subdirectory(src/raster)
add_subdirectory(src/trace)
add_subdirectory(apps/illum)
if(ILLUM_BUILD_VIEWER)
  add_subdirectory(apps/illum-view)  # finds glfw3, epoxy and imgui itself
endif()

if(ILLUM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ILLUM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
