find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module (tests/unit/<module>_*.cpp), so a module's tests build and run
# on their own. CGAL is used only by the tests that cross-check our geometry against it.
function(swarmdrive_unit_tests module)
  cmake_parse_arguments(T "" "" "DEPS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${module}_*.cpp)
  if(NOT _srcs)
    return()
  endif()
  add_executable(test_${module} ${_srcs})
  target_link_libraries(test_${module} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main swarmdrive_warnings)
  target_compile_definitions(test_${module} PRIVATE
    SWARMDRIVE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    SWARMDRIVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SWARMDRIVE_BINARY="$<TARGET_FILE:swarmdrive>"
    SWARMDRIVE_PROJECT_VERSION="${PROJECT_VERSION}")  # project(VERSION), for the version tests
  # TIMEOUT: a test that hangs (e.g. on a SUMO process) fails in 5 min instead of ctest's 25.
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 300)
endfunction()

find_package(CGAL QUIET)
swarmdrive_unit_tests(common DEPS swarmdrive_common)
swarmdrive_unit_tests(geometry DEPS swarmdrive_geometry $<$<TARGET_EXISTS:CGAL::CGAL>:CGAL::CGAL>)
swarmdrive_unit_tests(trajectory DEPS swarmdrive_trajectory)
swarmdrive_unit_tests(world DEPS swarmdrive_world)
swarmdrive_unit_tests(planner DEPS swarmdrive_planner)
swarmdrive_unit_tests(cli DEPS swarmdrive_core)
swarmdrive_unit_tests(road DEPS swarmdrive_road)
swarmdrive_unit_tests(sumo DEPS swarmdrive_sumo)
swarmdrive_unit_tests(sim DEPS swarmdrive_sim)
swarmdrive_unit_tests(sweep DEPS swarmdrive_sweep)
if(TARGET test_cli)
  add_dependencies(test_cli swarmdrive)
endif()
if(TARGET test_sweep)
  add_dependencies(test_sweep swarmdrive)  # the CLI tests run the real executable
endif()

# Integration: the real executable on every shipped scenario (headless SUMO, each in its own
# process and folder).
add_executable(test_integration integration/scenario_run_test.cpp
                                integration/overtaker_regression_test.cpp
                                integration/red_light_queue_regression_test.cpp)
target_link_libraries(test_integration PRIVATE nlohmann_json::nlohmann_json GTest::gtest
                      GTest::gtest_main)
target_compile_definitions(test_integration PRIVATE SWARMDRIVE_BINARY="$<TARGET_FILE:swarmdrive>"
                           SWARMDRIVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_integration swarmdrive)
gtest_discover_tests(test_integration DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS integration TIMEOUT 900)

# Corpus runs judged by SUMO's outputs (scripts/check_fcd.py, docs/corpus.md): label `corpus`,
# not `integration`. CorpusFcdBaseline.* (SUMO's driver) and CorpusFcd.* (the planner, against
# issue 12's targets) both run in every ctest. Run alone: ctest --test-dir build/release -L corpus
add_executable(test_corpus integration/corpus_fcd_test.cpp)
target_link_libraries(test_corpus PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(test_corpus PRIVATE SWARMDRIVE_BINARY="$<TARGET_FILE:swarmdrive>"
                           SWARMDRIVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SWARMDRIVE_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(test_corpus swarmdrive)
gtest_discover_tests(test_corpus DISCOVERY_TIMEOUT 60 PROPERTIES LABELS corpus TIMEOUT 900)

# Plot scripts (scripts/plot_*.py, docs/plots.md): Python unittest files, Debian's python3.
foreach(_t plot_run plot_scene plot_sweep)
  add_test(NAME scripts_${_t} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_${_t}.py)
  set_tests_properties(scripts_${_t} PROPERTIES LABELS scripts TIMEOUT 300)
endforeach()
add_test(NAME scripts_plot_real_run COMMAND /usr/bin/python3
         ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_plot_real_run.py --swarmdrive $<TARGET_FILE:swarmdrive>)
set_tests_properties(scripts_plot_real_run PROPERTIES LABELS scripts TIMEOUT 600
                     ENVIRONMENT SUMO_HOME=/usr/share/sumo)

# The independent run check (scripts/check_fcd.py, docs/corpus.md): synthetic FCD files and, with
# SUMO installed, the static signal programs against SUMO's SaveTLSStates output.
add_test(NAME scripts_check_fcd COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_check_fcd.py)
set_tests_properties(scripts_check_fcd PROPERTIES LABELS scripts TIMEOUT 300
                     ENVIRONMENT SUMO_HOME=/usr/share/sumo)
add_test(NAME scripts_corpus_report COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_corpus_report.py)
set_tests_properties(scripts_corpus_report PROPERTIES LABELS scripts TIMEOUT 120)

# x86-64-v3 builds must not fuse multiply-adds in the core (results bit-identical to a build
# without AVX2/FMA); the SUMO side and the tests are not checked.
if(swarmdrive_use_v3)
  add_test(NAME scripts_no_fused_multiply_add
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/no_fused_multiply_add.sh
                   $<TARGET_FILE:swarmdrive_common> $<TARGET_FILE:swarmdrive_geometry>
                   $<TARGET_FILE:swarmdrive_trajectory> $<TARGET_FILE:swarmdrive_world>
                   $<TARGET_FILE:swarmdrive_planner>)
  set_tests_properties(scripts_no_fused_multiply_add PROPERTIES LABELS scripts TIMEOUT 120)
endif()
