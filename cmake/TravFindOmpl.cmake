# trav_find_ompl(): finds OMPL >= 1.5 (any major version: OMPL's own version file says SameMajorVersion, which
# would make find_package(ompl 1.5) reject 2.x and silently take another installation). Used by trav's build
# and by the installed travConfig.cmake, so both accept and reject the same OMPLs.
#
# Sets TRAV_OMPL_FOUND (TRUE/FALSE) and TRAV_OMPL_MESSAGE (why not, or what was found), and leaves OMPL's
# variables (OMPL_INCLUDE_DIRS, OMPL_LIBRARIES, OMPL_VERSION, ompl_DIR) in the caller's scope.
# An OMPL the user names -- ompl_DIR, or an omplConfig.cmake under a CMAKE_PREFIX_PATH entry -- must be the one
# found: when it is rejected or missing, TRAV_OMPL_FOUND is FALSE instead of falling back to another OMPL.
set(TRAV_OMPL_MINIMUM_VERSION 1.5)

macro(trav_find_ompl)
  set(TRAV_OMPL_FOUND FALSE)
  set(TRAV_OMPL_MESSAGE "")
  # What the user named, before find_package overwrites ompl_DIR.
  set(_trav_ompl_named "")
  # (An ompl_DIR that an earlier run of this macro found is a cache entry, not a choice: a CMAKE_PREFIX_PATH
  # given on a later configure still wins over it.)
  if(ompl_DIR AND NOT ompl_DIR MATCHES "-NOTFOUND$" AND NOT ompl_DIR STREQUAL TRAV_OMPL_FOUND_DIR)
    set(_trav_ompl_named "${ompl_DIR}")
  else()
    set(_trav_ompl_prefixes ${CMAKE_PREFIX_PATH} $ENV{CMAKE_PREFIX_PATH})
    string(REPLACE ":" ";" _trav_ompl_prefixes "${_trav_ompl_prefixes}")
    foreach(_trav_ompl_prefix IN LISTS _trav_ompl_prefixes)
      file(GLOB _trav_ompl_configs
        "${_trav_ompl_prefix}/omplConfig.cmake"
        "${_trav_ompl_prefix}/share/ompl*/cmake/omplConfig.cmake"
        "${_trav_ompl_prefix}/share/ompl*/omplConfig.cmake"
        "${_trav_ompl_prefix}/lib*/cmake/ompl*/omplConfig.cmake"
        "${_trav_ompl_prefix}/lib/*/cmake/ompl*/omplConfig.cmake")
      if(_trav_ompl_configs)
        list(GET _trav_ompl_configs 0 _trav_ompl_config)
        get_filename_component(_trav_ompl_named "${_trav_ompl_config}" DIRECTORY)
        if(ompl_DIR AND NOT ompl_DIR STREQUAL _trav_ompl_named)
          unset(ompl_DIR CACHE)
          unset(ompl_DIR)
        endif()
        break()
      endif()
    endforeach()
  endif()

  find_package(ompl CONFIG QUIET)
  if(NOT ompl_FOUND)
    if(_trav_ompl_named)
      set(TRAV_OMPL_MESSAGE "no usable OMPL package at ${_trav_ompl_named} (named by ompl_DIR or CMAKE_PREFIX_PATH)")
    else()
      set(TRAV_OMPL_MESSAGE "OMPL >= ${TRAV_OMPL_MINIMUM_VERSION} not found: install libompl-dev (scripts/install-deps.sh) or set CMAKE_PREFIX_PATH to its prefix")
    endif()
  else()
    # OMPL 1.5's config sets OMPL_VERSION; find_package sets ompl_VERSION from the version file.
    set(_trav_ompl_version "${OMPL_VERSION}")
    if(NOT _trav_ompl_version)
      set(_trav_ompl_version "${ompl_VERSION}")
    endif()
    get_filename_component(_trav_ompl_found_real "${ompl_DIR}" REALPATH)
    if(_trav_ompl_named)
      get_filename_component(_trav_ompl_named_real "${_trav_ompl_named}" REALPATH)
    endif()
    if(_trav_ompl_named AND NOT _trav_ompl_found_real STREQUAL _trav_ompl_named_real)
      set(TRAV_OMPL_MESSAGE "the OMPL named at ${_trav_ompl_named} was not used: CMake found ${ompl_DIR} instead")
    elseif(NOT _trav_ompl_version OR _trav_ompl_version VERSION_LESS TRAV_OMPL_MINIMUM_VERSION)
      set(TRAV_OMPL_MESSAGE "OMPL '${_trav_ompl_version}' at ${ompl_DIR} is older than the ${TRAV_OMPL_MINIMUM_VERSION} trav needs")
    else()
      set(TRAV_OMPL_FOUND TRUE)
      set(TRAV_OMPL_FOUND_DIR "${ompl_DIR}" CACHE INTERNAL "The OMPL package trav_find_ompl() found last")
      set(OMPL_VERSION "${_trav_ompl_version}")
      set(TRAV_OMPL_MESSAGE "OMPL ${_trav_ompl_version} from ${ompl_DIR}")
    endif()
  endif()
endmacro()
