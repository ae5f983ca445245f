# libsh language tests: types, operators, attributes, control constructs.
sh_lang_test(sh_language_test language_test.cpp)
sh_lang_test(sh_control_test control_test.cpp)
