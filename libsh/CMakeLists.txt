# libsh: the embedded shading language of the paper and its compiler to
# SMASH. Depends on formats only (never on libsmash).
#   src/frontend  the C++ types, recording of definitions, control parsing
#   src/ir        the IR, its printer, host evaluation of opcodes
#   src/passes    one optimizer pass per file
#   src/backend   target descriptions, lowering, register allocation, codegen
file(GLOB SH_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/frontend/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/ir/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/passes/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/backend/*.cpp)

# The shipped target description, compiled in as a string.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/targets/default.json SH_DEFAULT_TARGET_JSON)
configure_file(src/backend/default_target.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_target.cpp @ONLY)

add_library(sh STATIC ${SH_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/default_target.cpp)
target_include_directories(sh PUBLIC include PRIVATE src)
target_link_libraries(sh PUBLIC formats nlohmann_json::nlohmann_json)
set_target_properties(sh PROPERTIES POSITION_INDEPENDENT_CODE ON)
sh_warnings(sh)
# The producer version artifacts record (the project's VERSION file); on
# codegen.cpp alone, so a new version recompiles one file.
set_property(SOURCE src/backend/codegen.cpp APPEND PROPERTY COMPILE_DEFINITIONS SH_SMASH_VERSION="${PROJECT_VERSION}")
