# The Python binding: a pure-Python package (ctypes over libeom.so), so
# nothing is compiled here.  From the build tree:
#   . build/python-env.sh && /usr/bin/python3 -c "import eom"
# (PYTHONPATH=bindings/python, EOM_LIBRARY=<the built libeom.so>).
#
# Installed into EOM_INSTALL_PYTHONDIR (relative to the prefix) when set,
# else: lib/python3/dist-packages for the prefix /usr (Debian's directory
# for the distribution's pure-Python packages, on python3's sys.path), and
# lib/python3.X/dist-packages otherwise (X: the minor version of
# EOM_PYTHON_EXECUTABLE; for /usr/local this is Debian python3's site
# directory; for other prefixes add it to PYTHONPATH).  The installed
# package finds the installed libeom through _libdir.py, written here.
include(${CMAKE_CURRENT_SOURCE_DIR}/EomPython.cmake)

if(EOM_INSTALL_PYTHONDIR)
  set(EOM_PYTHON_DEST ${EOM_INSTALL_PYTHONDIR})
elseif(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(EOM_PYTHON_DEST lib/python3/dist-packages)
else()
  set(EOM_PYTHON_MINOR "")
  if(EOM_PYTHON_EXECUTABLE)
    execute_process(COMMAND ${EOM_PYTHON_EXECUTABLE} -c
                    "import sys; print('%d.%d' % sys.version_info[:2])"
                    OUTPUT_VARIABLE EOM_PYTHON_MINOR OUTPUT_STRIP_TRAILING_WHITESPACE
                    RESULT_VARIABLE rc ERROR_QUIET)
    if(NOT rc EQUAL 0)
      set(EOM_PYTHON_MINOR "")
    endif()
  endif()
  if(EOM_PYTHON_MINOR)
    set(EOM_PYTHON_DEST lib/python${EOM_PYTHON_MINOR}/dist-packages)
  else()
    set(EOM_PYTHON_DEST lib/python3/dist-packages)
  endif()
endif()

# The path from the installed package to the installed libeom.
if(IS_ABSOLUTE ${EOM_PYTHON_DEST} OR IS_ABSOLUTE ${CMAKE_INSTALL_LIBDIR})
  set(EOM_PYTHON_LIBDIR ${CMAKE_INSTALL_FULL_LIBDIR})
else()
  file(RELATIVE_PATH EOM_PYTHON_LIBDIR /prefix/${EOM_PYTHON_DEST}/eom /prefix/${CMAKE_INSTALL_LIBDIR})
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/_libdir.py
     "# Written by cmake: where libeom is installed, from this package's folder.\n"
     "LIBDIR_FROM_PACKAGE = \"${EOM_PYTHON_LIBDIR}\"\n")

install(DIRECTORY eom DESTINATION ${EOM_PYTHON_DEST} COMPONENT python
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_libdir.py DESTINATION ${EOM_PYTHON_DEST}/eom
        COMPONENT python)
message(STATUS "Python binding: installed into <prefix>/${EOM_PYTHON_DEST}")

# eom.study needs libeom-study (built with HDF5): where it is in the build tree.
if(TARGET eom_study)
  list(APPEND EOM_PYTHON_BUILD_ENV "EOM_STUDY_LIBRARY=$<TARGET_FILE:eom_study>")
endif()

# . build/python-env.sh: the package and the built library for a shell.
string(REPLACE ";" "\"\nexport \"" EOM_PYTHON_ENV_LINES "${EOM_PYTHON_BUILD_ENV}")
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/python-env.sh
     CONTENT "# Source this file: the eom Python package from the build tree.\nexport \"${EOM_PYTHON_ENV_LINES}\"\n")
