# FindCHOLMOD
# -----------
# Finds SuiteSparse CHOLMOD as Debian packages it (libsuitesparse-dev), which ships headers in
# /usr/include/suitesparse and no CMake package configuration.
#
# Provides the imported target CHOLMOD::CHOLMOD and the variables CHOLMOD_FOUND,
# CHOLMOD_INCLUDE_DIR, CHOLMOD_LIBRARY, CHOLMOD_VERSION.

find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY NAMES cholmod)
find_library(SUITESPARSE_CONFIG_LIBRARY NAMES suitesparseconfig)
foreach(_dep amd camd colamd ccolamd)
  string(TOUPPER ${_dep} _DEP)
  find_library(${_DEP}_LIBRARY NAMES ${_dep})
endforeach()

if(CHOLMOD_INCLUDE_DIR AND EXISTS "${CHOLMOD_INCLUDE_DIR}/cholmod_core.h")
  file(STRINGS "${CHOLMOD_INCLUDE_DIR}/cholmod_core.h" _ver REGEX "#define CHOLMOD_(MAIN|SUB)_VERSION +[0-9]+")
  string(REGEX REPLACE ".*MAIN_VERSION +([0-9]+).*" "\\1" _maj "${_ver}")
  string(REGEX REPLACE ".*SUB_VERSION +([0-9]+).*" "\\1" _min "${_ver}")
  set(CHOLMOD_VERSION "${_maj}.${_min}")
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CHOLMOD
  REQUIRED_VARS CHOLMOD_LIBRARY CHOLMOD_INCLUDE_DIR SUITESPARSE_CONFIG_LIBRARY
  VERSION_VAR CHOLMOD_VERSION)

if(CHOLMOD_FOUND AND NOT TARGET CHOLMOD::CHOLMOD)
  add_library(CHOLMOD::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(CHOLMOD::CHOLMOD PROPERTIES
    IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}")
  set(_links ${SUITESPARSE_CONFIG_LIBRARY})
  foreach(_l AMD_LIBRARY CAMD_LIBRARY COLAMD_LIBRARY CCOLAMD_LIBRARY)
    if(${_l})
      list(APPEND _links ${${_l}})
    endif()
  endforeach()
  set_property(TARGET CHOLMOD::CHOLMOD PROPERTY INTERFACE_LINK_LIBRARIES "${_links}")
endif()
mark_as_advanced(CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY SUITESPARSE_CONFIG_LIBRARY)
