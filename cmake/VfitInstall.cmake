# `cmake --install build [--prefix P]`: the libraries (static), their headers, the vfit binary, the
# shipped data and patterns (share/vfit), and a CMake package: find_package(vfit) gives vfit::core,
# vfit::body, … vfit::pipeline with their dependencies found, and vfit_DATA_DIR / vfit_PATTERN_DIR
# (relative to the installed prefix).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(VFIT_MODULES core linalg render body patterns sim learn refine fit pipeline)
set(_targets)
foreach(m IN LISTS VFIT_MODULES)
  list(APPEND _targets vfit_${m})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${m}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(TARGETS ${_targets} EXPORT vfitTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS vfit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vfit/data)
install(FILES ${PROJECT_SOURCE_DIR}/patterns/tshirt.json ${PROJECT_SOURCE_DIR}/patterns/dress.json
              ${PROJECT_SOURCE_DIR}/patterns/FORMAT.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/vfit/patterns)

set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/vfit)
install(EXPORT vfitTargets NAMESPACE vfit:: DESTINATION ${_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/vfitConfig.cmake.in ${PROJECT_BINARY_DIR}/vfitConfig.cmake
                              INSTALL_DESTINATION ${_cmake_dir}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vfitConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vfitConfig.cmake ${PROJECT_BINARY_DIR}/vfitConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindCHOLMOD.cmake
        DESTINATION ${_cmake_dir})
