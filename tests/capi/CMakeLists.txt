# Tests of the C ABI (libsmash.so, smash.h) and of its hosts: the C++ test
# of every entry point, the C host examples/hosts/c/render_phong.c, the
# Python package python/, and the check that the C++, C and Python hosts
# render the Phong sphere to the same bytes.
include(GoogleTest)

# The artifacts the tests load: the Phong pair, and the Julia pair whose
# manifest does not describe phong.smb.
set(CAPI_ARTIFACTS ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
set(capi_artifacts)
foreach(name phong julia)
  set(out ${CAPI_ARTIFACTS}/${name}.smb)
  add_custom_command(OUTPUT ${out} ${CAPI_ARTIFACTS}/${name}.json
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CAPI_ARTIFACTS}
    COMMAND ${SH_SHC_TOOL} asm ${PROJECT_SOURCE_DIR}/examples/asm/${name}.sasm -o ${out}
    DEPENDS ${SH_SHC_TOOL_DEPENDS} ${PROJECT_SOURCE_DIR}/examples/asm/${name}.sasm
    COMMENT "Assembling ${name}.sasm for the C ABI tests")
  list(APPEND capi_artifacts ${out})
endforeach()
add_custom_target(capi_artifacts ALL DEPENDS ${capi_artifacts})

# (a) Every entry point, misuse included. Links only the shared library.
add_executable(capi_test capi_test.cpp)
target_link_libraries(capi_test PRIVATE smash_c smash GTest::gtest_main Threads::Threads nlohmann_json::nlohmann_json)
target_compile_definitions(capi_test PRIVATE CAPI_ARTIFACTS="${CAPI_ARTIFACTS}" SH_PROJECT_VERSION="${PROJECT_VERSION}")
add_dependencies(capi_test capi_artifacts)
sh_warnings(capi_test)
gtest_discover_tests(capi_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "capi.")

# The header is plain C11: compile it alone, pedantic, as a C program.
add_library(capi_header_c OBJECT header_c11.c)
target_link_libraries(capi_header_c PRIVATE smash_c)
set_target_properties(capi_header_c PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(capi_header_c PRIVATE -pedantic -Wall -Wextra -Werror)

# (b) The C host.
add_executable(render_phong_c ${PROJECT_SOURCE_DIR}/examples/hosts/c/render_phong.c)
target_link_libraries(render_phong_c PRIVATE smash_c m)
set_target_properties(render_phong_c PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(render_phong_c PRIVATE -pedantic -Wall -Wextra -Werror -Wshadow -Wconversion
                       -Wno-sign-conversion -ffp-contract=off)
add_dependencies(render_phong_c capi_artifacts)

add_test(NAME capi_render_phong_c
  COMMAND render_phong_c ${CAPI_ARTIFACTS}/phong.smb ${CAPI_ARTIFACTS}/phong.json
          ${CMAKE_CURRENT_BINARY_DIR}/render_phong_c.png 128 2)

# A Python process can load an ASan-built libsmash.so only with the ASan
# runtime preloaded, and libstdc++ with it (else ASan's __cxa_throw
# interceptor finds no real __cxa_throw: the library is dlopen'ed later).
set(capi_python_env
  SMASH_LIBRARY=$<TARGET_FILE:smash_c>
  SMASH_SHC=$<TARGET_FILE:shc>
  SMASH_PHONG_SPHERE=$<TARGET_FILE:phong_sphere>
  PYTHONPATH=${PROJECT_SOURCE_DIR}/python/src
  # An empty native-code cache: the tests decide which engine may run.
  SMASH_NATIVE_CACHE=${CMAKE_CURRENT_BINARY_DIR}/python-native-cache
  PYTHONDONTWRITEBYTECODE=1)
if(SH_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE capi_libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE capi_libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(capi_libasan "${capi_libasan}" REALPATH)
  get_filename_component(capi_libstdcxx "${capi_libstdcxx}" REALPATH)
  list(APPEND capi_python_env LD_PRELOAD=${capi_libasan}:${capi_libstdcxx} ASAN_OPTIONS=detect_leaks=0)
endif()

# (c) The C++ example, the C host and the Python host write the same PNG.
add_test(NAME capi_hosts_identical
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hosts_identical.sh $<TARGET_FILE:shc> $<TARGET_FILE:phong_sphere>
          $<TARGET_FILE:render_phong_c> ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/identical)
set_tests_properties(capi_hosts_identical PROPERTIES ENVIRONMENT "${capi_python_env}" TIMEOUT 300)

# (d) The Python package's tests.
add_test(NAME capi_python
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
set_tests_properties(capi_python PROPERTIES ENVIRONMENT "${capi_python_env}" TIMEOUT 300)

# (e) pip install ./python works (into a fresh venv, offline): the wheel
# carries libsmash.so, `import smash` renders with no variable set, and
# nothing is left in the tree.
add_test(NAME capi_pip_install
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pip_install_test.sh ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/pip_install $<TARGET_FILE:smash_c> ${CAPI_ARTIFACTS})
set_tests_properties(capi_pip_install PROPERTIES TIMEOUT 300)
# (e') The installed runtime (cmake --install): SONAME, smash.pc, Sh::smash,
# C hosts built with docs/c-host.md's lines, pip install through pkg-config.
add_test(NAME capi_installed_runtime
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/installed_runtime_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/installed_runtime ${CAPI_ARTIFACTS} ${Python3_EXECUTABLE} ${CMAKE_C_COMPILER}
          ${CMAKE_COMMAND})
set_tests_properties(capi_installed_runtime PROPERTIES TIMEOUT 300)
if(SH_SANITIZE)
  # Only the Python processes load the instrumented library without being
  # built with the sanitizers: preload there.
  set_tests_properties(capi_pip_install capi_installed_runtime PROPERTIES
    ENVIRONMENT "SH_TEST_PRELOAD=${capi_libasan}:${capi_libstdcxx};ASAN_OPTIONS=detect_leaks=0")
endif()

# (f) The triggers of docs/errors.md's runtime sections (scenes, the C++
# API, the C ABI): prints `ID<TAB>message` per error; run by the errors_doc
# test (scripts/gen-errors-doc.py --runtime-errors).
add_executable(smash_error_catalogue error_catalogue.cpp)
target_link_libraries(smash_error_catalogue PRIVATE smash_c smash)
target_compile_definitions(smash_error_catalogue PRIVATE SMASH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sh_warnings(smash_error_catalogue)
