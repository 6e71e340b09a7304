find_package(GTest REQUIRED)
include(GoogleTest)

# illum_test(NAME SOURCES a.cpp b.cpp LIBS illum_x ... LABEL unit|golden)
function(illum_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main illum_options)
  # Shared test helpers: #include "support/....h".
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${name} PRIVATE
    ILLUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ILLUM_TEST_OUTPUT_DIR="${PROJECT_BINARY_DIR}/test-output")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS ${T_LABEL})
endfunction()

file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/test-output)

set(test_dirs support core scene shading image io raster trace render report conformance apps
  viewer)
if(ILLUM_TSAN)
  # Only the tests that run threads: oneTBB's parallel loops (rasterizer, Whitted, path tracer)
  # and the viewer's render jobs (std::thread).
  set(test_dirs raster trace viewer)
endif()
foreach(dir ${test_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The installed package (cmake/IllumInstall.cmake): a project outside the tree finds it with
# find_package(illum CONFIG), links illum::illum and renders. Not with the sanitizers: a
# consumer built without them cannot link their instrumented libraries.
if(ILLUM_BUILD_PYTHON AND NOT ILLUM_SANITIZE AND NOT ILLUM_TSAN)
  # The Python module's tests (python/tests, pytest), against the module just built.
  add_test(NAME Python.Pytest
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
      ILLUM_SOURCE_DIR=${PROJECT_SOURCE_DIR} ILLUM_TEST_OUTPUT_DIR=${PROJECT_BINARY_DIR}/test-output
      ${ILLUM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(Python.Pytest PROPERTIES LABELS python TIMEOUT 600)
endif()
if(NOT ILLUM_SANITIZE AND NOT ILLUM_TSAN)
  add_test(NAME Package.AConsumerBuildsAndRendersFromTheInstalledPrefix
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/package/run.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(Package.AConsumerBuildsAndRendersFromTheInstalledPrefix PROPERTIES
    LABELS package TIMEOUT 300)
endif()
