# stubs: the generator main() of the stub mainline (issue "shc build"). Not implemented yet.
add_library(sh_stubs INTERFACE)
target_include_directories(sh_stubs INTERFACE include)
target_link_libraries(sh_stubs INTERFACE sh)
