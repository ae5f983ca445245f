# shc: the command-line toolchain (asm, dis, validate, info, render; later build, bench).
add_executable(shc src/main.cpp src/commands_formats.cpp src/commands_render.cpp)
target_include_directories(shc PRIVATE src)
target_link_libraries(shc PRIVATE formats smash CLI11::CLI11)
target_compile_definitions(shc PRIVATE SH_SMASH_VERSION="${PROJECT_VERSION}")
sh_warnings(shc)
install(TARGETS shc)
