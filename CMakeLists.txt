# viscol: DEM -> rheology -> continuum for dense granular-fluid flows.
cmake_minimum_required(VERSION 3.16)

# deal.II must be found before project() so that it can set the compiler (BRIEF section 7).
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

project(viscol VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Release | Debug | RelWithDebInfo | Sanitize" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Release is -O3; "Sanitize" adds AddressSanitizer and UBSan on top of -O1 -g.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_SANITIZE "-O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer")
set(CMAKE_EXE_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined")
set(CMAKE_SHARED_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined")
option(VISCOL_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
if(VISCOL_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=native" VISCOL_HAS_MARCH_NATIVE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(MPI REQUIRED COMPONENTS C CXX)
# One HDF5: the OpenMPI build that deal.II links (BRIEF section 7).
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "viscol needs the OpenMPI HDF5 that deal.II links (libhdf5-openmpi-dev)")
endif()
find_package(VTK REQUIRED COMPONENTS IOXML CommonCore CommonDataModel)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)

# deal.II as an interface target, without deal.II's own "-g -O2" (they would override -O3 and
# slow the build): include directories as SYSTEM, the library of the matching flavour, defines.
include(${DEAL_II_TARGET_CONFIG})
add_library(viscol_dealii INTERFACE)
target_include_directories(viscol_dealii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  target_link_libraries(viscol_dealii INTERFACE ${DEAL_II_TARGET_DEBUG})
  target_compile_definitions(viscol_dealii INTERFACE ${DEAL_II_USER_DEFINITIONS} DEBUG)
else()
  target_link_libraries(viscol_dealii INTERFACE ${DEAL_II_TARGET_RELEASE})
  target_compile_definitions(viscol_dealii INTERFACE ${DEAL_II_USER_DEFINITIONS})
endif()

# Provenance: the git revision is baked in at configure time and refreshed on every build.
add_custom_target(viscol_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/viscol_revision.h
          -P ${CMAKE_SOURCE_DIR}/cmake/revision.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/viscol_revision.h)

# Flags shared by every viscol target (not by deal.II-set-up targets' own flags).
function(viscol_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(VISCOL_HAS_MARCH_NATIVE AND CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()

add_subdirectory(coupling)
add_subdirectory(dem)
add_subdirectory(continuum)
add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)
