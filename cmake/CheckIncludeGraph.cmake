# Checks that #include arrows between the project's modules point down only, so that a
# lower level never depends on a higher one (docs/architecture.md §1):
#   core < {data, envs, nn, tabular} < algos < exp < report < {tools, python, examples, fuzz, bench}
# exp runs experiments and report reads what they wrote, so an arrow from exp to report (an experiment
# that needs a report to run) fails like any other arrow up.
# An arrow from a module to a higher one, or between two different modules of the same level, fails
# the check. Prints the module graph with the number of #include lines per arrow.
#   cmake -DSOURCE_DIR=<tree> -P cmake/CheckIncludeGraph.cmake
#
# Which module a file belongs to: include/thor/<m>/, src/<m>/ and tests/<m>/ belong to <m> (so
# tests/fuzz/ to fuzz); tests/testing/ (the shared test harnesses) to core; tools/, python/,
# examples/, fuzz/, bench/ are their own top-level modules. Other folders under tests/ (e.g. this
# check's own fixtures) are not scanned. Which module an include names: "thor/<m>/..." is <m>;
# "<m>/..." (a private header under src/ or tests/) is <m>; "testing/..." is core; anything else (a
# header next to the file) is ignored.
cmake_minimum_required(VERSION 3.20)
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "usage: cmake -DSOURCE_DIR=<tree> -P CheckIncludeGraph.cmake")
endif()

set(level_core 0)
set(level_data 1)
set(level_envs 1)
set(level_nn 1)
set(level_tabular 1)
set(level_algos 2)
set(level_exp 3)
set(level_report 4)
set(top_modules tools python examples fuzz bench)
foreach(top IN LISTS top_modules)
  set(level_${top} 5)
endforeach()
set(library_modules core data envs nn tabular algos exp report)

# the module of the file at `rel` (relative to SOURCE_DIR) in ${out}, empty when not scanned
function(file_module rel out)
  set(m "")
  if(rel MATCHES "^include/thor/([^/]+)/")
    set(m ${CMAKE_MATCH_1})
  elseif(rel MATCHES "^include/")
    set(m "?")
  elseif(rel MATCHES "^src/([^/]+)/")
    set(m ${CMAKE_MATCH_1})
  elseif(rel MATCHES "^src/")
    set(m "?")
  elseif(rel MATCHES "^tests/testing/")
    set(m core)
  elseif(rel MATCHES "^tests/([^/]+)/")
    if(CMAKE_MATCH_1 IN_LIST library_modules OR CMAKE_MATCH_1 IN_LIST top_modules)
      set(m ${CMAKE_MATCH_1})
    endif()
  elseif(rel MATCHES "^(tools|python|examples|fuzz|bench)/")
    set(m ${CMAKE_MATCH_1})
  endif()
  set(${out} "${m}" PARENT_SCOPE)
endfunction()

# the module an include path names in ${out}, empty when it names none
function(include_module path out)
  set(m "")
  if(path MATCHES "^thor/([^/]+)/")
    set(m ${CMAKE_MATCH_1})
  elseif(path MATCHES "^testing/")
    set(m core)
  elseif(path MATCHES "^([^/]+)/")
    if(CMAKE_MATCH_1 IN_LIST library_modules
       AND (EXISTS "${SOURCE_DIR}/src/${path}" OR EXISTS "${SOURCE_DIR}/tests/${path}"))
      set(m ${CMAKE_MATCH_1})
    endif()
  endif()
  set(${out} "${m}" PARENT_SCOPE)
endfunction()

set(patterns "")
foreach(dir include src tools python examples tests fuzz bench)
  foreach(ext h hpp cc cpp inc)
    list(APPEND patterns "${SOURCE_DIR}/${dir}/*.${ext}")
  endforeach()
endforeach()
file(GLOB_RECURSE files LIST_DIRECTORIES false RELATIVE "${SOURCE_DIR}" ${patterns})
list(SORT files)

set(edges "")
set(violations "")
set(scanned 0)
foreach(rel IN LISTS files)
  file_module("${rel}" from)
  if(from STREQUAL "")
    continue()
  endif()
  if(NOT DEFINED level_${from})
    list(APPEND violations "${rel}: module '${from}' has no level in cmake/CheckIncludeGraph.cmake")
    continue()
  endif()
  math(EXPR scanned "${scanned} + 1")
  file(STRINGS "${SOURCE_DIR}/${rel}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"[^\"]+\"")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*" "\\1" path "${line}")
    include_module("${path}" to)
    if(to STREQUAL "")
      continue()
    endif()
    set(edge "${from} -> ${to}")
    if(NOT DEFINED count_${from}_${to})
      set(count_${from}_${to} 0)
      list(APPEND edges "${from}|${to}")
    endif()
    math(EXPR count_${from}_${to} "${count_${from}_${to}} + 1")
    if(from STREQUAL to)
      continue()
    endif()
    if(NOT DEFINED level_${to})
      list(APPEND violations "${rel}: includes \"${path}\" of unknown module '${to}'")
    elseif(level_${to} GREATER level_${from})
      list(APPEND violations
           "${rel}: includes \"${path}\": ${edge} points up (level ${level_${from}} -> ${level_${to}})")
    elseif(level_${to} EQUAL level_${from})
      list(APPEND violations
           "${rel}: includes \"${path}\": ${edge} joins two modules of level ${level_${to}}")
    endif()
  endforeach()
endforeach()

# the graph, by level of the including module, then by name
list(SORT edges)
set(report "include graph of ${scanned} files (arrow: #include lines)")
foreach(lvl 0 1 2 3 4 5)
  foreach(pair IN LISTS edges)
    string(REPLACE "|" ";" ends "${pair}")
    list(GET ends 0 a)
    list(GET ends 1 b)
    if(level_${a} EQUAL lvl)
      string(APPEND report "\n  ${a} -> ${b}: ${count_${a}_${b}}")
    endif()
  endforeach()
endforeach()
message("${report}")

list(LENGTH violations n)
if(n GREATER 0)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "include graph: ${n} forbidden arrow(s):\n  ${text}")
endif()
message("include graph: every arrow points down")
