# viscol_dem: particles, contact kernels, neighbour lists, integrator, scenes. No deal.II.
file(GLOB_RECURSE DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(viscol_dem STATIC ${DEM_SOURCES})
target_include_directories(viscol_dem PUBLIC ${CMAKE_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(viscol_dem PUBLIC viscol_coupling Eigen3::Eigen OpenMP::OpenMP_CXX
                      ${HDF5_C_LIBRARIES} MPI::MPI_C ${VTK_LIBRARIES})
viscol_target_defaults(viscol_dem)
# sqrt/log without errno: the compiler may then share and vectorise them (results unchanged for
# valid arguments; a NaN is still caught by the blow-up checks).
target_compile_options(viscol_dem PRIVATE -fno-math-errno)
# The batched dry and lubricated near pair kernels fuse multiply-adds explicitly (std::fma) where
# the per-row kernel's are fused, and nowhere else, so that both round alike
# (dem/dry_pair_batch.h, dem/lubricated_pair_batch.h).
set_source_files_properties(dry_pair_batch.cc lubricated_pair_batch.cc PROPERTIES COMPILE_OPTIONS
                            -ffp-contract=off)
