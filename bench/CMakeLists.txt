# Micro-benchmarks (Google Benchmark), named BM_<Stage>_<What>. Figures are printed, never
# asserted: run them with `build/bench/bench_body` etc.
add_executable(bench_body bench_body.cpp)
target_link_libraries(bench_body PRIVATE vfit::body benchmark::benchmark vfit_warnings)
add_executable(bench_patterns bench_patterns.cpp)
target_link_libraries(bench_patterns PRIVATE vfit::patterns benchmark::benchmark vfit_warnings)
add_executable(bench_drape bench_drape.cpp)
target_link_libraries(bench_drape PRIVATE vfit::sim vfit::body vfit_warnings)
add_executable(bench_predict bench_predict.cpp)
target_link_libraries(bench_predict PRIVATE vfit::pipeline vfit::refine vfit_warnings)
add_executable(bench_sensitivity bench_sensitivity.cpp)
target_link_libraries(bench_sensitivity PRIVATE vfit::sim vfit::body CLI11::CLI11 TBB::tbb vfit_warnings)
add_executable(bench_sphere bench_sphere.cpp)
target_link_libraries(bench_sphere PRIVATE vfit::sim CLI11::CLI11 vfit_warnings)
