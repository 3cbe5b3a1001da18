# Catch2 v2 tests mirror the source tree: tests/<lib>/test_<unit>.cpp.
# Tags: [analytic] [property] [differential] [input] ...; tests tagged
# [.][science] are long scientific checks, run by the ctest label "science"
# (scripts/science.sh), not by the default suite.
find_package(Catch2 2 REQUIRED)

add_library(twmock_catch_main STATIC support/catch_main.cpp support/test_support.cpp)
target_link_libraries(twmock_catch_main PUBLIC Catch2::Catch2)
target_include_directories(twmock_catch_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(twmock_catch_main PUBLIC
  TWMOCK_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TWMOCK_BINARY_DIR="${CMAKE_BINARY_DIR}")

include(support/layering.cmake)

# twmock_test(<name> SOURCES <files...> LIBS <targets...>)
function(twmock_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE twmock_catch_main ${ARG_LIBS})
  add_test(NAME ${name} COMMAND ${name})
  if(CMAKE_CURRENT_LIST_DIR STREQUAL "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/twcore")
    twmock_require_layer_deferred(${name} twcore)  # support/layering.cmake
  endif()
  add_test(NAME ${name}_science COMMAND ${name} "[science]")
  set_tests_properties(${name}_science PROPERTIES LABELS science)
  # An executable with no [science] test exits non-zero on an empty match:
  # treat "No test cases matched" as a skip, not a failure.
  set_tests_properties(${name}_science PROPERTIES SKIP_REGULAR_EXPRESSION "No test cases matched")
  if("address" IN_LIST TWMOCK_SANITIZE)
    # OpenMPI's one-off allocations are not leaks of ours (support/lsan.supp);
    # the slow unwinder lets the suppressions see through its plugins' frames.
    set_tests_properties(${name} ${name}_science PROPERTIES ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/support/lsan.supp:print_suppressions=0:fast_unwind_on_malloc=0")
  endif()
endfunction()

# One list per component, tests/<lib>/<component>.cmake, each calling twmock_test().
file(GLOB test_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cmake)
list(FILTER test_lists EXCLUDE REGEX "/bench/")
foreach(list_file IN LISTS test_lists)
  include(${list_file})
endforeach()

if(TWMOCK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
