# One GoogleTest executable per folder of tests/ (test_<folder>), so each part builds on its own.
find_package(GTest REQUIRED)
include(GoogleTest)
# Stock LAMMPS (Debian `lammps`, scripts/setup.sh) is the independent reference of tests/lammps. Not
# found: the path reads ...-NOTFOUND and those tests fail saying so (no silent skip).
find_program(FROTH_LAMMPS_EXECUTABLE NAMES lmp lmp_serial lmp_stable DOC "stock LAMMPS binary for tests/lammps")
file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  if(IS_DIRECTORY ${dir})
    get_filename_component(name ${dir} NAME)
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(sources)
      add_executable(test_${name} ${sources})
      target_link_libraries(test_${name} PRIVATE froth_engine froth_db froth_sweep GTest::gtest_main)
      target_compile_definitions(test_${name} PRIVATE
        FROTH_SOURCE_DIR="${CMAKE_SOURCE_DIR}" FROTH_BINARY="$<TARGET_FILE:froth>"
        FROTH_LAMMPS="${FROTH_LAMMPS_EXECUTABLE}")
      add_dependencies(test_${name} froth)
      if(name STREQUAL "slurm")
        # One process for all Slurm tests: its fixture starts one private cluster
        # (scripts/slurm-local.sh) in the build tree and stops it at the end.
        target_compile_definitions(test_slurm PRIVATE FROTH_SLURM_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/slurm-cluster")
        add_test(NAME slurm COMMAND test_slurm)
        set_tests_properties(slurm PROPERTIES TIMEOUT 400 RESOURCE_LOCK slurm_cluster ENVIRONMENT OMP_WAIT_POLICY=passive)
      else()
        # Sleeping OpenMP waits: busy-waiting threads collapse when tests share the 2 CI cores.
        gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT OMP_WAIT_POLICY=passive)
      endif()
    endif()
  endif()
endforeach()

# Reference tables checked by Python alone (no GoogleTest executable): the exact squeeze of two
# unequal bubbles and rigid spheres (issue 17) against an independent double-precision recomputation.
add_test(NAME ReferenceTables.UnequalSqueezeMatchesTheBisphericalSolve
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reference/check_unequal_bubbles.py)
set_tests_properties(ReferenceTables.UnequalSqueezeMatchesTheBisphericalSolve PROPERTIES TIMEOUT 60)
