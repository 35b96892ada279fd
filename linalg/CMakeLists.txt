# vfit::linalg — the one sparse SPD solver (CHOLMOD supernodal or simplicial Cholesky, PCG,
# PCG preconditioned by a lagged factorisation): analysed once per pattern, factorised, solved,
# with a status. Used by both integrators (sim) and the penetration removal (refine).
add_library(vfit_linalg src/spd_solver.cpp src/openmp_regions.cpp)
add_library(vfit::linalg ALIAS vfit_linalg)
target_include_directories(vfit_linalg PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(vfit_linalg PROPERTIES EXPORT_NAME linalg)
target_link_libraries(vfit_linalg PUBLIC vfit::core Eigen3::Eigen PRIVATE CHOLMOD::CHOLMOD $<BUILD_INTERFACE:vfit_warnings>)
# CHOLMOD's OpenMP regions run in the calling thread (openmp_regions.hpp): every program that links
# vfit::linalg takes vfit's GOMP_parallel from the archive, and the linker exports it to libcholmod.
target_link_options(vfit_linalg INTERFACE "LINKER:--undefined=GOMP_parallel")
