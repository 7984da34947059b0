# Shared build settings for every MedialGrasp package. Installed with medial_grasp_interfaces and
# included by its config, so every package (in the superbuild or through colcon) calls the same
# medial_grasp_configure_target().
include_guard(GLOBAL)

# Shared by default, also when a caller replaces colcon_defaults.yaml's cmake-args: static
# component libraries would export CGAL's private link to consumers.
option(BUILD_SHARED_LIBS "Build the MedialGrasp libraries shared" ON)

set(MEDIAL_GRASP_SANITIZE "" CACHE STRING
    "Comma-separated sanitizers for the project's own code, e.g. address,undefined (empty: none)")
set(MEDIAL_GRASP_SANITIZE_IGNORELIST "" CACHE FILEPATH
    "clang -fsanitize-ignorelist file for third-party headers (test/sanitizers/ubsan_ignorelist.txt)")
option(MEDIAL_GRASP_FUZZ
       "Build the libFuzzer targets of test/fuzz (clang; use with MEDIAL_GRASP_SANITIZE=address,undefined)" OFF)
option(MEDIAL_GRASP_WARNINGS_AS_ERRORS "Treat compiler warnings in the project's own code as errors" ON)

# medial_grasp_configure_target(<target>): C++17, -Wall -Wextra -Wpedantic (errors by default),
# and the sanitizers of MEDIAL_GRASP_SANITIZE.
function(medial_grasp_configure_target target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
    if(MEDIAL_GRASP_WARNINGS_AS_ERRORS)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
    if(MEDIAL_GRASP_SANITIZE)
      target_compile_options(${target} PRIVATE -fsanitize=${MEDIAL_GRASP_SANITIZE} -fno-omit-frame-pointer
                                               -fno-sanitize-recover=undefined)
      target_link_options(${target} PUBLIC -fsanitize=${MEDIAL_GRASP_SANITIZE})
      # Eigen's EIGEN_STRONG_INLINE is a plain `inline` on gcc and clang; with a sanitizer check in
      # every accessor the inliner leaves Eigen's tiny evaluators out of line (and shared libraries
      # then call the first DSO's copy through the PLT). Forced inline, the checks stay and the
      # sanitized simulation runs 5.5x faster (measured: salt can at 3 cm, 160 candidates,
      # 16.9 -> 3.1 CPU-s at -O1; test/sanitizers/README.md).
      target_compile_definitions(${target} PRIVATE EIGEN_STRONG_INLINE=EIGEN_ALWAYS_INLINE)
      if(MEDIAL_GRASP_SANITIZE_IGNORELIST AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
        # A copy named by the list's digest: a changed list changes the command line, so make and
        # ccache rebuild (ccache 4.7 hashes neither the contents of -fsanitize-ignorelist files nor,
        # in its preprocessor mode, -D flags: both measured to give stale hits). CMake re-runs when
        # the list changes.
        file(MD5 "${MEDIAL_GRASP_SANITIZE_IGNORELIST}" _ignorelist_md5)
        set(_ignorelist_copy "${CMAKE_BINARY_DIR}/sanitizer_ignorelist_${_ignorelist_md5}.txt")
        if(NOT EXISTS "${_ignorelist_copy}")
          configure_file("${MEDIAL_GRASP_SANITIZE_IGNORELIST}" "${_ignorelist_copy}" COPYONLY)
        endif()
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${MEDIAL_GRASP_SANITIZE_IGNORELIST}")
        target_compile_options(${target} PRIVATE -fsanitize-ignorelist=${_ignorelist_copy})
      endif()
    endif()
    # Coverage feedback for libFuzzer from the project's own code (the runtime comes with the
    # fuzz targets; other executables get the sanitizer runtime's no-op callbacks).
    if(MEDIAL_GRASP_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
    endif()
  endif()
endfunction()

# medial_grasp_install_package(<package> <part> TARGETS <t>...): installs the targets under the
# namespace <package>::, the headers of include/medial_grasp/<part>/ and <package>Config.cmake that
# finds the DEPENDENCIES listed.
function(medial_grasp_install_package package part)
  cmake_parse_arguments(ARG "" "" "TARGETS;DEPENDENCIES;EXTRA_CONFIG" ${ARGN})
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  if(ARG_TARGETS)
    install(TARGETS ${ARG_TARGETS} EXPORT ${package}Targets
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
            INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    install(EXPORT ${package}Targets NAMESPACE ${package}::
            DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/${package})
  endif()
  if(part)
    install(DIRECTORY ${MEDIAL_GRASP_INCLUDE_ROOT}/medial_grasp/${part}
            DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/medial_grasp)
  endif()
  set(config_text "include(CMakeFindDependencyMacro)\n")
  foreach(dep IN LISTS ARG_DEPENDENCIES)
    string(APPEND config_text "find_dependency(${dep})\n")
  endforeach()
  foreach(extra IN LISTS ARG_EXTRA_CONFIG)
    string(APPEND config_text "include(\"\${CMAKE_CURRENT_LIST_DIR}/${extra}\")\n")
  endforeach()
  if(ARG_TARGETS)
    string(APPEND config_text "include(\"\${CMAKE_CURRENT_LIST_DIR}/${package}Targets.cmake\")\n")
  endif()
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${package}Config.cmake "${config_text}")
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/${package}ConfigVersion.cmake
                                   VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${package}Config.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/${package}ConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/${package})
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/package.xml DESTINATION share/${package})
endfunction()
