# vfit::learn — PCA of shapes, the single-hidden-layer MLP, standardisation and the rule file.
# Depends on core only (never on sim).
add_library(vfit_learn src/mlp.cpp src/pca.cpp src/rule.cpp src/standardizer.cpp)
add_library(vfit::learn ALIAS vfit_learn)
target_include_directories(vfit_learn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfit_learn PUBLIC vfit::core PRIVATE vfit_warnings)
