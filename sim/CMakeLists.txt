# vfit::sim — the implicit mass-spring cloth simulator: fabric presets, energies, cloth model,
# colliders (CGAL AABB tree), integrators (solves by vfit::linalg), placement, sewing and draping.
add_library(vfit_sim
  src/block_sparsity.cpp
  src/cantilever.cpp
  src/body_point_search.cpp
  src/cloth_model.cpp
  src/cloth_sim.cpp
  src/cloth_stepper.cpp
  src/collider.cpp
  src/continuation.cpp
  src/energies.cpp
  src/drape.cpp
  src/drape_coefficient.cpp
  src/fabric.cpp
  src/garment.cpp
  src/garment_upsampling.cpp
  src/incline.cpp
  src/placement.cpp
  src/projective_sim.cpp
  src/scene.cpp
  src/self_contact.cpp
  src/self_intersections.cpp
  src/sewn_model.cpp
  src/sim_loop.cpp
  src/static_equilibrium.cpp
  src/untangle.cpp
  src/welding.cpp)
add_library(vfit::sim ALIAS vfit_sim)
target_include_directories(vfit_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(vfit_sim PROPERTIES EXPORT_NAME sim)
target_link_libraries(vfit_sim PUBLIC vfit::core vfit::linalg vfit::patterns PRIVATE CGAL::CGAL TBB::tbb $<BUILD_INTERFACE:vfit_warnings>)
