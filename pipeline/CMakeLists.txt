# vfit::pipeline — the stages that join the modules: training drapes at scale (body + sim), rule
# training and its baselines (learn), Table 1 metrics. Depends on body, sim, learn.
add_library(vfit_pipeline src/drape_dataset.cpp src/evaluate.cpp src/fit_sizes.cpp src/metrics.cpp src/table1.cpp src/train_rule.cpp src/upsample.cpp)
add_library(vfit::pipeline ALIAS vfit_pipeline)
target_include_directories(vfit_pipeline PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(vfit_pipeline PROPERTIES EXPORT_NAME pipeline)
target_link_libraries(vfit_pipeline PUBLIC vfit::body vfit::sim vfit::learn vfit::refine vfit::fit PRIVATE TBB::tbb $<BUILD_INTERFACE:vfit_warnings>)
