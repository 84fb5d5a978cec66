# Generated protobuf code for the wire and storage schema; nothing hand-written lives here.
add_library(ribo_proto STATIC ribo/v1/ribo.proto ribo/v1/neat.proto ribo/v1/protocol.proto ribo/v1/sweep.proto
  ribo/v1/report.proto ribo/v1/claims.proto ribo/v1/live.proto)
protobuf_generate(TARGET ribo_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(ribo_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR} ${Protobuf_INCLUDE_DIRS})
target_link_libraries(ribo_proto PUBLIC protobuf::libprotobuf)
set_target_properties(ribo_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The same messages for Python (python/ribo reads genomes and checkpoints with them):
# build/python/ribo/v1/*_pb2.py.
set(ribo_proto_names ribo neat protocol sweep report claims live)
set(ribo_python_out ${PROJECT_BINARY_DIR}/python)
set(ribo_proto_sources)
set(ribo_python_modules)
foreach(name IN LISTS ribo_proto_names)
  list(APPEND ribo_proto_sources ${CMAKE_CURRENT_SOURCE_DIR}/ribo/v1/${name}.proto)
  list(APPEND ribo_python_modules ${ribo_python_out}/ribo/v1/${name}_pb2.py)
endforeach()
add_custom_command(
  OUTPUT ${ribo_python_modules}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ribo_python_out}
  COMMAND protobuf::protoc --python_out=${ribo_python_out} -I ${CMAKE_CURRENT_SOURCE_DIR}
    ${ribo_proto_sources}
  DEPENDS ${ribo_proto_sources}
  COMMENT "Python modules of the schema")
add_custom_target(ribo_proto_python ALL DEPENDS ${ribo_python_modules})
