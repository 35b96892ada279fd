# The `vfit` command line.
add_executable(vfit main.cpp body_output.cpp validators.cpp cmd_body.cpp cmd_bodies.cpp cmd_pattern.cpp cmd_sim.cpp cmd_drape.cpp
  cmd_dataset.cpp cmd_train.cpp cmd_predict.cpp cmd_refine.cpp cmd_table1.cpp cmd_fit.cpp cmd_serve.cpp)
target_link_libraries(vfit PRIVATE vfit::body vfit::patterns vfit::sim vfit::learn vfit::pipeline vfit::refine vfit::fit vfit::render CLI11::CLI11 vfit_warnings)
# cpp-httplib (Debian libcpp-httplib-dev: a compiled library with a pkg-config file, no CMake package)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(vfit PRIVATE PkgConfig::HTTPLIB)
