cmake_minimum_required(VERSION 3.25)
project(swarmdrive VERSION 0.1.0 LANGUAGES CXX)

# swarmdrive: PSO motion planner (paper: ../shared/seed) co-simulated with SUMO.
# Module libraries follow docs/architecture.md: the core (geometry, trajectory, world, planner)
# depends on Eigen and nlohmann-json only; nothing in it includes SUMO.

option(SWARMDRIVE_BUILD_TESTS "Build the GoogleTest unit and integration tests" ON)
option(SWARMDRIVE_BUILD_BENCH "Build the Google Benchmark suite (tests/bench)" ON)
option(SWARMDRIVE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SWARMDRIVE_BUILD_FUZZ "Build the libFuzzer targets (tests/fuzz; clang only)" OFF)
# AVX2/FMA code (x86-64-v3: Haswell, Zen or newer). About 16 % fewer instructions and ~9 % less
# wall time per plan; -ffp-contract=off keeps every result bit-identical to a build without it
# (GCC would otherwise fuse a·b + c into FMA, which rounds differently). AUTO (the default): on
# when the compiler accepts the flag and the CPU of the machine that builds has every x86-64-v3
# feature (swarmdrive is built where it runs); ON/OFF force it (OFF for a binary that must run on
# older CPUs).
set(SWARMDRIVE_X86_64_V3 AUTO CACHE STRING "Build for x86-64-v3 (AVX2, FMA) without FMA contraction: AUTO, ON or OFF")
set_property(CACHE SWARMDRIVE_X86_64_V3 PROPERTY STRINGS AUTO ON OFF)
set(swarmdrive_v3_flags -march=x86-64-v3 -ffp-contract=off)
if(SWARMDRIVE_X86_64_V3 STREQUAL "AUTO")
  include(CheckCXXSourceRuns)
  list(JOIN swarmdrive_v3_flags " " CMAKE_REQUIRED_FLAGS)
  check_cxx_source_runs([[
    int main() {
    #if defined(__clang__)
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
             __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2") &&
             __builtin_cpu_supports("f16c") ? 0 : 1;
    #else
      return __builtin_cpu_supports("x86-64-v3") ? 0 : 1;
    #endif
    }]] SWARMDRIVE_HOST_IS_X86_64_V3)
  unset(CMAKE_REQUIRED_FLAGS)
  if(SWARMDRIVE_HOST_IS_X86_64_V3)
    set(swarmdrive_use_v3 ON)
  else()
    set(swarmdrive_use_v3 OFF)
  endif()
elseif(SWARMDRIVE_X86_64_V3)
  set(swarmdrive_use_v3 ON)
else()
  set(swarmdrive_use_v3 OFF)
endif()
if(swarmdrive_use_v3)
  add_compile_options(${swarmdrive_v3_flags})
endif()
message(STATUS "swarmdrive: x86-64-v3 code generation ${swarmdrive_use_v3} (SWARMDRIVE_X86_64_V3=${SWARMDRIVE_X86_64_V3})")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options filesystem)
find_package(Threads REQUIRED)
find_package(SUMO CONFIG REQUIRED PATHS /usr/share/sumo/cmake)
find_package(CGAL REQUIRED)
# pugixml (Debian libpugixml-dev): the XML parser of the sim library (.sumocfg, route files) and
# of the sumo library (the .net.xml: sumo::NetFile).
find_package(pugixml 1.11 CONFIG REQUIRED)
# zlib (Debian zlib1g-dev): sumo::NetFile gunzips a .net.xml.gz as SUMO does.
find_package(ZLIB REQUIRED)

