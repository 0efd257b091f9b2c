# Tests, labelled per DESIGN.md: unit, verification, regression (validation: the long Chao runs).
find_package(GTest REQUIRED)
include(GoogleTest)

# Test sources by glob: a new test_*.cpp under unit/ or verification/ joins its executable by itself.
file(GLOB DETFRAC_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
file(GLOB DETFRAC_VERIFICATION_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/verification/test_*.cpp)
add_executable(detfrac_unit_tests ${DETFRAC_UNIT_TEST_SOURCES})
target_link_libraries(detfrac_unit_tests PRIVATE detfrac_lib GTest::gtest_main detfrac_warnings)
target_compile_definitions(detfrac_unit_tests PRIVATE DETFRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(detfrac_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

find_program(SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)

add_test(NAME cli_contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:detfrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_contract PROPERTIES LABELS unit)
add_test(NAME restart_identity
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_restart.sh $<TARGET_FILE:detfrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(restart_identity PROPERTIES LABELS verification COST 94)

add_test(NAME severance_times
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_severance.sh $<TARGET_FILE:detfrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(severance_times PROPERTIES LABELS verification COST 43)

add_test(NAME coupled_venting
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_coupled.sh $<TARGET_FILE:detfrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(coupled_venting PROPERTIES LABELS verification COST 95)

add_test(NAME thrown_flaps
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_thrown_flaps.sh $<TARGET_FILE:detfrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(thrown_flaps PROPERTIES LABELS verification COST 25)

add_test(NAME deck_doc_in_sync
  COMMAND bash -c "$<TARGET_FILE:detfrac> deck-doc | diff -u ${PROJECT_SOURCE_DIR}/docs/deck.md - && echo 'docs/deck.md matches the schema'")
set_tests_properties(deck_doc_in_sync PROPERTIES LABELS unit)

add_test(NAME vtu_independent_reader
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_vtu_reader.py $<TARGET_FILE:detfrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(vtu_independent_reader PROPERTIES LABELS unit)

add_test(NAME tube_bending_split
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_tube_bending.py)
set_tests_properties(tube_bending_split PROPERTIES LABELS unit)

add_test(NAME chao_metrics_synthetic
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_chao_metrics.py)
set_tests_properties(chao_metrics_synthetic PROPERTIES LABELS unit)

add_test(NAME flap_motion_synthetic
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_flap_motion.py)
set_tests_properties(flap_motion_synthetic PROPERTIES LABELS unit)

add_test(NAME gas_state_synthetic
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_gas_state.py)
set_tests_properties(gas_state_synthetic PROPERTIES LABELS unit)

add_test(NAME energy_budget_synthetic
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_energy_budget.py)
set_tests_properties(energy_budget_synthetic PROPERTIES LABELS unit)

add_test(NAME mean_stress_synthetic
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_mean_stress.py)
set_tests_properties(mean_stress_synthetic PROPERTIES LABELS unit)

add_test(NAME wall_mode_synthetic
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_wall_mode.py)
set_tests_properties(wall_mode_synthetic PROPERTIES LABELS unit)

# The per-tie work against G_c A of tie_energy.py on a synthetic checkpoint (session 41).
add_test(NAME tie_energy_synthetic
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_tie_energy.py)
set_tests_properties(tie_energy_synthetic PROPERTIES LABELS unit)

# The regression ensembles' statistics (Welch, Mann-Whitney) of crack_ensemble.py against hand-worked answers
# and session 40's published comparison (session 42).
add_test(NAME crack_ensemble_stats
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_crack_ensemble.py)
set_tests_properties(crack_ensemble_stats PROPERTIES LABELS unit)

add_test(NAME ligament_history_synthetic
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_ligament_history.py)
set_tests_properties(ligament_history_synthetic PROPERTIES LABELS unit)

add_test(NAME ligament_state_synthetic
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_ligament_state.py)
set_tests_properties(ligament_state_synthetic PROPERTIES LABELS unit)

add_test(NAME notch_stress_synthetic
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_notch_stress.py)
set_tests_properties(notch_stress_synthetic PROPERTIES LABELS unit)

add_executable(detfrac_verification_tests ${DETFRAC_VERIFICATION_TEST_SOURCES})
target_link_libraries(detfrac_verification_tests PRIVATE detfrac_lib GTest::gtest_main detfrac_warnings)
gtest_discover_tests(detfrac_verification_tests PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)
# The long verification tests' COST (seconds on one core), so that `ctest -j2` starts them first: a fresh
# clone has no CTestCostData.txt, and ctest otherwise runs in test-number order, leaving a long test alone
# on one core at the end. The names exist only after discovery, so the properties are set by a file
# ctest includes after the discovered tests' own.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/verification_costs.cmake)

add_test(NAME paraview_reads_output
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_paraview_reads.py $<TARGET_FILE:detfrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(paraview_reads_output PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# Regression (issue 7): a coarse, short Chao run through the command line, its crack numbers against the
# reviewed values of tests/regression/check_chao.py. About 13 min on one core (765 s; `make test` runs
# it beside the verification tests on one OpenMP thread: the thread count does not change its numbers).
add_test(NAME chao_regression
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regression/chao_regression.sh $<TARGET_FILE:detfrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(chao_regression PROPERTIES LABELS regression TIMEOUT 1800 COST 900)
