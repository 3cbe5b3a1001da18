# The Python package: the compiled module _twmock (pybind11, Debian's
# pybind11-dev) over twcore, mock and pipelines, and the pure-Python package
# python/twmock/ around it. The build tree holds an importable package in
# ${CMAKE_BINARY_DIR}/python (PYTHONPATH=build/python); `cmake --install`
# puts it where Python_EXECUTABLE finds it, and `pip install .` (setup.py)
# builds the target _twmock alone for the wheel (docs/PYTHON.md).
set(pkg_dir ${CMAKE_BINARY_DIR}/python/twmock)
file(GLOB module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(_twmock ${module_sources})
target_link_libraries(_twmock PRIVATE pipelines_campaign)
# Public headers only (pipelines/include); the generated version header.
target_include_directories(_twmock PRIVATE ${TWMOCK_GENERATED_DIR})
add_dependencies(_twmock twmock_version_header)
set_target_properties(_twmock PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${pkg_dir})

# The pure-Python package, its stubs and PEP 561 marker (pip's wheel holds the same files).
file(GLOB py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/twmock/*.py ${CMAKE_CURRENT_SOURCE_DIR}/twmock/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/twmock/py.typed)
set(py_outputs)
foreach(src IN LISTS py_sources)
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${pkg_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${pkg_dir}/${name}
                     DEPENDS ${src} COMMENT "twmock python: ${name}")
  list(APPEND py_outputs ${pkg_dir}/${name})
endforeach()
add_custom_target(twmock_python_package ALL DEPENDS ${py_outputs})
add_dependencies(_twmock twmock_python_package)

# Where Python_EXECUTABLE looks for packages (Debian's python3: /usr/local/lib/python3.X/dist-packages).
if(NOT TWMOCK_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE site OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(TWMOCK_PYTHON_INSTALL_DIR ${site} CACHE PATH "Where cmake --install puts the twmock Python package")
endif()
install(TARGETS _twmock LIBRARY DESTINATION ${TWMOCK_PYTHON_INSTALL_DIR}/twmock)
install(FILES ${py_sources} DESTINATION ${TWMOCK_PYTHON_INSTALL_DIR}/twmock)
