# vfit::fit — the fit report: body regions' ease, the garment's strain against its pattern, contact
# pressure, lengths, labels and the recommended size. Depends on core, body, refine (proximity).
add_library(vfit_fit src/body_curvature.cpp src/fit_body.cpp src/fit_labels.cpp src/fit_report.cpp src/garment_fit.cpp src/strain.cpp)
add_library(vfit::fit ALIAS vfit_fit)
target_include_directories(vfit_fit PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(vfit_fit PROPERTIES EXPORT_NAME fit)
target_link_libraries(vfit_fit PUBLIC vfit::body vfit::refine PRIVATE CGAL::CGAL $<BUILD_INTERFACE:vfit_warnings>)
