# A tiny project that uses an installed vfit (tests/install/test_install.sh builds it against a
# fresh prefix): find_package(vfit) and link the libraries it needs.
cmake_minimum_required(VERSION 3.25)
project(vfit_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(vfit 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vfit::body vfit::sim vfit::fit)
target_compile_definitions(consumer PRIVATE VFIT_DATA="${vfit_DATA_DIR}" VFIT_PATTERNS="${vfit_PATTERN_DIR}")
