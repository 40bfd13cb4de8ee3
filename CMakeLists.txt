cmake_minimum_required(VERSION 3.20)
project(vpmhd VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(VPMHD_NATIVE "Compile with -march=native" OFF)
option(VPMHD_TSAN "Build with ThreadSanitizer" OFF)
option(VPMHD_ASAN "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VPMHD_BUILD_TESTS "Build the Catch2 test suite" ON)
option(VPMHD_COUNT_PAIRS "Count the pair driver's candidates per pass (src/geometry/pair_counts.hpp)" OFF)

find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(MPI REQUIRED COMPONENTS C)
# METIS (Debian libmetis-dev) partitions the cell graph over ranks.
find_library(METIS_LIBRARY metis REQUIRED)
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)

add_compile_options(-Wall -Wextra)
if(VPMHD_NATIVE)
  add_compile_options(-march=native)
endif()
if(VPMHD_ASAN)
  # vptr is left out: oneTBB's flow graph casts each finished task to its derived type after
  # destroying it, to hand the memory to its allocator (graph_task::destruct_and_deallocate), and
  # the vptr check reports that cast though nothing is read through it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(VPMHD_COUNT_PAIRS)
  add_compile_definitions(VPMHD_COUNT_PAIRS)
endif()
if(VPMHD_TSAN)
  # Every task graph then runs on the owner queues (tasks/owner_queues.hpp), whose synchronisation
  # the sanitizer sees; oneTBB's flow graph hands memory between threads out of its sight.
  add_compile_options(-fsanitize=thread -g)
  add_compile_definitions(VPMHD_THREAD_SANITIZER)
  add_link_options(-fsanitize=thread)
endif()

# Provenance recorded in snapshots and the timesteps log.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE VPMHD_GIT_REVISION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT VPMHD_GIT_REVISION)
  set(VPMHD_GIT_REVISION "unknown")
else()
  # Configure again when HEAD moves (a commit, a checkout), so the revision a binary reports is
  # the one it was built from.
  execute_process(COMMAND git rev-parse --git-path HEAD
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE _git_head
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND git symbolic-ref -q HEAD
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE _git_ref
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  set(_git_files "${_git_head}")
  if(_git_ref)
    execute_process(COMMAND git rev-parse --git-path "${_git_ref}"
      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE _git_ref_file
      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    list(APPEND _git_files "${_git_ref_file}")
  endif()
  foreach(_f IN LISTS _git_files)
    if(NOT IS_ABSOLUTE "${_f}")
      set(_f "${CMAKE_SOURCE_DIR}/${_f}")
    endif()
    if(EXISTS "${_f}")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_f}")
    endif()
  endforeach()
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
set(VPMHD_COMPILER "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
set(VPMHD_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}")
if(VPMHD_NATIVE)
  string(APPEND VPMHD_FLAGS " -march=native")
endif()
configure_file(src/core/build_info.hpp.in ${CMAKE_BINARY_DIR}/generated/build_info.hpp @ONLY)

file(GLOB_RECURSE VPMHD_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/src/*.cpp ${CMAKE_SOURCE_DIR}/tasks/*.cpp)
list(FILTER VPMHD_SOURCES EXCLUDE REGEX ".*/src/app/main\\.cpp$")

add_library(vpmhd_core STATIC ${VPMHD_SOURCES})
target_include_directories(vpmhd_core PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}
  ${CMAKE_BINARY_DIR}/generated)
target_include_directories(vpmhd_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(vpmhd_core PUBLIC TBB::tbb yaml-cpp ${HDF5_C_LIBRARIES} MPI::MPI_C ${METIS_LIBRARY})
target_include_directories(vpmhd_core SYSTEM PRIVATE ${METIS_INCLUDE_DIR})
# The C API only: Open MPI's deprecated C++ bindings would need their own library.
target_compile_definitions(vpmhd_core PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)

add_executable(vpmhd src/app/main.cpp)
target_link_libraries(vpmhd PRIVATE vpmhd_core)

if(VPMHD_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 REQUIRED)
  include(ParseAndAddCatchTests)
  file(GLOB VPMHD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  add_executable(vpmhd_tests ${VPMHD_TEST_SOURCES})
  target_link_libraries(vpmhd_tests PRIVATE vpmhd_core Catch2::Catch2)
  target_include_directories(vpmhd_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(vpmhd_tests PRIVATE
    VPMHD_BINARY="$<TARGET_FILE:vpmhd>" VPMHD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(vpmhd_tests vpmhd)
  set(PARSE_CATCH_TESTS_ADD_TARGET_IN_TEST_NAME OFF)
  # A ctest entry whose name matches no Catch2 test must fail, not pass silently.
  set(AdditionalCatchParameters -w NoTests)
  ParseAndAddCatchTests(vpmhd_tests)
endif()

# The independent finite-volume MHD references (tests/reference, docs/reference.md): the 2D mesh
# solver writing HDF5, and the 1D solver writing CSV. Not linked to vpmhd_core on purpose.
add_executable(vpmhd_reference tests/reference/make_reference.cpp)
target_include_directories(vpmhd_reference PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests)
target_include_directories(vpmhd_reference SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(vpmhd_reference PRIVATE TBB::tbb ${HDF5_C_LIBRARIES})
if(MPI_C_FOUND)
  target_link_libraries(vpmhd_reference PRIVATE MPI::MPI_C)
endif()
if(VPMHD_BUILD_TESTS)
  target_compile_definitions(vpmhd_tests PRIVATE VPMHD_REFERENCE_BINARY="$<TARGET_FILE:vpmhd_reference>")
  add_dependencies(vpmhd_tests vpmhd_reference)
endif()

# The verification driver's quick mode: runs, errors against fresh references, JSON and charts,
# end to end; its exit status is the completeness check of its verify.json.
if(VPMHD_BUILD_TESTS)
  add_test(NAME "verify.py --quick runs the speed and accuracy pipeline end to end"
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/examples/verify/verify.py --quick
      --out ${CMAKE_BINARY_DIR}/verify_quick --vpmhd $<TARGET_FILE:vpmhd>
      --reference-bin $<TARGET_FILE:vpmhd_reference>)
  set_tests_properties("verify.py --quick runs the speed and accuracy pipeline end to end"
    PROPERTIES LABELS "validation;verify" TIMEOUT 900)
  # Ranks against one rank (tests/mpi/test_mpi.py), through mpirun, oversubscribed.
  foreach(_s direct cg vp ep)
    add_test(NAME "mpi ${_s} on 2 and 3 ranks is bitwise the 1-rank run, MFM and MFV, individual steps"
      COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/mpi/test_mpi.py identity --scheme ${_s}
        --vpmhd $<TARGET_FILE:vpmhd> --mpirun ${MPIEXEC_EXECUTABLE})
    set_tests_properties("mpi ${_s} on 2 and 3 ranks is bitwise the 1-rank run, MFM and MFV, individual steps"
      PROPERTIES LABELS "mpi" TIMEOUT 600 RUN_SERIAL TRUE)
  endforeach()
  foreach(_c conservation migration restart ics errors)
    add_test(NAME "mpi ${_c}" COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/mpi/test_mpi.py ${_c}
      --vpmhd $<TARGET_FILE:vpmhd> --mpirun ${MPIEXEC_EXECUTABLE})
    set_tests_properties("mpi ${_c}" PROPERTIES LABELS "mpi" TIMEOUT 600 RUN_SERIAL TRUE)
  endforeach()
  add_test(NAME "the Orszag-Tang centre diagnostic measures known hot spots"
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/test_centre.py)
  set_tests_properties("the Orszag-Tang centre diagnostic measures known hot spots" PROPERTIES LABELS "unit;verify")
  add_test(NAME "kill -9 at every harmful place and at random moments, restart, bitwise the uninterrupted run"
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/kill_trials.py --vpmhd $<TARGET_FILE:vpmhd>
      --work ${CMAKE_BINARY_DIR}/kill_trials)
  set_tests_properties("kill -9 at every harmful place and at random moments, restart, bitwise the uninterrupted run"
    PROPERTIES LABELS "integration;restart;long" TIMEOUT 600)
endif()

# The core's arithmetic rate and memory bandwidth with this build's flags, for the roofline of
# docs/performance.md (examples/bench/roofline.py).
add_executable(vpmhd_machine examples/bench/machine.cpp)
find_package(Threads REQUIRED)
target_link_libraries(vpmhd_machine PRIVATE Threads::Threads)
