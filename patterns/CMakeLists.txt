# vfit::patterns — the sewing-pattern model (format in FORMAT.md), validation, CGAL panel
# meshing with seam-matched boundaries, SVG drawing. The garment catalogue (tshirt.json,
# dress.json, drafted by draft.py) lives beside it.
add_library(vfit_patterns src/pattern.cpp src/panel_mesh.cpp src/pattern_svg.cpp)
add_library(vfit::patterns ALIAS vfit_patterns)
target_include_directories(vfit_patterns PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(vfit_patterns PROPERTIES EXPORT_NAME patterns)
target_link_libraries(vfit_patterns PUBLIC vfit::core PRIVATE CGAL::CGAL $<BUILD_INTERFACE:vfit_warnings>)
