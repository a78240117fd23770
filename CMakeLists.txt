cmake_minimum_required(VERSION 3.20)
project(flsim VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLSIM_WERROR "Treat warnings as errors" OFF)
option(FLSIM_SANITIZE "Build with address + undefined-behaviour sanitizers" OFF)
option(FLSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
# The per-bin loops of image formation vectorise well; flsim is built on the machine that runs it.
option(FLSIM_NATIVE_ARCH "Optimise for the build machine's CPU (-march=native)" ON)
include(CheckCXXCompilerFlag)
# Value-preserving: no errno from math functions and no FP traps, which lets GCC if-convert and
# vectorise the per-bin loops. (No -ffast-math: results must stay IEEE and reproducible.)
add_compile_options(-fno-math-errno -fno-trapping-math)
if(FLSIM_NATIVE_ARCH)
  check_cxx_compiler_flag(-march=native FLSIM_HAS_MARCH_NATIVE)
  if(FLSIM_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()

add_library(flsim_warnings INTERFACE)
target_compile_options(flsim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
# GCC notes that 64-byte vectors are passed differently without AVX-512: flsim's only pass between
# inlined helpers of one file, so the note (an error with FLSIM_WERROR, built without -march=native)
# does not concern it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(flsim_warnings INTERFACE -Wno-psabi)
endif()
if(FLSIM_WERROR)
  target_compile_options(flsim_warnings INTERFACE -Werror)
endif()
option(FLSIM_FUZZ "Build the libFuzzer targets (needs clang; implies address + undefined sanitizers)" OFF)
if(FLSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FLSIM_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FLSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

# One target per module; dependencies point one way (see ../shared/DESIGN.md).
function(flsim_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(flsim_${name} STATIC ${M_SOURCES})
  target_include_directories(flsim_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(flsim_${name} PUBLIC ${M_DEPS} PRIVATE flsim_warnings)
endfunction()

flsim_module(util
  SOURCES src/util/error.cpp src/util/staged_output.cpp src/util/npy.cpp src/util/image_io.cpp
          src/util/yaml_reader.cpp src/util/stage_pipeline.cpp
  DEPS Eigen3::Eigen yaml-cpp TBB::tbb ${OpenCV_LIBS})
target_include_directories(flsim_util SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
flsim_module(geometry
  SOURCES src/geometry/pose.cpp
  DEPS flsim_util Eigen3::Eigen)
flsim_module(scene
  SOURCES src/scene/scene_description.cpp src/scene/scene_loader.cpp src/scene/mesh.cpp
          src/scene/ray_scene.cpp src/scene/seabed_texture.cpp
  DEPS flsim_geometry embree assimp::assimp yaml-cpp ${OpenCV_LIBS})
flsim_module(sonar
  SOURCES src/sonar/sonar_config.cpp src/sonar/sonar_config_yaml.cpp src/sonar/projection.cpp
          src/sonar/renderer.cpp src/sonar/fan_remap.cpp src/sonar/frame_io.cpp
          src/sonar/validate_projection.cpp
  DEPS flsim_scene TBB::tbb nlohmann_json::nlohmann_json)

# Modules below the sonar each live in src/<module>/module.cmake (in dependency order) and
# append the targets the CLI needs to FLSIM_CLI_LIBS.
set(FLSIM_CLI_LIBS flsim_sonar)
if(FLSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
# flsim_test(name SOURCES ... DEPS ...): a GoogleTest executable registered with CTest.
function(flsim_test name)
  if(NOT FLSIM_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest_main flsim_warnings)
  target_compile_definitions(${name} PRIVATE FLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             FLSIM_BINARY="$<TARGET_FILE:flsim>")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(module labels dataset nav perception pf mission eval)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${module}/module.cmake)
    include(${PROJECT_SOURCE_DIR}/src/${module}/module.cmake)
  endif()
endforeach()

# The CLI: every src/cli/*_cmd.cpp registers its subcommand (see src/cli/commands.h).
file(GLOB FLSIM_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(flsim ${FLSIM_CLI_SOURCES})
target_link_libraries(flsim PRIVATE ${FLSIM_CLI_LIBS} CLI11::CLI11 flsim_warnings)
target_compile_definitions(flsim PRIVATE FLSIM_VERSION="${PROJECT_VERSION}")
set_target_properties(flsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(FLSIM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(FLSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
