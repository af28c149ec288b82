# The Python module `sbcorla`: the extension `_sbcorla` (pybind11) and the pure-Python package
# around it, assembled in ${CMAKE_BINARY_DIR}/python/sbcorla so that
# PYTHONPATH=${CMAKE_BINARY_DIR}/python imports it from the build tree.
set(SBCORLA_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/sbcorla)

pybind11_add_module(_sbcorla MODULE src/module.cpp src/convert.cpp src/solve.cpp src/learned.cpp)
target_link_libraries(_sbcorla PRIVATE sbcorla)
# The static layers' symbols stay inside the module (no clash with other extensions).
target_link_options(_sbcorla PRIVATE -Wl,--exclude-libs,ALL)
target_compile_definitions(_sbcorla PRIVATE SBCORLA_VERSION="${PROJECT_VERSION}")
set_target_properties(_sbcorla PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SBCORLA_PYTHON_PACKAGE_DIR})

# The pure-Python files, copied beside the extension at every build.
set(package_files __init__.py _sbcorla.pyi py.typed)
set(copied)
foreach(f IN LISTS package_files)
  add_custom_command(OUTPUT ${SBCORLA_PYTHON_PACKAGE_DIR}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/sbcorla/${f}
                             ${SBCORLA_PYTHON_PACKAGE_DIR}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sbcorla/${f})
  list(APPEND copied ${SBCORLA_PYTHON_PACKAGE_DIR}/${f})
endforeach()
add_custom_target(sbcorla_python ALL DEPENDS _sbcorla ${copied})
