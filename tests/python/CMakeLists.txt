# python/ribo with pytest (Debian's python3-pytest, python3-pandas, python3-protobuf), and the
# analysis notebook executed as a reader would run it (jupyter nbconvert --execute).
set(ribo_python_env
  PYTHONPATH=${PROJECT_SOURCE_DIR}/python RIBO_PYTHON_PROTO=${PROJECT_BINARY_DIR}/python
  RIBO_MASTER=$<TARGET_FILE:ribo-master>)
add_test(NAME python_ribo
  COMMAND ${CMAKE_COMMAND} -E env ${ribo_python_env}
    /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_ribo PROPERTIES LABELS multiprocess TIMEOUT 300)
