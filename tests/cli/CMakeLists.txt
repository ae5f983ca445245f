# End-to-end tests of the shc command line, and the JSON Schema check of
# every manifest the project writes.
add_test(NAME shc_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shc_cli_test.sh $<TARGET_FILE:shc> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work ${Python3_EXECUTABLE} $<TARGET_FILE:manifest_test>)

# The opcode table of formats/SPEC.md is generated from isa.def.
add_test(NAME spec_opcode_table
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/gen-spec-opcodes.py --check ${PROJECT_SOURCE_DIR}/formats/SPEC.md)

# docs/errors.md lists every message with its trigger; this runs them all.
# It checks text, not memory safety, and its shc build triggers compile
# generators (slow with sanitizer flags): the plain build runs it.
if(NOT SH_SANITIZE)
  add_test(NAME errors_doc
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/gen-errors-doc.py --shc $<TARGET_FILE:shc>
            --sh-errors $<TARGET_FILE:sh_error_catalogue> --runtime-errors $<TARGET_FILE:smash_error_catalogue>
            --check ${PROJECT_SOURCE_DIR}/docs/errors.md)
endif()

# shc build: C++ shader sources to artifacts through the stub mainline.
add_test(NAME shc_build
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shc_build_test.sh $<TARGET_FILE:shc> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/build_work $<TARGET_FILE:image_bits_equal>)

# The CMake package: install, then build examples/cmake-project against it.
add_test(NAME cmake_project
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cmake_project_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/cmake_project_work ${CMAKE_COMMAND})

# shc bench: the speed/accuracy table, CSV, JSON and plot.
add_test(NAME shc_bench
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shc_bench_test.sh $<TARGET_FILE:shc> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/bench_work ${Python3_EXECUTABLE} $<TARGET_FILE:image_bits_equal>)

# Native code: shc build / shc native, both engines on every example scene.
add_test(NAME shc_native
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shc_native_test.sh $<TARGET_FILE:shc> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/native_work $<TARGET_FILE:image_bits_equal>)

# scripts/common.sh's sh_build reconfigures a folder configured with other
# options (./test.sh tests the build it asks for), and only such a folder.
add_test(NAME sh_build_options
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sh_build_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sh_build_work)
