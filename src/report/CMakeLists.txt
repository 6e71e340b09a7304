# Reports of renders for people and scripts: `explain` as text and JSON (raster and Whitted),
# with one JSON writer, and the comparison sheets of `illum compare`.
add_library(illum_report explain_report.cpp whitted_report.cpp json.cpp sheet.cpp)
target_link_libraries(illum_report PUBLIC illum_raster illum_trace
  PRIVATE fmt::fmt $<BUILD_INTERFACE:PkgConfig::STB>)
illum_layer(illum_report report)
