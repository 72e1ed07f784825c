# Unit and verification tests: one executable per folder, discovered by CTest.
include(GoogleTest)
file(GLOB_RECURSE unit_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(talus_unit_tests ${unit_srcs})
target_link_libraries(talus_unit_tests PRIVATE talus_app GTest::gtest_main)
target_compile_definitions(talus_unit_tests PRIVATE TALUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# One thread per test process: ctest runs tests side by side, and threads that wait on each
# other's descheduled threads on an oversubscribed machine slow everything down many times over.
set(TALUS_TEST_ENV "OMP_NUM_THREADS=1")
gtest_discover_tests(talus_unit_tests PROPERTIES LABELS unit ENVIRONMENT ${TALUS_TEST_ENV}
                     DISCOVERY_TIMEOUT 60)
# The thread pool's tests once more under each wait policy (a waiting thread that only spins, and
# one that sleeps at once; the tests above run with the default, spin then sleep).
foreach(policy active passive)
  add_test(NAME unit.parallel.${policy}
           COMMAND talus_unit_tests --gtest_filter=Parallel.*:Friction.SweepsOnTwo*)
  set_tests_properties(unit.parallel.${policy} PROPERTIES LABELS unit
                       ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=${policy}")
endforeach()

file(GLOB_RECURSE verif_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/verification/*.cpp)
if(verif_srcs)
  add_executable(talus_verification_tests ${verif_srcs})
  target_link_libraries(talus_verification_tests PRIVATE talus_app GTest::gtest_main)
  target_compile_definitions(talus_verification_tests PRIVATE TALUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # One ctest test per suite: the tests of a suite share runs (a dam break is computed once per
  # process), so running each test in its own process would repeat them.
  foreach(suite DamBreak DamBreakRest Hydrostatic DamBreak3D SolidCollapse SolidRest Restart Failures)
    add_test(NAME verification.${suite}
             COMMAND talus_verification_tests --gtest_filter=${suite}.*)
    set_tests_properties(verification.${suite} PROPERTIES LABELS verification
                         ENVIRONMENT ${TALUS_TEST_ENV})
  endforeach()
endif()

# Every case in cases/ must pass `talus check` and run a few steps.
file(GLOB_RECURSE case_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cases/*.yaml)
foreach(cf ${case_files})
  file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR}/cases ${cf})
  string(REPLACE "/" "_" tname ${rel})
  add_test(NAME cli.check.${tname} COMMAND talus check ${cf})
  set_tests_properties(cli.check.${tname} PROPERTIES LABELS "cli;short" ENVIRONMENT ${TALUS_TEST_ENV})
  add_test(NAME cli.run.${tname}
           COMMAND talus run ${cf} --out ${CMAKE_BINARY_DIR}/test-out/${tname} --force
                   --max-steps 5 -q)
  set_tests_properties(cli.run.${tname} PROPERTIES LABELS "cli;short" ENVIRONMENT ${TALUS_TEST_ENV})
endforeach()

# Malformed case files (tests/cli/bad-cases/NAME.yaml, with the exit code and messages each must
# give in NAME.expect) and I/O failures of `talus run` / `talus check`.
add_test(NAME cli.bad_cases
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_bad_cases.sh $<TARGET_FILE:talus>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad-cases)
set_tests_properties(cli.bad_cases PROPERTIES LABELS "cli;short" ENVIRONMENT ${TALUS_TEST_ENV})
add_test(NAME cli.io_errors
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_io_errors.sh $<TARGET_FILE:talus>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cli/base-case.yaml)
set_tests_properties(cli.io_errors PROPERTIES LABELS "cli;short" ENVIRONMENT ${TALUS_TEST_ENV})
add_test(NAME cli.restart
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_restart.sh $<TARGET_FILE:talus>
                 ${CMAKE_SOURCE_DIR}/cases/hydrostatic/case.yaml)
set_tests_properties(cli.restart PROPERTIES LABELS "cli;short" ENVIRONMENT ${TALUS_TEST_ENV})
add_test(NAME cli.repose
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_repose.sh $<TARGET_FILE:talus>
                 ${CMAKE_SOURCE_DIR}/scripts/wedge_case.py)
set_tests_properties(cli.repose PROPERTIES LABELS "cli;short" ENVIRONMENT ${TALUS_TEST_ENV})
add_test(NAME cli.wedge_case
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_wedge_case.sh $<TARGET_FILE:talus>
                 ${CMAKE_SOURCE_DIR}/scripts/wedge_case.py)
set_tests_properties(cli.wedge_case PROPERTIES LABELS "cli;short" ENVIRONMENT ${TALUS_TEST_ENV})
add_test(NAME cli.numerical_failures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_numerical_failures.sh $<TARGET_FILE:talus>
                 ${CMAKE_SOURCE_DIR}/cases/paper/fluid2.yaml)
set_tests_properties(cli.numerical_failures PROPERTIES LABELS "cli;short"
                     ENVIRONMENT ${TALUS_TEST_ENV})

add_test(NAME cli.memory
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_memory.sh $<TARGET_FILE:talus>)
set_tests_properties(cli.memory PROPERTIES LABELS "cli;short" ENVIRONMENT ${TALUS_TEST_ENV})

# valgrind memcheck of a short case (the README's command), when valgrind is installed
# (`scripts/install-deps dev`): any memory error or definite leak fails the test (exit 1 from
# valgrind; talus itself exits 0).
find_program(VALGRIND_PROGRAM valgrind)
if(VALGRIND_PROGRAM)
  add_test(NAME memcheck.hydrostatic
           COMMAND ${VALGRIND_PROGRAM} --error-exitcode=1 --leak-check=full
                   --errors-for-leak-kinds=definite $<TARGET_FILE:talus> run
                   ${CMAKE_SOURCE_DIR}/cases/hydrostatic/case.yaml
                   --out ${CMAKE_BINARY_DIR}/test-out/memcheck --force --max-steps 3 -q -j 1)
  set_tests_properties(memcheck.hydrostatic PROPERTIES LABELS memcheck
                       ENVIRONMENT ${TALUS_TEST_ENV})
endif()
