# libFuzzer targets (clang only; built inside the sanitizer build, ./run fuzz runs them).
# The code under fuzz gets libFuzzer's coverage instrumentation; the rest of the sanitizer build
# does not, so that its tests keep their speed.
foreach(t mscale_core mscale_io mscale_multiscale mscale_tools)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

add_library(mscale_fuzz_input STATIC fuzz_input.cpp)

function(mscale_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(${name} PRIVATE mscale_fuzz_input ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

mscale_fuzz_target(fuzz_scan_readers mscale_io)
mscale_fuzz_target(fuzz_config mscale_core)
mscale_fuzz_target(fuzz_option_parsers mscale_tools)
mscale_fuzz_target(fuzz_analysis_store mscale_tools ${HDF5_C_LIBRARIES})

add_executable(make_fuzz_seeds make_fuzz_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE mscale_io)
set_target_properties(make_fuzz_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)

# Every input that once crashed a target stays a test: each target runs its regression
# inputs once (-runs=0 executes a corpus without mutating it).
foreach(t fuzz_scan_readers fuzz_config fuzz_option_parsers fuzz_analysis_store)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    add_test(NAME fuzz.regressions.${t} COMMAND ${t} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  endif()
endforeach()

# The mutation campaign of real files through the CLI, a short fixed one (./run fuzz runs longer).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME fuzz.cli_mutations
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/mutate_cli.py --mscale $<TARGET_FILE:mscale_cli>
                   --data ${MSCALE_DATA_DIR} --out ${CMAKE_BINARY_DIR}/fuzz/mutations --mutants 12 --seed 1)
  set_tests_properties(fuzz.cli_mutations PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1800)
endif()
