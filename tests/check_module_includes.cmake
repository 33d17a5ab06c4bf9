# build.module_includes: every #include of a module's sources, and of each module's test, is
# reachable through the CMake dependencies declared for it. Every module shares the include
# folder lib/, so an include the dependencies do not cover still compiles, and links as long as
# something else brings the library in; this test makes the omission fail instead.
#
#   cmake -DSOURCE_DIR=<source tree> -DDEPS_FILE=<build>/mscale_module_deps.cmake -P check_module_includes.cmake
#
# DEPS_FILE is written at configure time (CMakeLists.txt): MSCALE_MODULES, and for each module
# MSCALE_PUBLIC_<m> / MSCALE_PRIVATE_<m>, for each test MSCALE_TEST_LIBS_<m>. The rules are
# CMake's own:
# - a .cpp of module M may include what M links (PUBLIC or PRIVATE), and what those targets
#   link PUBLIC, transitively;
# - a .h of M is seen by M's users, so it may include only what M links PUBLIC, transitively;
# - a test file may include what its LIBS link, transitively through PUBLIC;
# - "mscale/<other>/..." needs mscale_<other>; a few third-party headers need their target
#   (TBB, Eigen, HDF5, cairo, OpenVDB, METIS, libdeflate, cpp-httplib, abseil); other includes are not checked.
# A module may also not include a folder that is not a module. A source listed in
# MSCALE_PLUGIN_SOURCES is built into a module loaded at run time (dlopen), not into its
# folder's library: it may include only what that module links, and no other mscale module.
# And the algorithm modules compute, they do not write files (DESIGN §1): only io itself and app,
# the run-and-write layer above them, include the HDF5 store (mscale/io/hdf5_store.h, or the io
# headers that include it: store_layout.h, store_attributes.h, scale_label.h).
cmake_minimum_required(VERSION 3.20)
foreach(v SOURCE_DIR DEPS_FILE)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_module_includes: pass -D${v}=...")
  endif()
endforeach()
include(${DEPS_FILE})

# Header prefix -> the target that provides it.
set(third_party
  "tbb/=TBB::tbb"
  "oneapi/tbb=TBB::tbb"
  "Eigen/=Eigen3::Eigen"
  "hdf5.h=HDF5::HDF5"
  "cairo=PkgConfig::mscale_cairo"
  "openvdb/=OpenVDB::openvdb"
  "metis.h=METIS::METIS"
  "libdeflate.h=PkgConfig::mscale_deflate"
  "httplib.h=PkgConfig::mscale_httplib"
  "absl/=absl::flat_hash_map")

# The targets reachable from `direct` through PUBLIC links of the modules (a third-party target
# is a leaf: nothing here includes what it links).
function(reachable out)
  set(seen "")
  set(todo ${ARGN})
  while(todo)
    list(POP_FRONT todo t)
    if(t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${t})
    if(t MATCHES "^mscale_(.+)$" AND CMAKE_MATCH_1 IN_LIST MSCALE_MODULES)
      list(APPEND todo ${MSCALE_PUBLIC_${CMAKE_MATCH_1}})
    endif()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

