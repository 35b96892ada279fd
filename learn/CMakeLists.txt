# vfit::learn — PCA of shapes, the single-hidden-layer MLP, standardisation and the rule file.
# Depends on core only (never on sim).
add_library(vfit_learn src/mlp.cpp src/pca.cpp src/rule.cpp src/standardizer.cpp)
add_library(vfit::learn ALIAS vfit_learn)
target_include_directories(vfit_learn PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(vfit_learn PROPERTIES EXPORT_NAME learn)
target_link_libraries(vfit_learn PUBLIC vfit::core PRIVATE $<BUILD_INTERFACE:vfit_warnings>)
