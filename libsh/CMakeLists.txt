# libsh: the embedded shading language and its compiler (issue "libsh").
# Depends on formats only. Not implemented yet.
add_library(sh INTERFACE)
target_include_directories(sh INTERFACE include)
target_link_libraries(sh INTERFACE formats)
