# Layering guard for the test targets (DESIGN.md, "twcore knows nothing of
# particles"): twmock_require_layer(<target> LAYER twcore) fails the
# configure step if <target> links, directly or through any library it links,
# a target of a layer above: mock (mock, mock_*) or pipelines (pipelines_*).
# twmock_test() calls it, deferred to the end of tests/ so that links added
# after the call count too, for every test declared in tests/twcore/. twcore's tests build on their own analytic maps
# (tests/twcore/analytic_bar_maps.hpp), so linking mock again is an error here
# rather than a silent hole in the test of the layering.
function(_twmock_collect_links target out_var)
  set(seen ${${out_var}})
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    if(NOT TARGET ${t} OR t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${t})
    get_target_property(type ${t} TYPE)
    set(links "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(direct ${t} LINK_LIBRARIES)
      if(direct)
        list(APPEND links ${direct})
      endif()
    endif()
    get_target_property(iface ${t} INTERFACE_LINK_LIBRARIES)
    if(iface)
      list(APPEND links ${iface})
    endif()
    foreach(l IN LISTS links)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" l "${l}")
      list(APPEND todo ${l})
    endforeach()
  endwhile()
  set(${out_var} ${seen} PARENT_SCOPE)
endfunction()

function(twmock_require_layer target)
  cmake_parse_arguments(ARG "" "LAYER" "" ${ARGN})
  if(NOT ARG_LAYER STREQUAL "twcore")
    message(FATAL_ERROR "twmock_require_layer(${target}): unknown LAYER '${ARG_LAYER}' (known: twcore)")
  endif()
  set(reached "")
  _twmock_collect_links(${target} reached)
  foreach(t IN LISTS reached)
    if(t MATCHES "^(mock|mock_.*|pipelines_.*)$")
      message(FATAL_ERROR "${target} is a twcore test and must not link ${t}: twcore knows nothing of "
                          "particles or campaigns (DESIGN.md); build its maps with tests/twcore/analytic_bar_maps.hpp")
    endif()
  endforeach()
endfunction()

# Run the check when tests/ has been processed (the target's links are final).
function(twmock_require_layer_deferred target layer)
  cmake_language(EVAL CODE
    "cmake_language(DEFER CALL twmock_require_layer [[${target}]] LAYER ${layer})")
endfunction()
