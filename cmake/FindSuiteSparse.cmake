# Debian's SuiteSparse 5 ships no CMake package: find KLU, UMFPACK and CHOLMOD by hand and
# expose them as imported targets SuiteSparse::klu, ::umfpack, ::cholmod.
find_path(SuiteSparse_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse)
set(_ss_components klu umfpack cholmod amd colamd btf suitesparseconfig)
set(_ss_libs)
foreach(_c IN LISTS _ss_components)
  find_library(SuiteSparse_${_c}_LIBRARY NAMES ${_c})
  list(APPEND _ss_libs SuiteSparse_${_c}_LIBRARY)
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparse REQUIRED_VARS SuiteSparse_INCLUDE_DIR ${_ss_libs})
if(SuiteSparse_FOUND)
  foreach(_c IN LISTS _ss_components)
    if(NOT TARGET SuiteSparse::${_c})
      add_library(SuiteSparse::${_c} UNKNOWN IMPORTED)
      set_target_properties(SuiteSparse::${_c} PROPERTIES
        IMPORTED_LOCATION "${SuiteSparse_${_c}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}")
    endif()
  endforeach()
  set_property(TARGET SuiteSparse::klu APPEND PROPERTY INTERFACE_LINK_LIBRARIES
               SuiteSparse::amd SuiteSparse::colamd SuiteSparse::btf SuiteSparse::suitesparseconfig)
endif()
mark_as_advanced(SuiteSparse_INCLUDE_DIR)
