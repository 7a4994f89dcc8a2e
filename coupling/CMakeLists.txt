# viscol_coupling: shared value types (parameters, outputs, rheology laws, collapse metrics).
# Public headers are free of deal.II; the implementation of Parameters uses ParameterHandler.
file(GLOB_RECURSE COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(viscol_coupling STATIC ${COUPLING_SOURCES})
add_dependencies(viscol_coupling viscol_revision)
target_include_directories(viscol_coupling PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(viscol_coupling PRIVATE VISCOL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(viscol_coupling PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_link_libraries(viscol_coupling PRIVATE viscol_dealii)
viscol_target_defaults(viscol_coupling)
