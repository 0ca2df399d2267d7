# The Python module `learn2drive` (pybind11; Debian: pybind11-dev, python3-dev). Built against the
# Debian python3 the plotting scripts use (L2D_PYTHON, tools/CMakeLists.txt); installed into
# P/${L2D_PYTHON_INSTALL_DIR} (default lib/python3.X/site-packages: add it to PYTHONPATH).
if(NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE ${L2D_PYTHON})
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found (Debian: pybind11-dev): the Python module learn2drive is not built")
  return()
endif()
message(STATUS "pybind11 ${pybind11_VERSION}, Python ${Python_VERSION}: building the Python module learn2drive")

# NO_EXTRAS: no link-time optimisation or stripping (slow links, and the tests compare numbers).
pybind11_add_module(l2d_python MODULE NO_EXTRAS learn2drive_module.cpp)
set_target_properties(l2d_python PROPERTIES OUTPUT_NAME learn2drive)
target_link_libraries(l2d_python PRIVATE l2d_controller l2d_warnings)

execute_process(COMMAND ${Python_EXECUTABLE} -c
                  "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '/', 'base': '/'}).lstrip('/'))"
                OUTPUT_VARIABLE L2D_PYTHON_SITE_DEFAULT OUTPUT_STRIP_TRAILING_WHITESPACE)
set(L2D_PYTHON_INSTALL_DIR "${L2D_PYTHON_SITE_DEFAULT}" CACHE STRING
    "Where cmake --install puts the Python module, relative to the prefix")
l2d_install_runpath(L2D_PY_RUNPATH ${L2D_PYTHON_INSTALL_DIR})
set_target_properties(l2d_python PROPERTIES INSTALL_RPATH "${L2D_PY_RUNPATH}")
install(TARGETS l2d_python LIBRARY DESTINATION ${L2D_PYTHON_INSTALL_DIR})
# Type stubs beside the module as the stub-only package learn2drive-stubs (PEP 561), where mypy,
# pyright and editors look for them (mypy ignores a lone learn2drive.pyi in site-packages);
# tests/python/stubs_test.py keeps them equal to the bindings.
install(FILES learn2drive.pyi DESTINATION ${L2D_PYTHON_INSTALL_DIR}/learn2drive-stubs RENAME __init__.pyi)
