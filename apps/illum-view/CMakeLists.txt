# illum-view: the interactive OpenGL 3.3 viewer (docs/viewer.md).
#
# illum_viewer_gl is the renderer and context code as a library, so that tests/viewer can draw
# the conformance scenes in-process; illum-view adds the window, the UI and the command line.
find_package(glfw3 3.3 REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

# The GLSL sources built into the binary as raw strings.
set(shader_files lighting.glsl scene.vert scene.geom scene.frag shadow.vert shadow.frag
  solid.vert solid.frag
  present.vert present.frag)
set(ILLUM_VIEW_SHADER_ENTRIES "")
foreach(f ${shader_files})
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${f} text)
  string(APPEND ILLUM_VIEW_SHADER_ENTRIES "        {\"${f}\", R\"glsl(${text})glsl\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${f})
endforeach()
configure_file(shader_sources.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp @ONLY)

add_library(illum_viewer_gl STATIC gl_context.cpp gl_renderer.cpp scene_load.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp)
target_include_directories(illum_viewer_gl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(illum_viewer_gl
  PUBLIC illum_scene illum_shading illum_image illum_io illum_raster
  PRIVATE PkgConfig::EPOXY glfw fmt::fmt illum_options)

# Dear ImGui: Debian's libimgui-dev ships the core library; its GLFW and OpenGL 3 backends
# come as sources in the package's examples folder and are built here, with GL functions from
# libepoxy (IMGUI_IMPL_OPENGL_LOADER_CUSTOM) instead of the backend's own loader.
set(imgui_backends /usr/share/doc/libimgui-dev/examples/backends)
add_library(illum_imgui_backends STATIC
  ${imgui_backends}/imgui_impl_glfw.cpp ${imgui_backends}/imgui_impl_opengl3.cpp)
target_include_directories(illum_imgui_backends PUBLIC /usr/include/imgui/backends)
target_compile_definitions(illum_imgui_backends PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(illum_imgui_backends PRIVATE -include epoxy/gl.h -w)
target_link_libraries(illum_imgui_backends PUBLIC PkgConfig::IMGUI glfw PkgConfig::EPOXY)

find_package(Threads REQUIRED)
add_executable(illum-view main.cpp viewer_app.cpp view_jobs.cpp)
target_link_libraries(illum-view PRIVATE illum_viewer_gl illum_imgui_backends illum_io
  illum_render PkgConfig::EPOXY glfw CLI11::CLI11 fmt::fmt Threads::Threads
  illum_options)
