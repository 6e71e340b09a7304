# Reports of renders for people and scripts: `explain` as text and JSON (raster and Whitted),
# with one JSON writer.
add_library(illum_report explain_report.cpp whitted_report.cpp json.cpp)
target_link_libraries(illum_report PUBLIC illum_raster illum_trace PRIVATE fmt::fmt)
illum_layer(illum_report report)
