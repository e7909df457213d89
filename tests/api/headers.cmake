# Header self-containment: one generated translation unit per public header (everything under
# ompl_scope/ except detail/ folders), each including only that header (twice, for the guard),
# all compiled into test_headers, whose test_headers.cpp checks that no public header includes a
# private one. Included from the top-level CMakeLists.txt after the test targets exist.
if(TARGET test_headers)
  file(GLOB_RECURSE OMPL_SCOPE_PUBLIC_HEADERS CONFIGURE_DEPENDS
       RELATIVE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/ompl_scope/*.h)
  list(FILTER OMPL_SCOPE_PUBLIC_HEADERS EXCLUDE REGEX "/detail/")
  foreach(rel ${OMPL_SCOPE_PUBLIC_HEADERS})
    string(MAKE_C_IDENTIFIER ${rel} id)
    set(tu ${CMAKE_BINARY_DIR}/header_tus/${id}.cpp)
    # file(GENERATE) rewrites only on change, so reconfiguring does not rebuild every TU.
    file(GENERATE OUTPUT ${tu} CONTENT "#include \"${rel}\"\n#include \"${rel}\"\n")
    target_sources(test_headers PRIVATE ${tu})
  endforeach()
  list(LENGTH OMPL_SCOPE_PUBLIC_HEADERS n)
  target_compile_definitions(test_headers PRIVATE OMPL_SCOPE_PUBLIC_HEADER_COUNT=${n})
  target_compile_options(test_headers PRIVATE -Wall -Wextra)
endif()
