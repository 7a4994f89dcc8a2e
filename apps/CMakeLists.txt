# The viscol executable: one main, one file per subcommand, no physics.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cc)
list(REMOVE_ITEM APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
# Everything but main goes into a library so that tests can call the commands directly.
add_library(viscol_app STATIC ${APP_SOURCES})
target_link_libraries(viscol_app PUBLIC viscol_dem viscol_continuum viscol_coupling OpenMP::OpenMP_CXX)
target_include_directories(viscol_app PUBLIC ${CMAKE_SOURCE_DIR})
viscol_target_defaults(viscol_app)

add_executable(viscol main.cc)
target_link_libraries(viscol PRIVATE viscol_app)
viscol_target_defaults(viscol)
install(TARGETS viscol RUNTIME DESTINATION bin)
