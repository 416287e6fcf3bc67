cmake_minimum_required(VERSION 3.25)
project(vsd VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Visible-surface determination: every classic hidden-surface algorithm")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VSD_BUILD_TESTS "Build the tests and oracles" ON)
option(VSD_BUILD_BENCH "Build the benchmarks (needs OSMesa)" ON)
option(VSD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VSD_TSAN "Build with ThreadSanitizer, and only the tests of threaded code" OFF)
option(VSD_FUZZ "Build only the libFuzzer targets of tests/fuzz/ (needs clang)" OFF)
set(VSD_MESH_DIR "$ENV{HOME}/.cache/vsd/cgal/data/meshes" CACHE PATH
    "Where `make deps` unpacked CGAL's meshes (used by tests and benchmarks)")

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# No floating-point contraction anywhere: whether a * b + c rounds once (FMA) or twice must not
# depend on the instruction set a function was compiled for, so the SIMD paths chosen at run time
# give the scalar path's results bit for bit (raster/depth_test_simd.cpp).
add_compile_options(-ffp-contract=off)

add_library(vsd_warnings INTERFACE)
target_compile_options(vsd_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion -Werror=return-type)
# The sanitizer builds keep line tables only (-g1): enough for their stack traces, and quicker to
# build than full debug information.
if(VSD_SANITIZE)
  # And -O1: with every check of both sanitizers GCC takes 110 s at -O2 over the ray caster's SIMD
  # traversal alone, 70 s at -O1; the build was two thirds of `make test-asan`.
  string(REPLACE "-O2" "-O1" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
                      -g1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(VSD_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=thread)
endif()
if(VSD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VSD_FUZZ needs clang (CC=clang CXX=clang++): libFuzzer is clang's")
  endif()
  # Coverage for libFuzzer in every object; the fuzzer's main is linked into the targets only.
  # The SIMD code for the compiler's baseline target only, and no pointer-overflow checks: with
  # every Highway target and those checks clang takes 10 minutes over the ray caster's traversal
  # alone (ASan still sees every bad access).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=pointer-overflow
                      -fno-omit-frame-pointer -fno-sanitize-recover=all -gline-tables-only)
  add_compile_definitions(HWY_COMPILE_ONLY_STATIC=1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
find_package(TBB REQUIRED)
if(VSD_TSAN AND TBB_DIR MATCHES "^/usr/")
  # An uninstrumented libtbb hides its tasks' spawn and wait from ThreadSanitizer, which then
  # reports every hand-over between a parallel loop and its caller as a race.
  message(FATAL_ERROR "VSD_TSAN needs a oneTBB built with -fsanitize=thread, not ${TBB_DIR}: "
                      "`make test-tsan` builds one (scripts/tbb-tsan.sh) and passes its TBB_DIR")
endif()
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(hwy REQUIRED)
# PNG is written row by row (streamed renders of any height); stb_image_write encodes only whole
# images, in int-sized buffers (docs/architecture.md).
find_package(PNG REQUIRED)

# The library's code is compiled once, with hidden symbols, into an object library; libvsd.so
# exports only what include/vsd/ marks VSD_API, and the tests, oracles and benchmarks, which reach
# into src/, link the same objects statically (vsd_internal).
file(GLOB_RECURSE VSD_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
add_library(vsd_objects OBJECT ${VSD_SOURCES})
set_target_properties(vsd_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(vsd_objects
  PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_SOURCE_DIR}/src /usr/include/stb)
target_link_libraries(vsd_objects PUBLIC glm::glm
  PRIVATE vsd_warnings TBB::tbb nlohmann_json::nlohmann_json hwy::hwy PNG::PNG)
target_compile_definitions(vsd_objects PRIVATE VSD_DEFAULT_MESH_DIR="${VSD_MESH_DIR}")
# No fused multiply-adds behind the code's back: in the AVX2/AVX-512 variants of the SIMD code GCC
# would otherwise contract a * b - c * d, which breaks the antisymmetry the watertight ray/triangle
# test relies on, and results would depend on the CPU.
target_compile_options(vsd_objects PRIVATE -ffp-contract=off)

add_library(vsd_internal STATIC $<TARGET_OBJECTS:vsd_objects>)
target_include_directories(vsd_internal PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(vsd_internal PUBLIC glm::glm TBB::tbb hwy::hwy PNG::PNG)

if(VSD_FUZZ)
  # Only what the fuzz targets link: no shared library, command line, tests or benchmarks.
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()

add_library(vsd SHARED $<TARGET_OBJECTS:vsd_objects>)
add_library(vsd::vsd ALIAS vsd)
target_include_directories(vsd PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vsd PUBLIC glm::glm PRIVATE TBB::tbb hwy::hwy PNG::PNG)
set_target_properties(vsd PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

file(GLOB VSD_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/vsd/*.cpp)
add_executable(vsd_cli ${VSD_CLI_SOURCES})
set_target_properties(vsd_cli PROPERTIES OUTPUT_NAME vsd)
target_link_libraries(vsd_cli PRIVATE vsd vsd_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(vsd_cli PRIVATE VSD_VERSION="${PROJECT_VERSION}")

install(TARGETS vsd EXPORT vsdTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS vsd_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/vsd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT vsdTargets NAMESPACE vsd:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vsd)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/vsdConfig.cmake.in ${CMAKE_BINARY_DIR}/vsdConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vsd)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/vsdConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/vsdConfig.cmake ${CMAKE_BINARY_DIR}/vsdConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vsd)

if(VSD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VSD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
