# Oracles: vsd's answers against Embree 3 (rays through pixel centres) and Mesa's llvmpipe (OSMesa).
find_package(embree 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

add_library(vsd_references STATIC embree_reference.cpp mesa_reference.cpp)
target_include_directories(vsd_references PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vsd_references PUBLIC vsd_internal embree PkgConfig::OSMESA PRIVATE vsd_warnings)

file(GLOB VSD_ORACLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(vsd_oracles ${VSD_ORACLE_SOURCES})
target_link_libraries(vsd_oracles PRIVATE vsd_references vsd_warnings GTest::gtest_main)
target_compile_definitions(vsd_oracles PRIVATE VSD_MESH_DIR="${VSD_MESH_DIR}")
gtest_discover_tests(vsd_oracles DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "LP_NUM_THREADS=2")
