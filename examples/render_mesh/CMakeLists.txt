# A program outside the vsd tree that uses the installed library: find_package(vsd), link vsd::vsd.
cmake_minimum_required(VERSION 3.25)
project(render_mesh LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(vsd 0.1 REQUIRED)
add_executable(render_mesh main.cpp)
target_link_libraries(render_mesh PRIVATE vsd::vsd)