set(problems "")
# Checks every include of `file` against `allowed`; `who` names the rule in the message.
function(check_file file allowed who)
  file(STRINGS ${file} lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
  file(RELATIVE_PATH rel ${SOURCE_DIR} ${file})
  foreach(line IN LISTS lines)
    if(NOT line MATCHES "#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"]")
      continue()
    endif()
    set(inc ${CMAKE_MATCH_1})
    set(need "")
    if(inc MATCHES "^mscale/([^/]+)/")
      set(other ${CMAKE_MATCH_1})
      if(NOT other IN_LIST MSCALE_MODULES)
        list(APPEND problems "${rel}: includes <${inc}>, but ${other} is not a module (mscale_module in CMakeLists.txt)")
        set(problems ${problems} PARENT_SCOPE)
        continue()
      endif()
      set(need mscale_${other})
    else()
      foreach(pair IN LISTS third_party)
        string(REPLACE "=" ";" pair ${pair})
        list(GET pair 0 prefix)
        list(GET pair 1 target)
        string(FIND "${inc}" "${prefix}" at)
        if(at EQUAL 0)
          set(need ${target})
          break()
        endif()
      endforeach()
    endif()
    if(need AND NOT need IN_LIST allowed)
      list(APPEND problems "${rel}: includes <${inc}>, but ${who} does not reach ${need}")
    endif()
  endforeach()
  set(problems ${problems} PARENT_SCOPE)
endfunction()

# Every folder of lib/mscale is a module.
file(GLOB entries LIST_DIRECTORIES true RELATIVE ${SOURCE_DIR}/lib/mscale ${SOURCE_DIR}/lib/mscale/*)
foreach(e IN LISTS entries)
  if(IS_DIRECTORY ${SOURCE_DIR}/lib/mscale/${e} AND NOT e IN_LIST MSCALE_MODULES)
    list(APPEND problems "lib/mscale/${e}/ is not declared with mscale_module in CMakeLists.txt")
  endif()
endforeach()

set(store_users io app)
set(checked 0)
foreach(m IN LISTS MSCALE_MODULES)
  if(NOT m IN_LIST store_users)
    file(GLOB own ${SOURCE_DIR}/lib/mscale/${m}/*.cpp ${SOURCE_DIR}/lib/mscale/${m}/*.h)
    foreach(f IN LISTS own)
      file(STRINGS ${f} store_includes
           REGEX "#[ \t]*include[ \t]*[<\"]mscale/io/(hdf5_store|store_layout|store_attributes|scale_label).h[>\"]")
      if(store_includes)
        file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
        list(APPEND problems "${rel}: includes the HDF5 store (${store_includes}): only io and app read and write stores")
      endif()
    endforeach()
  endif()
  reachable(for_sources mscale_${m} ${MSCALE_PUBLIC_${m}} ${MSCALE_PRIVATE_${m}})
  reachable(for_headers mscale_${m} ${MSCALE_PUBLIC_${m}})
  file(GLOB sources ${SOURCE_DIR}/lib/mscale/${m}/*.cpp)
  file(GLOB headers ${SOURCE_DIR}/lib/mscale/${m}/*.h)
  foreach(plugin IN LISTS MSCALE_PLUGIN_SOURCES)  # built into a loaded module of their own, below
    list(REMOVE_ITEM sources ${SOURCE_DIR}/lib/mscale/${plugin})
  endforeach()
  foreach(f IN LISTS sources)
    check_file(${f} "${for_sources}" "mscale_${m} (PUBLIC and PRIVATE)")
    math(EXPR checked "${checked} + 1")
  endforeach()
  foreach(f IN LISTS headers)
    check_file(${f} "${for_headers}" "mscale_${m} PUBLIC")
    math(EXPR checked "${checked} + 1")
  endforeach()
endforeach()

# A loaded module's source (lib/mscale/volume/vdb_module.cpp): what its own target links, and
# its own header (vdb_module.h), and no other mscale header.
foreach(plugin IN LISTS MSCALE_PLUGIN_SOURCES)
  get_filename_component(name ${plugin} NAME_WE)
  get_filename_component(folder ${plugin} DIRECTORY)
  set(file ${SOURCE_DIR}/lib/mscale/${plugin})
  file(STRINGS ${file} own REGEX "#[ \t]*include[ \t]*[<\"]mscale/")
  foreach(line IN LISTS own)
    if(NOT line MATCHES "[<\"]mscale/${folder}/${name}\\.h[>\"]")
      list(APPEND problems "lib/mscale/${plugin}: a loaded module includes only its own header of mscale, not ${line}")
    endif()
  endforeach()
  check_file(${file} "${MSCALE_PLUGIN_LIBS_${name}};mscale_${folder}" "the loaded module ${name}")
  math(EXPR checked "${checked} + 1")
endforeach()

foreach(t IN LISTS MSCALE_TESTS)
  reachable(for_test ${MSCALE_TEST_LIBS_${t}})
  file(GLOB files ${SOURCE_DIR}/tests/${t}/*.cpp ${SOURCE_DIR}/tests/${t}/*.h)
  foreach(f IN LISTS files)
    check_file(${f} "${for_test}" "test_${t} (LIBS ${MSCALE_TEST_LIBS_${t}})")
    math(EXPR checked "${checked} + 1")
  endforeach()
endforeach()

if(problems)
  list(LENGTH problems n)
  list(JOIN problems "\n  " text)
  message(FATAL_ERROR "check_module_includes: ${n} include(s) not covered by the declared dependencies:\n  ${text}")
endif()
message(STATUS "check_module_includes: ${checked} files, every include covered by the declared dependencies")
