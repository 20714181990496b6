# The sonodem Python package: the compiled module _sonodem plus the pure-Python layer, assembled in
# ${PROJECT_BINARY_DIR}/python/sonodem so that the tests import it from the build tree, and
# installed (component "python") into Debian's site directory for /usr/bin/python3.
pybind11_add_module(_sonodem MODULE NO_EXTRAS
  src/module.cpp
  src/py_case.cpp
  src/py_pairs.cpp
  src/py_volume.cpp
)
target_link_libraries(_sonodem PRIVATE sonodem_config sonodem_core)
set(SONODEM_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/sonodem)
set_target_properties(_sonodem PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${SONODEM_PYTHON_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

# The pure-Python files and the Table 1 data that sonodem.validate() reads by default.
file(GLOB _py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sonodem/*.py)
foreach(f ${_py_files})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${SONODEM_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()
foreach(f pairs.toml table1.csv)
  configure_file(${PROJECT_SOURCE_DIR}/examples/gonzalez2003/${f} ${SONODEM_PYTHON_PACKAGE_DIR}/data/${f} COPYONLY)
endforeach()

execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(SONODEM_PYTHON_INSTALL_DIR ${_site} CACHE PATH "Where `make python` installs the sonodem package")
install(TARGETS _sonodem LIBRARY DESTINATION ${SONODEM_PYTHON_INSTALL_DIR}/sonodem COMPONENT python)
install(FILES ${_py_files} DESTINATION ${SONODEM_PYTHON_INSTALL_DIR}/sonodem COMPONENT python)
install(DIRECTORY ${SONODEM_PYTHON_PACKAGE_DIR}/data DESTINATION ${SONODEM_PYTHON_INSTALL_DIR}/sonodem COMPONENT python)
