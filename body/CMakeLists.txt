# vfit::body — the parametric female body (MakeHuman hm08 + CC0 targets), measurements,
# fitting to measurements, the size chart and the body dataset.
add_library(vfit_body
  src/base_mesh.cpp
  src/body_dataset.cpp
  src/body_fit.cpp
  src/body_model.cpp
  src/body_params.cpp
  src/body_shape.cpp
  src/body_regions.cpp
  src/measurement_regression.cpp
  src/measurements.cpp
  src/section.cpp
  src/size_chart.cpp
  src/target.cpp)
add_library(vfit::body ALIAS vfit_body)
target_include_directories(vfit_body PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(vfit_body PROPERTIES EXPORT_NAME body)
target_link_libraries(vfit_body PUBLIC vfit::core PRIVATE CGAL::CGAL tinyobjloader::tinyobjloader TBB::tbb $<BUILD_INTERFACE:vfit_warnings>)
