add_library(illum_core core.cpp text.cpp)
illum_layer(illum_core core)
# illum_options (warnings, sanitizers) is how illum itself is built, not part of the package.
target_link_libraries(illum_core PUBLIC glm::glm fmt::fmt $<BUILD_INTERFACE:illum_options>)
