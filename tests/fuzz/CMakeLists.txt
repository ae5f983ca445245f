# libFuzzer targets (clang, -DSH_FUZZ=ON). ./test.sh runs each for a bounded
# time from a seed corpus of the golden files; a crash found becomes a case
# in tests/regression/ that stays forever.
foreach(name fuzz_smb fuzz_asm fuzz_manifest)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE formats)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()

add_executable(fuzz_execute fuzz_execute.cpp)
target_link_libraries(fuzz_execute PRIVATE smash formats)
target_link_options(fuzz_execute PRIVATE -fsanitize=fuzzer)

# Random valid programs through both engines (compiles native code per input).
add_executable(fuzz_native fuzz_native.cpp)
target_link_libraries(fuzz_native PRIVATE smash formats)
target_include_directories(fuzz_native PRIVATE ${PROJECT_SOURCE_DIR}/tests/native ${PROJECT_SOURCE_DIR}/libsmash/src
                                               ${CMAKE_BINARY_DIR}/libsmash/generated)
target_compile_definitions(fuzz_native PRIVATE SH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_options(fuzz_native PRIVATE -fsanitize=fuzzer)

# The scene reader, OBJ meshes through it, and image files through the
# texture loader (issue 23).
foreach(name fuzz_scene fuzz_obj fuzz_image)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE smash formats)
  target_compile_definitions(${name} PRIVATE SH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
