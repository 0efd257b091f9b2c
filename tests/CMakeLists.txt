# Tests, labelled per DESIGN.md: unit, verification, regression (validation: the long Chao runs).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(detfrac_unit_tests
  unit/test_units.cpp unit/test_deck.cpp unit/test_geometry.cpp unit/test_neighbours.cpp unit/test_io.cpp
  unit/test_mls.cpp unit/test_load.cpp unit/test_viscoplastic.cpp
  unit/test_material_driver.cpp)
target_link_libraries(detfrac_unit_tests PRIVATE detfrac_lib GTest::gtest_main detfrac_warnings)
target_compile_definitions(detfrac_unit_tests PRIVATE DETFRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(detfrac_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

find_program(SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)

add_test(NAME cli_contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:detfrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_contract PROPERTIES LABELS unit)

add_test(NAME deck_doc_in_sync
  COMMAND bash -c "$<TARGET_FILE:detfrac> deck-doc | diff -u ${PROJECT_SOURCE_DIR}/docs/deck.md - && echo 'docs/deck.md matches the schema'")
set_tests_properties(deck_doc_in_sync PROPERTIES LABELS unit)

add_test(NAME vtu_independent_reader
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_vtu_reader.py $<TARGET_FILE:detfrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(vtu_independent_reader PROPERTIES LABELS unit)

add_executable(detfrac_verification_tests verification/test_tube_mechanics.cpp verification/test_patch.cpp
  verification/test_tang.cpp)
target_link_libraries(detfrac_verification_tests PRIVATE detfrac_lib GTest::gtest_main detfrac_warnings)
gtest_discover_tests(detfrac_verification_tests PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)

add_test(NAME paraview_reads_output
  COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_paraview_reads.py $<TARGET_FILE:detfrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(paraview_reads_output PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
