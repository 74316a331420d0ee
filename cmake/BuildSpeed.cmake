# What keeps rebuilds cheap on two cores (issue 12; docs/TESTING.md has the
# measured stage times).
#
# ccache, when installed, is every build's compiler launcher: a session's own
# builds warm the cache for CI, which runs right after on the same machine but
# in a fresh clone in another folder. So paths are hashed relative to the
# source tree (base_dir) and the working directory is left out of the hash
# (-g builds would otherwise hash it); precompiled headers need the two
# pch sloppinesses, and a fresh clone's new mtimes the two include_file ones.
option(ISOCUT_CCACHE "Use ccache as the compiler launcher when it is installed" ON)
# Precompiled OpenVDB/TBB headers for the modules and tests that include them.
option(ISOCUT_PCH "Precompile the heavy third-party headers" ON)

if(ISOCUT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(ISOCUT_CCACHE_PROGRAM ccache)
  if(ISOCUT_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER
        ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1
        CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
        ${ISOCUT_CCACHE_PROGRAM})
    message(STATUS "isocut: compiling through ${ISOCUT_CCACHE_PROGRAM}")
    # What ccache needs to cache compiles that use a precompiled header: GCC
    # must name the .gch in its preprocessed output. Clang's .pch records the
    # absolute path of the tree it was built in, and ccache hashes it, so in a
    # fresh clone every file using it would miss: clang trees under ccache go
    # without one (measured: a warm cache then serves them all).
    if(ISOCUT_PCH AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      add_compile_options(-fpch-preprocess)
    elseif(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      set(ISOCUT_PCH_OFF_FOR_CCACHE ON)
    endif()
  endif()
endif()

# The headers behind most of the compile time: OpenVDB's grid and tree
# templates (each including unit parses ~200k lines of them) and TBB's.
set(ISOCUT_PCH_HEADERS <openvdb/openvdb.h> <tbb/parallel_for.h> <tbb/blocked_range.h>
                       <tbb/enumerable_thread_specific.h>)

# isocut_pch(TARGET): the first call builds the precompiled header in TARGET;
# later calls reuse that one (their flags match: same options, sanitizers, build
# type), so it is compiled once per build tree rather than once per target.
function(isocut_pch target)
  if(NOT ISOCUT_PCH OR ISOCUT_PCH_OFF_FOR_CCACHE)
    return()
  endif()
  get_property(_owner GLOBAL PROPERTY ISOCUT_PCH_OWNER)
  if(NOT _owner)
    target_precompile_headers(${target} PRIVATE ${ISOCUT_PCH_HEADERS})
    set_property(GLOBAL PROPERTY ISOCUT_PCH_OWNER ${target})
  else()
    target_precompile_headers(${target} REUSE_FROM ${_owner})
  endif()
endfunction()
