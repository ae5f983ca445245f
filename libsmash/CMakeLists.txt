# libsmash: the SMASH simulator (issue "libsmash"). Depends on formats only.
# Not implemented yet: the target exists so the layering is fixed from the start.
add_library(smash INTERFACE)
target_include_directories(smash INTERFACE include)
target_link_libraries(smash INTERFACE formats)
