# The Python interpreter of the binding's tests and install layout.
# Included by bindings/python and tests/python (it only sets variables).

# Debian's python3 (with python3-numpy) by default: a python3 found first on
# PATH may be another build (pyenv ...) without numpy.
if(EXISTS /usr/bin/python3)
  set(EOM_PYTHON_DEFAULT /usr/bin/python3)
else()
  find_program(EOM_PYTHON_DEFAULT NAMES python3 python)
endif()
set(EOM_PYTHON_EXECUTABLE "${EOM_PYTHON_DEFAULT}" CACHE FILEPATH
    "Python 3 interpreter (with numpy) for the binding's tests")

# The environment in which the package is used from the build tree.
set(EOM_PYTHON_BUILD_ENV
    "PYTHONPATH=${PROJECT_SOURCE_DIR}/bindings/python"
    "EOM_LIBRARY=$<TARGET_FILE:eom>"
    "PYTHONDONTWRITEBYTECODE=1")
if(EOM_SANITIZE)
  # The tests skip themselves: a sanitized libeom needs the sanitizer
  # runtime preloaded into the interpreter, which the tests do not do.
  list(APPEND EOM_PYTHON_BUILD_ENV "EOM_SANITIZED=1")
endif()
