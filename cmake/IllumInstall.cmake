# `cmake --install`: the libraries, their headers (under include/illum/, with the public entry
# <illum/illum.h>) and a CMake package, so that another project can
#   find_package(illum CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE illum::illum)
# (tests/package builds such a project against an installed prefix).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(illum_libraries illum_core illum_scene illum_shading illum_image illum_io illum_raster
  illum_trace illum_render illum_report)

# Position-independent, so that the Python module (a shared object) can link them.
set_target_properties(${illum_libraries} PROPERTIES POSITION_INDEPENDENT_CODE ON)

configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in
  ${PROJECT_BINARY_DIR}/include/illum/version.h @ONLY)

# illum::illum: every layer. Consumers include <illum/illum.h> (include/) and, through it, the
# layers' own headers ("scene/scene.h", installed under include/illum/).
add_library(illum_all INTERFACE)
target_link_libraries(illum_all INTERFACE ${illum_libraries})
set_target_properties(illum_all PROPERTIES EXPORT_NAME illum)
add_library(illum::illum ALIAS illum_all)
# The public entry point is illum::illum's alone: no layer sees <illum/illum.h>, which
# includes them all. Installed, the layers' headers share one folder.
target_include_directories(illum_all INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
foreach(library ${illum_libraries})
  target_include_directories(${library} INTERFACE
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/illum>)
endforeach()

install(TARGETS ${illum_libraries} illum_all EXPORT illumTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/illum
  FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_SOURCE_DIR}/include/illum/illum.h
  ${PROJECT_BINARY_DIR}/include/illum/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/illum)
install(EXPORT illumTargets NAMESPACE illum:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/illum)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/illumConfig.cmake.in
  ${PROJECT_BINARY_DIR}/illumConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/illum)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/illumConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/illumConfig.cmake ${PROJECT_BINARY_DIR}/illumConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/illum)
