# vfit::fit — the fit report: body regions' ease, the garment's strain against its pattern, contact
# pressure, lengths, labels and the recommended size. Depends on core, body, refine (proximity).
add_library(vfit_fit src/body_curvature.cpp src/fit_body.cpp src/fit_labels.cpp src/fit_report.cpp src/garment_fit.cpp src/strain.cpp)
add_library(vfit::fit ALIAS vfit_fit)
target_include_directories(vfit_fit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfit_fit PUBLIC vfit::body vfit::refine PRIVATE CGAL::CGAL vfit_warnings)
