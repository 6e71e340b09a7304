# Layers enforced by the build: each library's include root (in the build tree) holds one link,
# to its own folder under src/, so a file sees the headers of its own library and of the
# libraries it links, and nothing else. An upward include ("core/…" including "io/…") does not
# compile. The order of the layers is docs/architecture.md's; tests/core/layers_test.cpp checks
# the includes against it too.
function(illum_layer target folder)
  set(root ${PROJECT_BINARY_DIR}/layers/${folder})
  file(MAKE_DIRECTORY ${root})
  if(NOT IS_SYMLINK ${root}/${folder})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/src/${folder} ${root}/${folder} SYMBOLIC)
  endif()
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}>)
endfunction()