add_library(swarmdrive_warnings INTERFACE)
target_compile_options(swarmdrive_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                     -Wno-maybe-uninitialized)
if(SWARMDRIVE_SANITIZE)
  target_compile_options(swarmdrive_warnings INTERFACE -fsanitize=address,undefined
                                                       -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(swarmdrive_warnings INTERFACE -fsanitize=address,undefined)
endif()

# One static library per module, sources picked up from src/<module>/.
function(swarmdrive_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(swarmdrive_${name} STATIC ${_srcs})
  target_include_directories(swarmdrive_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(swarmdrive_${name} PUBLIC ${M_DEPS} PRIVATE swarmdrive_warnings)
  set_target_properties(swarmdrive_${name} PROPERTIES LINKER_LANGUAGE CXX)
endfunction()

swarmdrive_module(common DEPS Eigen3::Eigen Threads::Threads)
# swarmdrive/common/version.hpp: the project version (project(VERSION) above), for the sim
# library (summary.json) and the executable (--version, sweep reports) alike. Its own target, so
# only the code that names the version sees the generated include folder.
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
               ${PROJECT_BINARY_DIR}/generated/include/swarmdrive/common/version.hpp @ONLY)
add_library(swarmdrive_version INTERFACE)
target_include_directories(swarmdrive_version INTERFACE ${PROJECT_BINARY_DIR}/generated/include)
swarmdrive_module(geometry DEPS swarmdrive_common)
# The exact degenerate-case rules of the polygon queries assume unfused multiply-adds.
target_compile_options(swarmdrive_geometry PRIVATE -ffp-contract=off)
swarmdrive_module(trajectory DEPS swarmdrive_geometry)
swarmdrive_module(world DEPS swarmdrive_trajectory nlohmann_json::nlohmann_json)
swarmdrive_module(planner DEPS swarmdrive_world)

# The SUMO-free core, as one target for users of the planner.
add_library(swarmdrive_core INTERFACE)
target_link_libraries(swarmdrive_core INTERFACE swarmdrive_planner)

# The SUMO-free road layer (lane geometry and strips, lane union, turn fillets, maneuver, lane
# choice, stop profiles): what the world builder computes from the network once SUMO's data are
# read. Its tests need no SUMO. CGAL (lane polygon union) is confined to src/road/lane_union.cpp,
# compiled in its own library so its flags and compile time stay out of the other translation units.
add_library(swarmdrive_lane_union STATIC ${PROJECT_SOURCE_DIR}/src/road/lane_union.cpp)
target_include_directories(swarmdrive_lane_union PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(swarmdrive_lane_union PUBLIC swarmdrive_geometry PRIVATE CGAL::CGAL swarmdrive_warnings)
# UBSan's vptr check trips inside CGAL's own arrangement iterators (not our code). A source
# property, so that it comes after the -fsanitize=undefined of swarmdrive_warnings.
if(SWARMDRIVE_SANITIZE)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/road/lane_union.cpp PROPERTIES
                              COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
file(GLOB _road_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/road/*.cpp)
list(REMOVE_ITEM _road_srcs ${PROJECT_SOURCE_DIR}/src/road/lane_union.cpp)
add_library(swarmdrive_road STATIC ${_road_srcs})
target_include_directories(swarmdrive_road PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(swarmdrive_road PUBLIC swarmdrive_world swarmdrive_lane_union PRIVATE swarmdrive_warnings)

# Everything SUMO-specific: the bridge (the only code that includes libsumo) and the world builder.
file(GLOB _sumo_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/sumo/*.cpp)
add_library(swarmdrive_sumo STATIC ${_sumo_srcs})
target_include_directories(swarmdrive_sumo PUBLIC ${PROJECT_SOURCE_DIR}/include)
# Both SUMO client libraries: libsumo (in process, headless runs) and libtraci (a sumo-gui
# process for --gui; libsumo's own GUI aborts on close in 1.15). They live in distinct namespaces.
# Boost.Process (with Boost.Filesystem) starts the SUMO child of the libtraci Bridge.
target_link_libraries(swarmdrive_sumo PUBLIC swarmdrive_core swarmdrive_road SUMO::libsumocpp
                      SUMO::libtracicpp PRIVATE swarmdrive_warnings Boost::filesystem)
# pugixml and zlib: the .net.xml, plain or gzipped, parsed once (net_file.cpp) for the lanes'
# neighbours, the per-vClass speed restrictions and the junction requests.
target_link_libraries(swarmdrive_sumo PRIVATE pugixml::pugixml ZLIB::ZLIB)
set_target_properties(swarmdrive_sumo PROPERTIES LINKER_LANGUAGE CXX)

swarmdrive_module(sim DEPS swarmdrive_sumo nlohmann_json::nlohmann_json Boost::program_options)
target_link_libraries(swarmdrive_sim PRIVATE pugixml::pugixml swarmdrive_version)
# Sweeps (docs/sweeps.md): runs `swarmdrive run` child processes and reads their JSON; no SUMO.
swarmdrive_module(sweep DEPS swarmdrive_common nlohmann_json::nlohmann_json Boost::program_options)

add_executable(swarmdrive src/cli/main.cpp)
file(GLOB _cli_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
list(REMOVE_ITEM _cli_srcs ${PROJECT_SOURCE_DIR}/src/cli/main.cpp)
target_sources(swarmdrive PRIVATE ${_cli_srcs})
target_link_libraries(swarmdrive PRIVATE swarmdrive_sim swarmdrive_sweep swarmdrive_core Boost::program_options
                      swarmdrive_version swarmdrive_warnings)
target_compile_definitions(swarmdrive PRIVATE SWARMDRIVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # run --plots: scripts/

if(SWARMDRIVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SWARMDRIVE_BUILD_BENCH)
  add_subdirectory(tests/bench)
endif()
if(SWARMDRIVE_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
