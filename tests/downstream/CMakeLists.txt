# A user's own project built against an installed ompl_scope, nothing else:
#   cmake --install build --prefix /tmp/os && cmake -S tests/downstream -B /tmp/ds -DCMAKE_PREFIX_PATH=/tmp/os
cmake_minimum_required(VERSION 3.16)
project(ompl_scope_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ompl_scope 0.1 REQUIRED)

add_executable(downstream_example main.cpp)
target_link_libraries(downstream_example PRIVATE ompl_scope::ompl_scope)
