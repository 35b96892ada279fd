# vfit::refine — DRAPE-style interpenetration removal (sparse least squares, vfit::linalg) and fast
# nearest-body-point queries on fixed topologies. Depends on core only.
add_library(vfit_refine src/body_proximity.cpp src/refiner.cpp)
add_library(vfit::refine ALIAS vfit_refine)
target_include_directories(vfit_refine PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(vfit_refine PROPERTIES EXPORT_NAME refine)
target_link_libraries(vfit_refine PUBLIC vfit::core PRIVATE vfit::linalg CGAL::CGAL nanoflann::nanoflann $<BUILD_INTERFACE:vfit_warnings>)
