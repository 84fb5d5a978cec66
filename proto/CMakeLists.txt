# Generated protobuf code for the wire and storage schema; nothing hand-written lives here.
add_library(ribo_proto STATIC ribo/v1/ribo.proto ribo/v1/neat.proto ribo/v1/protocol.proto ribo/v1/sweep.proto
  ribo/v1/report.proto ribo/v1/claims.proto ribo/v1/live.proto)
protobuf_generate(TARGET ribo_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(ribo_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR} ${Protobuf_INCLUDE_DIRS})
target_link_libraries(ribo_proto PUBLIC protobuf::libprotobuf)
set_target_properties(ribo_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
