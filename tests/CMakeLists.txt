# GoogleTest suites mirror the source tree: tests/<room>/*.cc -> one executable per room.
include(GoogleTest)
function(viscol_test_room room)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/*.cc)
  if(NOT sources)
    return()
  endif()
  set(target test_${room})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    VISCOL_BINARY="$<TARGET_FILE:viscol>" VISCOL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  viscol_target_defaults(${target})
  add_dependencies(${target} viscol)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endfunction()

viscol_test_room(coupling viscol_coupling)
viscol_test_room(dem viscol_dem)
viscol_test_room(continuum viscol_continuum)
viscol_test_room(apps viscol_app)
