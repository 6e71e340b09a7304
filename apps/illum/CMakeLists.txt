# The illum command: one source file per subcommand, plus what they share.
add_executable(illum
  main.cpp
  common.cpp
  render_command.cpp
  explain_command.cpp
  compare_command.cpp
  metrics_command.cpp
  path_render.cpp
  interrupt.cpp)
target_link_libraries(illum PRIVATE illum_io illum_render illum_report illum_image CLI11::CLI11 fmt::fmt
  illum_options)
target_compile_definitions(illum PRIVATE ILLUM_VERSION="${PROJECT_VERSION}")
