# The Python module pcl_decoration (pybind11, docs/design.md §7): one translation unit on the core
# library (no pcl_io, no VTK: importing it loads neither), installed where Debian's python3 looks,
# lib/python3/dist-packages under the prefix.
# Debian's interpreter is the one that reads that folder (and has python3-numpy); a python3 met
# earlier on PATH (a pyenv or virtual environment) may have neither: prefer it unless one is given.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  if(PCL_DECORATION_BUILD_TESTS)
    # Its test must fail, not skip, where the module cannot be built.
    message(FATAL_ERROR "The Python module needs pybind11 and the Python headers: apt-get install pybind11-dev python3-dev (or -DPCL_DECORATION_BUILD_PYTHON=OFF).")
  endif()
  message(WARNING "pybind11 or the Python headers not found (apt-get install pybind11-dev python3-dev): the Python module is not built.")
  return()
endif()

pybind11_add_module(pcl_decoration_python pcl_decoration_module.cpp)
target_link_libraries(pcl_decoration_python PRIVATE pcl_decoration)
target_compile_options(pcl_decoration_python PRIVATE -Wall -Wextra)
set(PCL_DECORATION_PYTHON_DIR lib/python3/dist-packages)
# The installed module finds the installed libraries relative to itself.
file(RELATIVE_PATH PCL_DECORATION_PYTHON_TO_LIB ${CMAKE_INSTALL_PREFIX}/${PCL_DECORATION_PYTHON_DIR}
     ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(pcl_decoration_python PROPERTIES OUTPUT_NAME pcl_decoration
  INSTALL_RPATH "$ORIGIN/${PCL_DECORATION_PYTHON_TO_LIB}")
install(TARGETS pcl_decoration_python LIBRARY DESTINATION ${PCL_DECORATION_PYTHON_DIR})
# The interpreter the module is built for (the test runs it).
set(PCL_DECORATION_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
