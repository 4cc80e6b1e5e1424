cmake_minimum_required(VERSION 3.20)
project(thor VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(THOR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(THOR_BUILD_BENCH "Build the Google Benchmark benchmarks" OFF)
option(THOR_BUILD_EXAMPLES "Build the example programs (examples/)" ON)
option(THOR_WERROR "Treat warnings as errors" OFF)
option(THOR_BUILD_FUZZ "Build the libFuzzer harnesses of fuzz/ (needs clang)" OFF)
option(THOR_NATIVE "Compile for this machine's vector units (-march=native)" ON)
set(THOR_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address,undefined")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(mujoco QUIET)
if(mujoco_FOUND)
  option(THOR_WITH_MUJOCO "Build the MuJoCo tasks" ON)
else()
  option(THOR_WITH_MUJOCO "Build the MuJoCo tasks" OFF)
endif()
find_package(HDF5 COMPONENTS C)
find_package(Threads REQUIRED)
# MPI (Open MPI from Debian: libopenmpi-dev, openmpi-bin) for runs and sweeps over ranks
# (docs/distributed.md). AUTO uses it when found; without it, those modes are refused with a message.
set(THOR_MPI AUTO CACHE STRING "Runs and sweeps over MPI ranks: AUTO (when found), ON (required) or OFF")
set_property(CACHE THOR_MPI PROPERTY STRINGS AUTO ON OFF)
if(THOR_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS C)
elseif(THOR_MPI STREQUAL "AUTO")
  find_package(MPI QUIET COMPONENTS C)
elseif(NOT THOR_MPI STREQUAL "OFF")
  message(FATAL_ERROR "THOR_MPI must be AUTO, ON or OFF, got '${THOR_MPI}'")
endif()
if(MPI_C_FOUND AND NOT THOR_MPI STREQUAL "OFF")
  set(THOR_HAVE_MPI ON)
  message(STATUS "THOR_MPI=${THOR_MPI}: MPI ${MPI_C_VERSION} found, runs and sweeps over ranks enabled")
else()
  set(THOR_HAVE_MPI OFF)
  message(STATUS "THOR_MPI=${THOR_MPI}: building without MPI (install libopenmpi-dev and use -DTHOR_MPI=ON for it)")
endif()
# The Python package (python/): pybind11 and Python's headers from Debian, for Debian's /usr/bin/python3
# (a python3 earlier on PATH may lack Debian's numpy and pytest). -DPython_EXECUTABLE=... picks another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(Python_FOUND AND pybind11_FOUND)
  option(THOR_BUILD_PYTHON "Build the Python package thor (python/)" ON)
else()
  option(THOR_BUILD_PYTHON "Build the Python package thor (python/)" OFF)
endif()

# Warnings and code generation shared by every target of the project.
add_library(thor_options INTERFACE)
# -Wno-maybe-uninitialized: GCC 12 reports false positives inside its own AVX-512 intrinsics when
# inlining Eigen's kernels (GCC bug 105593), which would break -Werror builds on AVX-512 machines.
target_compile_options(thor_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
if(THOR_WERROR)
  target_compile_options(thor_options INTERFACE -Werror)
endif()
if(THOR_NATIVE)
  # -ffp-contract=off: FMA contraction would change results and break bit-exact dynamics.
  target_compile_options(thor_options INTERFACE -march=native -ffp-contract=off)
  target_compile_definitions(thor_options INTERFACE THOR_NATIVE_BUILD=1)  # tests compare VectorIsa with the CPU
endif()
if(THOR_SANITIZE)
  target_compile_options(thor_options INTERFACE -fsanitize=${THOR_SANITIZE} -fno-omit-frame-pointer)
  target_link_options(thor_options INTERFACE -fsanitize=${THOR_SANITIZE})
endif()
if(THOR_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "THOR_BUILD_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  # coverage instrumentation for the whole library; the harnesses link libFuzzer's main
  target_compile_options(thor_options INTERFACE -fsanitize=fuzzer-no-link)
endif()
target_compile_definitions(thor_options INTERFACE THOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The commit the binary is built from, refreshed at every build.
set(THOR_BUILD_INFO_CC ${PROJECT_BINARY_DIR}/generated/build_info.cc)
add_custom_target(thor_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${THOR_BUILD_INFO_CC}
          -P ${PROJECT_SOURCE_DIR}/cmake/BuildInfo.cmake
  BYPRODUCTS ${THOR_BUILD_INFO_CC}
  COMMENT "Recording the git commit")

add_library(thor STATIC ${THOR_BUILD_INFO_CC})
add_library(thor::thor ALIAS thor)
add_dependencies(thor thor_build_info)
target_include_directories(thor PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(thor PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
                           PRIVATE thor_options)

add_subdirectory(src)
if(THOR_BUILD_PYTHON)
  set_target_properties(thor PROPERTIES POSITION_INDEPENDENT_CODE ON)  # linked into the extension
endif()

add_executable(thor_cli)
set_target_properties(thor_cli PROPERTIES OUTPUT_NAME thor RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(thor_cli PRIVATE thor CLI11::CLI11 thor_options)
add_subdirectory(tools)

include(GNUInstallDirs)
install(TARGETS thor_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# experiment configs, found at run time next to an installed binary (core/data_files.h)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/thor/configs
        FILES_MATCHING PATTERN "*.json")

if(THOR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(THOR_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

if(THOR_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(THOR_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(THOR_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
