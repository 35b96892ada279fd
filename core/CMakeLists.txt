# vfit::core — mesh value type, geometry helpers, mesh I/O (assimp), atomic files, sidecars,
# progress bars. Depends on nothing else in vfit.
# The git revision (with "-dirty") is written at every build, not at configure time.
set(VFIT_REVISION_HEADER ${CMAKE_BINARY_DIR}/generated/vfit_revision.h)
add_custom_target(vfit_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${VFIT_REVISION_HEADER} -P ${CMAKE_SOURCE_DIR}/cmake/VfitRevision.cmake
  BYPRODUCTS ${VFIT_REVISION_HEADER}
  COMMENT "git revision"
  VERBATIM)

add_library(vfit_core
  src/atomic_file.cpp
  src/blas_threads.cpp
  src/body_shape.cpp
  src/folder_lock.cpp
  src/garment_rest.cpp
  src/hash.cpp
  src/json_fields.cpp
  src/mesh.cpp
  src/mesh_io.cpp
  src/npy.cpp
  src/points_under_cloth.cpp
  src/paths.cpp
  src/progress.cpp
  src/revision.cpp
  src/sidecar.cpp)
add_dependencies(vfit_core vfit_revision)
set_source_files_properties(src/revision.cpp PROPERTIES OBJECT_DEPENDS ${VFIT_REVISION_HEADER})
add_library(vfit::core ALIAS vfit_core)
target_include_directories(vfit_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(vfit_core PROPERTIES EXPORT_NAME core)
target_link_libraries(vfit_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS} PRIVATE assimp::assimp xtensor $<BUILD_INTERFACE:vfit_warnings>)
target_compile_definitions(vfit_core PRIVATE
  VFIT_DEFAULT_DATA_DIR="${VFIT_DATA_DIR}"
  VFIT_DEFAULT_PATTERN_DIR="${VFIT_PATTERN_DIR}"
  VFIT_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}"
  VFIT_VERSION="${PROJECT_VERSION}")
target_include_directories(vfit_core PRIVATE ${CMAKE_BINARY_DIR}/generated)
