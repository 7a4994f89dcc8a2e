# GoogleTest suites mirror the source tree: every folder tests/<room>[/<part>] with .cc files
# becomes one executable test_<room>[_<part>], linked against the libraries its room needs.
include(GoogleTest)
function(viscol_test_dir dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cc)
  if(NOT sources)
    return()
  endif()
  string(REPLACE "/" "_" name ${dir})
  set(target test_${name})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    VISCOL_BINARY="$<TARGET_FILE:viscol>" VISCOL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  viscol_target_defaults(${target})
  add_dependencies(${target} viscol)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endfunction()

viscol_test_dir(coupling viscol_coupling)
viscol_test_dir(coupling/rheology viscol_coupling)
viscol_test_dir(coupling/collapse viscol_coupling)
viscol_test_dir(dem viscol_dem)
viscol_test_dir(dem/collapse viscol_dem)
viscol_test_dir(continuum/depth_averaged viscol_continuum)
viscol_test_dir(continuum/mu_i_2d viscol_continuum)
viscol_test_dir(apps viscol_app)
