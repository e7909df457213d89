cmake_minimum_required(VERSION 3.16)
project(ompl_scope VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(OMPL_SCOPE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OMPL_SCOPE_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(OMPL_SCOPE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

if(OMPL_SCOPE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(dynamicEDT3D REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)
find_package(Threads REQUIRED)

# OMPL 1.5.2 exports variables, not a target: wrap them once here.
add_library(ompl_scope_ompl INTERFACE)
# Installed, its interface is filled by ompl_scopeConfig.cmake from the user's find_package(ompl).
target_include_directories(ompl_scope_ompl SYSTEM INTERFACE "$<BUILD_INTERFACE:${OMPL_INCLUDE_DIRS}>")
target_link_libraries(ompl_scope_ompl INTERFACE "$<BUILD_INTERFACE:${OMPL_LIBRARIES}>")

file(GLOB_RECURSE OMPL_SCOPE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/ompl_scope/*.cpp)
add_library(ompl_scope SHARED ${OMPL_SCOPE_SOURCES})
add_library(ompl_scope::ompl_scope ALIAS ompl_scope)
target_include_directories(ompl_scope PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_include_directories(ompl_scope SYSTEM PUBLIC "$<BUILD_INTERFACE:${OCTOMAP_INCLUDE_DIRS};${DYNAMICEDT3D_INCLUDE_DIRS}>")
target_link_libraries(ompl_scope PUBLIC
  ompl_scope_ompl fcl Eigen3::Eigen octomap octomath dynamicedt3d
  Threads::Threads
  PRIVATE yaml-cpp)
target_compile_options(ompl_scope PRIVATE -Wall -Wextra)

# The benchmark harness's own code (benchmarks/harness/*.cpp), shared by its executables.
file(GLOB OMPL_SCOPE_HARNESS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/benchmarks/harness/*.cpp)
if(OMPL_SCOPE_HARNESS)
  add_library(ompl_scope_harness STATIC ${OMPL_SCOPE_HARNESS})
  find_package(ZLIB REQUIRED)  # replay.html compresses its data (benchmarks/harness/ReplayEncoding)
  target_link_libraries(ompl_scope_harness PUBLIC ompl_scope PRIVATE ZLIB::ZLIB)
  target_include_directories(ompl_scope_harness PUBLIC ${CMAKE_SOURCE_DIR}/benchmarks)
  target_compile_definitions(ompl_scope_harness PUBLIC OMPL_SCOPE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    OMPL_SCOPE_VERSION="${PROJECT_VERSION}")
endif()

# Executables: one per benchmarks/*.cpp file.
file(GLOB OMPL_SCOPE_TOOLS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/benchmarks/*.cpp)
foreach(src ${OMPL_SCOPE_TOOLS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ompl_scope yaml-cpp)
  if(TARGET ompl_scope_harness)
    target_link_libraries(${name} PRIVATE ompl_scope_harness)
  endif()
endforeach()

if(OMPL_SCOPE_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    file(GLOB OMPL_SCOPE_MICRO CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/benchmarks/micro/*.cpp)
    foreach(src ${OMPL_SCOPE_MICRO})
      get_filename_component(name ${src} NAME_WE)
      add_executable(${name} ${src})
      target_link_libraries(${name} PRIVATE ompl_scope benchmark::benchmark)
      target_compile_definitions(${name} PRIVATE OMPL_SCOPE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    endforeach()
  endif()
endif()

if(OMPL_SCOPE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # Each tests/<stage>/test_*.cpp is one executable; e2e_*.cpp are end-to-end runs.
  file(GLOB_RECURSE OMPL_SCOPE_TESTS CONFIGURE_DEPENDS
       ${CMAKE_SOURCE_DIR}/tests/*/test_*.cpp ${CMAKE_SOURCE_DIR}/tests/*/e2e_*.cpp)
  list(FILTER OMPL_SCOPE_TESTS EXCLUDE REGEX "/tests/downstream/")
  foreach(src ${OMPL_SCOPE_TESTS})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ompl_scope yaml-cpp GTest::gtest_main)
    if(TARGET ompl_scope_harness AND src MATCHES "/tests/(benchmark|replay)/")
      target_link_libraries(${name} PRIVATE ompl_scope_harness)
    endif()
    target_compile_definitions(${name} PRIVATE
      OMPL_SCOPE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      OMPL_SCOPE_BINARY_DIR="${CMAKE_BINARY_DIR}")
    if(name MATCHES "^e2e_")
      set(labels e2e)
    else()
      set(labels unit)
    endif()
    gtest_discover_tests(${name} PROPERTIES LABELS ${labels} DISCOVERY_TIMEOUT 60)
  endforeach()
  include(${CMAKE_SOURCE_DIR}/tests/api/headers.cmake)
  include(${CMAKE_SOURCE_DIR}/tests/plannerarena/plannerarena.cmake)
endif()

# ---- Fuzzing (tests/fuzz, see its README) ----------------------------------------------------
# Each tests/fuzz/fuzz_<target>.cpp defines ompl_scope::fuzz::<target>::fuzzOne. The normal build
# compiles them into the replay test test_fuzz_regressions; OMPL_SCOPE_FUZZ=ON (clang only) makes
# each one a libFuzzer executable fuzz_<target>, with the library instrumented (ASan + UBSan).
option(OMPL_SCOPE_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
file(GLOB OMPL_SCOPE_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_*.cpp)
if(TARGET test_fuzz_regressions)
  target_sources(test_fuzz_regressions PRIVATE ${OMPL_SCOPE_FUZZ_TARGETS})
endif()
if(OMPL_SCOPE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "OMPL_SCOPE_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(OMPL_SCOPE_FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(ompl_scope PRIVATE -fsanitize=fuzzer-no-link ${OMPL_SCOPE_FUZZ_SAN})
  target_link_options(ompl_scope PUBLIC -fsanitize=address,undefined)
  foreach(src ${OMPL_SCOPE_FUZZ_TARGETS})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_compile_definitions(${name} PRIVATE OMPL_SCOPE_LIBFUZZER)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${OMPL_SCOPE_FUZZ_SAN})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name} PRIVATE ompl_scope)
  endforeach()
  # Writes .bt/.ot seeds from a point cloud (run_fuzzers.sh builds the octomap corpus with it).
  add_executable(fuzz_octomap_seed ${CMAKE_SOURCE_DIR}/tests/fuzz/tools/octomap_seed.cpp)
  target_link_libraries(fuzz_octomap_seed PRIVATE ompl_scope)
endif()
# ---- end fuzzing ------------------------------------------------------------------------------

include(GNUInstallDirs)
install(TARGETS ompl_scope ompl_scope_ompl EXPORT ompl_scopeTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ompl_scope/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ompl_scope
  FILES_MATCHING PATTERN "*.h" PATTERN "detail" EXCLUDE PATTERN "cmake" EXCLUDE)  # detail/: private

# Executables, and a CMake package: find_package(ompl_scope) + ompl_scope::ompl_scope
# (see tests/downstream for a user project built against an install).
foreach(src ${OMPL_SCOPE_TOOLS})
  get_filename_component(name ${src} NAME_WE)
  set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
include(CMakePackageConfigHelpers)
set(OMPL_SCOPE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ompl_scope)
install(EXPORT ompl_scopeTargets NAMESPACE ompl_scope:: DESTINATION ${OMPL_SCOPE_CMAKE_DIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/ompl_scope/cmake/ompl_scopeConfig.cmake.in
  ${CMAKE_BINARY_DIR}/ompl_scopeConfig.cmake INSTALL_DESTINATION ${OMPL_SCOPE_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/ompl_scopeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/ompl_scopeConfig.cmake ${CMAKE_BINARY_DIR}/ompl_scopeConfigVersion.cmake
  DESTINATION ${OMPL_SCOPE_CMAKE_DIR})
