# examples: sample programs. For now the hand-assembled SMASH programs in
# asm/, assembled into the build tree by the `examples` target (and by
# ./run.sh into out/); later issues add the paper's C++ shaders.
file(GLOB SH_EXAMPLE_ASM CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/asm/*.sasm)
set(outputs)
foreach(src ${SH_EXAMPLE_ASM})
  get_filename_component(name ${src} NAME_WE)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name}.smb)
  add_custom_command(OUTPUT ${out} ${CMAKE_CURRENT_BINARY_DIR}/${name}.json
    COMMAND ${SH_SHC_TOOL} asm ${src} -o ${out}
    DEPENDS ${SH_SHC_TOOL_DEPENDS} ${src}
    COMMENT "Assembling ${name}.sasm")
  list(APPEND outputs ${out})
endforeach()
add_custom_target(examples ALL DEPENDS ${outputs})

# A host program rendering the hand-assembled Phong pair through the sm* API.
add_executable(phong_sphere render/phong_sphere.cpp)
target_include_directories(phong_sphere PRIVATE render)
target_link_libraries(phong_sphere PRIVATE smash formats glm::glm)
sh_warnings(phong_sphere)
add_subdirectory(tools)
