# vfit::render — headless shaded rendering (OSMesa), PNG output, contact sheets. Depends on core.
add_library(vfit_render src/image.cpp src/renderer.cpp)
add_library(vfit::render ALIAS vfit_render)
target_include_directories(vfit_render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(vfit_render PROPERTIES EXPORT_NAME render)
target_include_directories(vfit_render SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(vfit_render PUBLIC vfit::core PRIVATE PkgConfig::OSMESA $<BUILD_INTERFACE:vfit_warnings>)
