# The `vfit` command line.
add_executable(vfit main.cpp body_output.cpp cmd_body.cpp cmd_bodies.cpp cmd_pattern.cpp cmd_sim.cpp cmd_drape.cpp)
target_link_libraries(vfit PRIVATE vfit::body vfit::patterns vfit::sim vfit::render CLI11::CLI11 vfit_warnings)
