# viscol_continuum: deal.II solvers (depth-averaged, 2-D mu(I)). Never includes dem/.
file(GLOB_RECURSE CONTINUUM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(viscol_continuum STATIC ${CONTINUUM_SOURCES})
target_include_directories(viscol_continuum PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(viscol_continuum PUBLIC viscol_coupling ${VTK_LIBRARIES})
target_link_libraries(viscol_continuum PUBLIC viscol_dealii)
viscol_target_defaults(viscol_continuum)
