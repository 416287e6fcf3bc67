find_package(GTest REQUIRED)
include(GoogleTest)

if(VSD_TSAN)
  # ThreadSanitizer: only the tests of code that runs on several threads (the algorithms, the
  # BVH build, the flattening and triangulation, the rasteriser, queries); see docs/testing.md.
  add_executable(vsd_tsan_tests conventions_test.cpp zbuffer_test.cpp raycast_test.cpp
                 query_test.cpp bvh_test.cpp trace_test.cpp flat_scene_test.cpp raster_test.cpp
                 visible_regions_test.cpp csg_test.cpp bsp_test.cpp
                 painter_test.cpp scanline_test.cpp warnock_test.cpp abuffer_test.cpp
                 huge_pages_test.cpp hzb_test.cpp occlusion_test.cpp)
  target_link_libraries(vsd_tsan_tests PRIVATE vsd_internal vsd_warnings GTest::gtest_main)
  target_compile_definitions(vsd_tsan_tests PRIVATE VSD_MESH_DIR="${VSD_MESH_DIR}"
                             VSD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(vsd_tsan_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT
                       "TSAN_OPTIONS=halt_on_error=1")
  # The canary: exactly one report, the deliberate race (not the hand-over).
  add_executable(vsd_tsan_canary tsan_canary.cpp)
  target_link_libraries(vsd_tsan_canary PRIVATE vsd_warnings TBB::tbb)
  add_test(NAME TsanCanary.ReportsTheRaceAndOnlyIt
           COMMAND sh -c "TSAN_OPTIONS=exitcode=0 \"$0\" >canary.log 2>&1; cat canary.log; \
                          test \"$(grep -c 'WARNING: ThreadSanitizer' canary.log)\" = 1"
                   $<TARGET_FILE:vsd_tsan_canary>)
  return()
endif()

# Unit and CLI tests: one executable, every tests/*_test.cpp.
file(GLOB VSD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(vsd_tests ${VSD_TEST_SOURCES} fuzz/targets.cpp)
target_link_libraries(vsd_tests PRIVATE vsd_internal vsd_warnings GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(vsd_tests PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(vsd_tests PRIVATE
  VSD_MESH_DIR="${VSD_MESH_DIR}"
  VSD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  VSD_CLI="$<TARGET_FILE:vsd_cli>"
  VSD_VERSION="${PROJECT_VERSION}")
add_dependencies(vsd_tests vsd_cli)
gtest_discover_tests(vsd_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(oracles)

# The installed package works for a program outside the tree (examples/render_mesh).
set(VSD_EXAMPLE_FLAGS "")
if(VSD_SANITIZE)
  set(VSD_EXAMPLE_FLAGS "-fsanitize=address,undefined")  # the library needs the sanitizer runtime
endif()
add_test(NAME install_and_build_example
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
                 ${VSD_MESH_DIR}/elephant.off "${VSD_EXAMPLE_FLAGS}")
set_tests_properties(install_and_build_example PROPERTIES DEPENDS vsd_tests)

# libvsd.so exports only the public API.
add_test(NAME exports_only_the_public_api
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/exports_test.sh $<TARGET_FILE:vsd>)
