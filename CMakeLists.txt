cmake_minimum_required(VERSION 3.18)
project(fapmuscle VERSION 0.1.0 LANGUAGES CXX)

# Build the Python extension for the interpreter Blender runs (scripts/setup.sh checks it).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(FAPMUSCLE_SANITIZE "Build the core and its tests with ASan and UBSan" OFF)
option(FAPMUSCLE_PYTHON "Build the Python module" ON)
option(FAPMUSCLE_BENCH "Build the benchmarks" ON)
option(FAPMUSCLE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

if(FAPMUSCLE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(glm REQUIRED)
find_package(Threads REQUIRED)

# The FAP layer (native/fap: the table, .fap/.fdp reading and writing): the standard library
# only, so that the fuzz target builds it alone.
file(GLOB FAP_SOURCES CONFIGURE_DEPENDS native/fap/*.cpp)
add_library(fapmuscle_fap STATIC ${FAP_SOURCES})
target_include_directories(fapmuscle_fap PUBLIC native)
target_compile_options(fapmuscle_fap PRIVATE -Wall -Wextra)
if(FAPMUSCLE_FUZZ)  # coverage for the fuzzer to steer by, and its sanitizers, in the code fuzzed
  target_compile_options(fapmuscle_fap PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
endif()

# The core: the FAP layer and every .cpp under native/rig, native/bake and native/fit.
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS native/rig/*.cpp native/bake/*.cpp native/fit/*.cpp)
add_library(fapmuscle_core STATIC ${CORE_SOURCES})
target_include_directories(fapmuscle_core PUBLIC native)
target_compile_definitions(fapmuscle_core PUBLIC _USE_MATH_DEFINES FAPMUSCLE_VERSION="${PROJECT_VERSION}"
                                                 GLM_FORCE_XYZW_ONLY GLM_ENABLE_EXPERIMENTAL)
target_link_libraries(fapmuscle_core PUBLIC fapmuscle_fap Eigen3::Eigen OpenMeshCore glm::glm
                                            Threads::Threads)
target_compile_options(fapmuscle_core PRIVATE -Wall -Wextra)

if(FAPMUSCLE_PYTHON)
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB BIND_SOURCES CONFIGURE_DEPENDS native/python/*.cpp)
  pybind11_add_module(_core ${BIND_SOURCES})
  target_link_libraries(_core PRIVATE fapmuscle_core)
  set(ADDON_DIR ${CMAKE_CURRENT_SOURCE_DIR}/addon/fapmuscle)
  set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ADDON_DIR}
                                         LIBRARY_OUTPUT_DIRECTORY_RELEASE ${ADDON_DIR}
                                         LIBRARY_OUTPUT_DIRECTORY_DEBUG ${ADDON_DIR})
endif()

enable_testing()
find_package(GTest REQUIRED)
# One GoogleTest binary per native/tests/*_test.cpp, each registered with ctest.
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS native/tests/*_test.cpp)
include(GoogleTest)
foreach(src ${TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE fapmuscle_core GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE FAPMUSCLE_SHARED_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../shared")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()

if(FAPMUSCLE_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS native/bench/*_bench.cpp)
  foreach(src ${BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE fapmuscle_core benchmark::benchmark_main)
  endforeach()
endif()

if(FAPMUSCLE_FUZZ)
  file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS native/fuzz/*_fuzz.cpp)
  foreach(src ${FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name} PRIVATE fapmuscle_fap)  # the FAP layer alone
  endforeach()
endif()
