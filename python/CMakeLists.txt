# The Python package `uavplan` (docs/python.md): the compiled core _uavplan and the
# pure-Python layer beside it, assembled in <build>/python/uavplan so that
# PYTHONPATH=<build>/python imports it from the build tree, and installed where the
# interpreter found (/usr/bin/python3 by default, see the presets) imports packages.
find_package(pybind11 2.10 CONFIG REQUIRED)  # found with FindPython at the top level

# NO_EXTRAS: no link-time optimisation, whose GCC 12 link step warns falsely on std::string
# (-Wstringop-overflow) and takes longer than the module's compile.
pybind11_add_module(uavplan_python MODULE NO_EXTRAS bindings/uavplan_module.cpp)
set_target_properties(uavplan_python PROPERTIES
  OUTPUT_NAME _uavplan
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/uavplan)
target_link_libraries(uavplan_python PRIVATE uavplan $<BUILD_INTERFACE:uavplan_compile_options>)
# pybind11's own headers trip -Wshadow and friends; they are a system library here.
target_include_directories(uavplan_python SYSTEM PRIVATE ${pybind11_INCLUDE_DIRS})

set(uavplan_python_sources __init__.py _errors.py _scenario_dict.py _uavplan.pyi py.typed)
foreach(file ${uavplan_python_sources})
  configure_file(uavplan/${file} ${CMAKE_CURRENT_BINARY_DIR}/uavplan/${file} COPYONLY)
endforeach()

# Where this interpreter imports packages from under the install prefix: Debian's
# python3 reads <prefix>/lib/python3.X/dist-packages for /usr/local and /usr alike;
# elsewhere the standard scheme's site-packages.
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import sys, sysconfig; v = '%d.%d' % sys.version_info[:2]; print('lib/python%s/dist-packages' % v if any(p.endswith('dist-packages') for p in sys.path) else sysconfig.get_path('platlib', 'posix_prefix', vars={'base': '', 'platbase': ''}).lstrip('/'))"
  OUTPUT_VARIABLE uavplan_python_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
set(UAVPLAN_PYTHON_INSTALL_DIR ${uavplan_python_platlib} CACHE STRING
    "Install directory of the uavplan Python package, relative to the prefix")
install(TARGETS uavplan_python LIBRARY DESTINATION ${UAVPLAN_PYTHON_INSTALL_DIR}/uavplan)
foreach(file ${uavplan_python_sources})
  install(FILES uavplan/${file} DESTINATION ${UAVPLAN_PYTHON_INSTALL_DIR}/uavplan)
endforeach()
