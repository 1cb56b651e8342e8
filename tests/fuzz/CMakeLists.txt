# libFuzzer targets for the input readers (issue 6). Clang only; scripts/fuzz.sh configures a
# build folder with -DSWARMDRIVE_BUILD_FUZZ=ON -DSWARMDRIVE_SANITIZE=ON and clang++, builds them
# and runs each for a fixed time on the seed corpora in corpus/<target>/.
#   fuzz_snapshot_json: world::load_snapshot (snapshot JSON)
#   fuzz_scenario:      sim::load_scenario (.ini / .sumocfg + planner option binding), no SUMO
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SWARMDRIVE_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT SWARMDRIVE_SANITIZE)
  message(WARNING "SWARMDRIVE_BUILD_FUZZ without SWARMDRIVE_SANITIZE: the libraries get no ASan/UBSan")
endif()

# Coverage feedback for the code under test (the SUMO-free core the readers use).
foreach(lib swarmdrive_common swarmdrive_geometry swarmdrive_trajectory swarmdrive_world
            swarmdrive_planner)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

function(swarmdrive_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(${name} PRIVATE ${F_DEPS} swarmdrive_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

swarmdrive_fuzzer(fuzz_snapshot_json SOURCES fuzz_snapshot_json.cpp DEPS swarmdrive_world)
# The scenario reader without the rest of swarmdrive_sim (which links libsumo): its two sources.
swarmdrive_fuzzer(fuzz_scenario
  SOURCES fuzz_scenario.cpp ${PROJECT_SOURCE_DIR}/src/sim/scenario.cpp
          ${PROJECT_SOURCE_DIR}/src/sim/options_binding.cpp
  DEPS swarmdrive_planner Boost::program_options)
