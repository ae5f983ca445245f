# formats: the contract between compiler and machine.
add_library(formats
  src/isa.cpp
  src/module.cpp
  src/packet.cpp
  src/smb_read.cpp
  src/smb_write.cpp
  src/validate.cpp
  src/text.cpp
  src/manifest.cpp
  src/file_io.cpp
  src/limits.cpp
  src/math/transcendental.cpp
  src/math/fma.cpp
  src/math/noise.cpp
  src/math/fp_env.cpp
)
target_include_directories(formats PUBLIC include)
target_link_libraries(formats PUBLIC nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto ZLIB::ZLIB)
sh_warnings(formats)
# The meaning of the opcodes (include/formats/semantics) is IEEE arithmetic
# with no contraction into fused multiply-adds and no fast-math, in formats
# and in every target that includes its definitions: the machine, the
# compiler, the tools and users' generators (fp_env.h checks the rest).
target_compile_options(formats PUBLIC -ffp-contract=off -fno-fast-math)
set_target_properties(formats PROPERTIES POSITION_INDEPENDENT_CODE ON)
