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
)
target_include_directories(formats PUBLIC include)
target_link_libraries(formats PUBLIC nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto ZLIB::ZLIB)
sh_warnings(formats)
set_target_properties(formats PROPERTIES POSITION_INDEPENDENT_CODE ON)
