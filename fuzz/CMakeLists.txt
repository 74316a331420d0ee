# libFuzzer targets (issue 7). Built with clang only, by scripts/fuzz.sh in
# build-fuzz/: each fuzzer compiles the few src/ files it needs directly, with
# -fsanitize=fuzzer,address,undefined, instead of linking the GCC-built module
# libraries (their instrumentation and C++ runtime would not match), and none
# of them pulls in OpenVDB's library (the hit finders use its header-only Vec3).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ISOCUT_BUILD_FUZZERS needs clang++: configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "(scripts/fuzz.sh does)")
endif()

set(ISOCUT_FUZZ_SANITIZERS "fuzzer,address,undefined" CACHE STRING "-fsanitize= list for the fuzzers")

#   isocut_fuzzer(NAME SOURCES <src/ paths> LIBS <targets>)
function(isocut_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  list(TRANSFORM F_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/src/)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp ${F_SOURCES})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(fuzz_${name} PRIVATE -g -O1 -UNDEBUG -fsanitize=${ISOCUT_FUZZ_SANITIZERS} -fno-omit-frame-pointer
                                              -fno-sanitize-recover=undefined)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=${ISOCUT_FUZZ_SANITIZERS})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
endfunction()

set(_reader_sources volume/file_bytes.cpp volume/gzip.cpp volume/voxel_type.cpp volume/dense_volume.cpp
                    volume/value_scan.cpp volume/geometry_check.cpp volume/raw_reader.cpp)
# value_scan.cpp's Highway kernels (libhwy's run-time target choice).
set(_reader_libs ZLIB::ZLIB hwy::hwy)

isocut_fuzzer(raw SOURCES ${_reader_sources} LIBS ${_reader_libs})
isocut_fuzzer(nrrd SOURCES ${_reader_sources} volume/nrrd_reader.cpp LIBS ${_reader_libs})
isocut_fuzzer(stanford SOURCES ${_reader_sources} volume/stanford_reader.cpp LIBS ${_reader_libs})
isocut_fuzzer(metaimage SOURCES ${_reader_sources} volume/header_text.cpp volume/metaimage_reader.cpp
              LIBS ${_reader_libs})
isocut_fuzzer(vti SOURCES ${_reader_sources} volume/header_text.cpp volume/base64.cpp volume/vti_reader.cpp
              LIBS ${_reader_libs})
isocut_fuzzer(vtk SOURCES ${_reader_sources} volume/header_text.cpp volume/vtk_legacy_reader.cpp
              LIBS ${_reader_libs})
isocut_fuzzer(scene SOURCES scene/scene_file.cpp scene/json_reader.cpp scene/hit_finder_spec.cpp util/atomic_file.cpp
              LIBS nlohmann_json::nlohmann_json glm::glm)
isocut_fuzzer(ibuf SOURCES hitbuffer/ibuf_file.cpp hitbuffer/hit_buffer.cpp util/atomic_file.cpp)
isocut_fuzzer(hits SOURCES intersect/exact_hits.cpp intersect/linear_hits.cpp intersect/sampled_hits.cpp
              intersect/ray_cubic.cpp intersect/hit_finder.cpp)

# The OpenVDB headers for math::Vec3 (header only; no library linked).
get_target_property(_vdb_includes OpenVDB::openvdb INTERFACE_INCLUDE_DIRECTORIES)
if(_vdb_includes)
  target_include_directories(fuzz_hits SYSTEM PRIVATE ${_vdb_includes})
endif()
