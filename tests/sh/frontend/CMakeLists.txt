# libsh language tests: types, operators, attributes, control constructs.
sh_lang_test(sh_language_test language_test.cpp)
sh_lang_test(sh_control_test control_test.cpp)

# The triggers of docs/errors.md's shader-definition sections (run by the
# errors_doc test through scripts/gen-errors-doc.py --sh-errors).
add_executable(sh_error_catalogue error_catalogue.cpp)
target_link_libraries(sh_error_catalogue PRIVATE sh)
sh_warnings(sh_error_catalogue)
