# libsh backend tests
sh_lang_test(sh_target_test target_test.cpp)
sh_lang_machine_test(sh_backend_test backend_test.cpp)
sh_lang_machine_test(sh_lowering_test lowering_test.cpp)
sh_lang_machine_test(sh_listings_compile_test listings_compile_test.cpp)
# The producer version artifacts must record: the project's VERSION file.
target_compile_definitions(sh_backend_test PRIVATE SH_PROJECT_VERSION="${PROJECT_VERSION}")
