# The paper's listings: they compile, their IR and disassembly are as
# expected, and they compute the paper's formulas on the machine.
sh_lang_test(sh_listings_ir_test listings_ir_test.cpp)
sh_lang_machine_test(sh_listings_machine_test listings_machine_test.cpp)
target_link_libraries(sh_listings_machine_test PRIVATE formats)
sh_lang_test(sh_listings_golden_test listings_golden_test.cpp)
sh_lang_test(sh_listings_target_test listings_target_test.cpp)
sh_lang_machine_test(sh_agreement_test agreement_test.cpp)
target_link_libraries(sh_agreement_test PRIVATE formats)
