cmake_minimum_required(VERSION 3.25)
project(bolus VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BOLUS_BUILD_TESTS "Build the unit and validation tests" ON)
option(BOLUS_BUILD_BENCH "Build the throughput benchmarks" ON)

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(assimp REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

# -Wno-psabi: in a build for a target without AVX (plain x86-64) GCC notes that passing the
# lanes' 32-byte vectors (core/lanes.hpp) by value changes the ABI; they never cross a library
# boundary. AVX2 and AVX-512 builds do not need it.
add_compile_options(-Wall -Wextra -Wno-psabi)

# The library: every source under src/bolus except the command-line entry point.
file(GLOB_RECURSE BOLUS_SOURCES CONFIGURE_DEPENDS src/bolus/*.cpp)
list(FILTER BOLUS_SOURCES EXCLUDE REGEX ".*/app/main\\.cpp$")
add_library(bolus_core STATIC ${BOLUS_SOURCES})
target_include_directories(bolus_core PUBLIC src)
target_compile_definitions(bolus_core PUBLIC
  BOLUS_VERSION="${PROJECT_VERSION}"
  BOLUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bolus_core PUBLIC OpenMP::OpenMP_CXX fmt::fmt CLI11::CLI11
  nlohmann_json::nlohmann_json assimp::assimp Eigen3::Eigen PkgConfig::TOMLPP)

# Built-in scenes: scenes/*.toml and scenes/paper/*.toml compiled into bolus_core as a generated source (outside src/,
# so the glob above never sees it), regenerated whenever a scene file changes.
file(GLOB BOLUS_SCENE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.toml
  ${PROJECT_SOURCE_DIR}/scenes/paper/*.toml)
string(REPLACE ";" "|" BOLUS_SCENE_LIST "${BOLUS_SCENE_FILES}")
set(BOLUS_EMBEDDED_SCENES ${PROJECT_BINARY_DIR}/generated/embedded_scenes.cpp)
add_custom_command(OUTPUT ${BOLUS_EMBEDDED_SCENES}
  COMMAND ${CMAKE_COMMAND} -DSCENES=${BOLUS_SCENE_LIST} -DOUTPUT=${BOLUS_EMBEDDED_SCENES}
          -P ${PROJECT_SOURCE_DIR}/src/bolus/scene/embed_scenes.cmake
  DEPENDS ${BOLUS_SCENE_FILES} ${PROJECT_SOURCE_DIR}/src/bolus/scene/embed_scenes.cmake
  COMMENT "Embedding the built-in scenes" VERBATIM)
target_sources(bolus_core PRIVATE ${BOLUS_EMBEDDED_SCENES})

add_executable(bolus src/bolus/app/main.cpp)
target_link_libraries(bolus PRIVATE bolus_core)

if(BOLUS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB_RECURSE BOLUS_TESTS CONFIGURE_DEPENDS tests/*.cpp)
  add_executable(bolus_tests ${BOLUS_TESTS})
  target_link_libraries(bolus_tests PRIVATE bolus_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(bolus_tests PRIVATE
    BOLUS_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  # The default suite: everything but the validation cases (a few minutes on two cores). Two
  # tests run at once (ctest -j2), each with all the cores: passive OpenMP waits keep the
  # oversubscribed threads from spinning against each other.
  gtest_discover_tests(bolus_tests DISCOVERY_TIMEOUT 60
    TEST_FILTER "-ValidationFluid.*:ValidationSolid.*"
    PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
  # The validation cases at their quick size: minutes each, one at a time (each uses every
  # core), under the label `validation` (`ctest --preset validation`).
  gtest_discover_tests(bolus_tests DISCOVERY_TIMEOUT 60
    TEST_FILTER "ValidationFluid.*:ValidationSolid.*"
    PROPERTIES TIMEOUT 3600 RUN_SERIAL TRUE LABELS validation)
  # The command line refuses bad numbers with a message naming the option (exit 1), before any
  # scene is built. Each test passes only on that message.
  foreach(bad_option
      "run;gummy-squeeze;--end-time;nan;finite number above 0"
      "run;gummy-squeeze;--end-time;-1;finite number above 0"
      "run;gummy-squeeze;--threads;-3;not in range 0 to 1024"
      "bench;solid;--particles;0;not in range 1 to"
      "render;gummy-squeeze;--time;inf;finite number at or above 0")
    list(GET bad_option 2 option)
    list(GET bad_option 3 value)
    list(GET bad_option 4 expected)
    list(SUBLIST bad_option 0 4 arguments)
    add_test(NAME "Cli.Refuses${option}${value}" COMMAND bolus ${arguments})
    set_tests_properties("Cli.Refuses${option}${value}" PROPERTIES
      PASS_REGULAR_EXPRESSION "${option}: .*${expected}")
  endforeach()
endif()

if(BOLUS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB BOLUS_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
  if(BOLUS_BENCH_SOURCES)
    add_executable(bolus_microbench ${BOLUS_BENCH_SOURCES})
    target_link_libraries(bolus_microbench PRIVATE bolus_core benchmark::benchmark)
  endif()
endif()
