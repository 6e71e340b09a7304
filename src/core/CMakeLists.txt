add_library(illum_core core.cpp text.cpp)
target_include_directories(illum_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(illum_core PUBLIC glm::glm fmt::fmt illum_options)
