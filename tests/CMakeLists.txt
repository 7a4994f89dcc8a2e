# GoogleTest suites mirror the source tree: every folder tests/<room>[/<part>] with .cc files
# becomes one executable test_<room>[_<part>], linked against the libraries its room needs.
include(GoogleTest)
# The MPI launcher for tests that run the viscol binary on several ranks (empty: those skip).
if(MPIEXEC_EXECUTABLE)
  set(VISCOL_MPIEXEC "${MPIEXEC_EXECUTABLE}")
else()
  find_program(VISCOL_MPIEXEC NAMES mpiexec mpirun)
  if(NOT VISCOL_MPIEXEC)
    set(VISCOL_MPIEXEC "")
  endif()
endif()
option(VISCOL_TESTS_BUILD_BINARY "Every test target also builds the viscol executable" ON)

# Test tiers, as ctest labels (ctest -L <label>); every test has exactly one:
#   validation   slow physics checks: the paper's granite cells, long shear cells, the DEM column
#                collapse, continuum heaps and collapses run to rest
#   integration  runs of the viscol executable (commands, checkpoint and restart, MPI, plots by
#                the Python scripts) and whole runs checked for their reports
#   unit         everything else: one component in process, about a second or less each
# The lists are GoogleTest filters (Suite.Test, * wildcards); a test in neither list is a unit test.
set(VISCOL_VALIDATION_TESTS
  PaperGranite.*
  ShearCell.LubricatedCellSplitsTheWallStress
  ShearCell.TinyDryCellIsSteadyAndServoHolds
  ShearCell.RampedStartKeepsAnIc1BedDenseAndOnTheMovingWall
  ShearCell.DragFollowsTheGapAndChangesTheLubricatedCell
  ColumnCollapse.SmallLubricatedColumnRunsToRest
  CollapseStrictRest.*
  MuI2dHeap.*
  MuI2dCollapse.DefaultColumnKeepsItsVolume
  MuI2dCollapse.IterativeFlowSolverGivesTheDirectAnswer
  MuI2dMesh.SillOnTheBedShortensTheRunout
  MuI2dMesh.RectangleFromFileGivesTheGeneratedCollapse)
set(VISCOL_INTEGRATION_TESTS
  Cli.*
  CalibrateCommand.*
  CalibrateSweep.*
  CalibrateTargets.*
  CollapseDem.*
  CollapseDepthAveraged.*
  CollapseRange.*
  CollapseUncertainty.*
  DepthAveragedCheckpoint.*
  MuI2dCheckpoint.*
  MuI2dMpi.*
  MuI2dRange.*
  CheckpointRestart.*
  ShearCellCommand.*
  Bench.*
  StabilityMap.BenchTargetWritesTheMap
  CalibrationPlots.*)
list(JOIN VISCOL_VALIDATION_TESTS ":" viscol_validation_filter)
list(JOIN VISCOL_INTEGRATION_TESTS ":" viscol_integration_filter)
# Disjoint by construction: integration leaves out validation, unit leaves out both.
set(viscol_tier_filters
  validation "${viscol_validation_filter}"
  integration "${viscol_integration_filter}-${viscol_validation_filter}"
  unit "-${viscol_integration_filter}:${viscol_validation_filter}")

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
    VISCOL_BINARY="$<TARGET_FILE:viscol>" VISCOL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    VISCOL_MPIEXEC="${VISCOL_MPIEXEC}")
  viscol_target_defaults(${target})
  if(VISCOL_TESTS_BUILD_BINARY)
    add_dependencies(${target} viscol)  # tests may run the executable (VISCOL_BINARY)
  endif()
  # One discovery per tier, each with its filter and label.
  set(tiers ${viscol_tier_filters})
  while(tiers)
    list(POP_FRONT tiers tier filter)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 TEST_FILTER "${filter}"
      TEST_LIST ${target}_${tier}_tests
      PROPERTIES LABELS ${tier} ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endwhile()
endfunction()

viscol_test_dir(coupling viscol_coupling)
viscol_test_dir(coupling/rheology viscol_coupling)
viscol_test_dir(coupling/collapse viscol_coupling)
viscol_test_dir(coupling/calibration viscol_coupling)
viscol_test_dir(dem viscol_dem)
viscol_test_dir(dem/shear_cell viscol_dem)
viscol_test_dir(dem/collapse viscol_dem)
viscol_test_dir(continuum/depth_averaged viscol_continuum)
viscol_test_dir(continuum/mu_i_2d viscol_continuum)
viscol_test_dir(apps viscol_app)
viscol_test_dir(dem/checkpoint viscol_dem)
viscol_test_dir(dem/readers viscol_dem)
