# viscol_coupling: shared value types (parameters, outputs, rheology laws, collapse metrics).
# Public headers are free of deal.II; the implementation of Parameters uses ParameterHandler.
file(GLOB_RECURSE COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(viscol_coupling STATIC ${COUPLING_SOURCES})
add_dependencies(viscol_coupling viscol_revision)
target_include_directories(viscol_coupling PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(viscol_coupling PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_include_directories(viscol_coupling PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(viscol_coupling PRIVATE viscol_dealii ${HDF5_C_LIBRARIES})
viscol_target_defaults(viscol_coupling)
# calibration/plots.cc runs scripts/plots/calibration_plots.py: from the source tree, or installed.
include(GNUInstallDirs)
target_compile_definitions(viscol_coupling PRIVATE VISCOL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  VISCOL_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/viscol")
install(DIRECTORY ${CMAKE_SOURCE_DIR}/scripts/plots/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/viscol/scripts/plots FILES_MATCHING PATTERN "*.py")
# plots/settling_plots.py imports the frame metrics of scripts/surface_metrics.py (one level up).
install(FILES ${CMAKE_SOURCE_DIR}/scripts/surface_metrics.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/viscol/scripts)
