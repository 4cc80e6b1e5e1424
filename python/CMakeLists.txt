# The Python package `thor`: the pybind11 extension _thor and the pure-Python files of python/thor/,
# assembled in <build>/python/thor so that PYTHONPATH=<build>/python imports it.
# NO_EXTRAS: no LTO (the thor library it links is not LTO-built), symbols hidden below
pybind11_add_module(_thor MODULE NO_EXTRAS _thor/module.cc _thor/envs.cc _thor/python_env.cc _thor/train.cc _thor/data.cc)
target_link_libraries(_thor PRIVATE thor thor_options)
target_include_directories(_thor PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set(thor_python_dir ${PROJECT_BINARY_DIR}/python/thor)
set_target_properties(_thor PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${thor_python_dir} CXX_VISIBILITY_PRESET hidden
                                       VISIBILITY_INLINES_HIDDEN ON)

file(GLOB thor_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/thor/*.py)
set(thor_python_copies "")
foreach(source IN LISTS thor_python_sources)
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${thor_python_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${thor_python_dir}/${name}
                     DEPENDS ${source})
  list(APPEND thor_python_copies ${thor_python_dir}/${name})
endforeach()
add_custom_target(thor_python ALL DEPENDS ${thor_python_copies} _thor)

if(THOR_BUILD_TESTS)
  # the pytest suite (python/tests) with the built package and the CLI it compares against
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES LABELS integration TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;THOR_CLI=$<TARGET_FILE:thor_cli>")
endif()
