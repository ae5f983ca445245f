// The .smb encoder. Deterministic by construction: fields are written in a
// fixed order, strings are padded with zeros, and nothing depends on
// addresses, time or locale.
#include <algorithm>

#include "byte_io.h"
#include "formats/smb.h"

namespace formats {
namespace {

using detail::ByteWriter;

void write_instruction(ByteWriter& w, const Instruction& ins) {
  const OpInfo& info = ins.info();
  w.u32(encoding::word0(ins.op, ins.control));
  int s = 0;
  for (int i = 0; i < info.operand_count; ++i) {
    OperandKind k = info.operands[i];
    if (k == OperandKind::Dst || k == OperandKind::MatDst)
      w.u32(encoding::dst_word(ins.dst));
    else
      w.u32(encoding::src_word(ins.src[s++]));
  }
}

void write_code(ByteWriter& w, const Program& p) {
  w.u32(p.temp_count);
  w.u32(uint32_t(p.code.size()));
  for (const Instruction& ins : p.code) write_instruction(w, ins);
}

void write_layout(ByteWriter& w, const PacketLayout& layout) {
  w.u32(uint32_t(layout.params.size()));
  for (const ParamDecl& p : layout.params) {
    w.u8(uint8_t(p.semantic));
    w.u8(uint8_t(p.storage));
    w.u8(p.components);
    w.u8(uint8_t(p.normalized ? 0 : 1));  // bit 0: integer (unnormalized)
    w.string(p.name);
  }
}

// Appends one section: id, payload size, CRC-32 of the payload, payload.
template <typename Fill>
void section(ByteWriter& out, SectionId id, Fill fill) {
  ByteWriter payload;
  fill(payload);
  payload.pad();
  out.u32(uint32_t(id));
  out.u32(uint32_t(payload.size()));
  out.u32(crc32(payload.bytes()));
  out.bytes().insert(out.bytes().end(), payload.bytes().begin(), payload.bytes().end());
}

}  // namespace

std::vector<uint8_t> encode_smb_unchecked(const Module& m) {
  ByteWriter out;
  for (uint8_t b : {uint8_t(0x00), uint8_t(0x73), uint8_t(0x6D), uint8_t(0x62)}) out.u8(b);  // "\0smb"
  out.u16(kFormatMajor);
  out.u16(kFormatMinor);
  out.u32(0);  // flags
  out.u32(0);  // header size, patched below
  uint32_t sections = 3 + 2 * uint32_t(m.levels.size()) + (m.debug ? 1 : 0);
  out.u32(sections);
  out.u32(0);  // header CRC, patched below
  out.string(m.producer.name);
  out.string(m.producer.version);
  std::vector<Feature> features = required_features(m);
  out.u32(uint32_t(features.size()));
  for (Feature f : features) out.string(std::string(feature_name(f)));
  uint32_t header_size = uint32_t(out.size());
  out.patch_u32(12, header_size);
  out.patch_u32(20, crc32(std::span(out.bytes()).first(header_size)));

  section(out, SectionId::Constants, [&](ByteWriter& w) {
    w.u32(uint32_t(m.constants.size()));
    for (const Vec4& c : m.constants)
      for (float f : c) w.f32(f);
  });
  section(out, SectionId::Bindings, [&](ByteWriter& w) {
    w.u32(uint32_t(m.attributes.size()));
    for (const AttributeBinding& a : m.attributes) {
      w.string(a.name);
      w.u8(uint8_t(a.kind));
      w.u8(uint8_t(a.semantic));
      w.u8(a.components);
      w.u8(uint8_t(a.hidden ? 1 : 0));
      w.u32(a.slot);
    }
    w.u32(uint32_t(m.textures.size()));
    for (const TextureBinding& t : m.textures) {
      w.string(t.name);
      w.u32(t.unit);
      w.u8(uint8_t(t.target));
      w.u8(t.channels);
      w.u16(0);
    }
  });
  section(out, SectionId::Host, [&](ByteWriter& w) { write_code(w, m.host); });
  for (const Level& l : m.levels) {
    section(out, SectionId::Layout, [&](ByteWriter& w) {
      w.u32(l.level);
      write_layout(w, l.inputs);
      write_layout(w, l.outputs);
    });
    section(out, SectionId::Code, [&](ByteWriter& w) {
      w.u32(l.level);
      write_code(w, l.program);
    });
  }
  if (m.debug) {
    section(out, SectionId::Debug, [&](ByteWriter& w) {
      w.u32(uint32_t(m.debug->files.size()));
      for (const std::string& f : m.debug->files) w.string(f);
      w.u32(uint32_t(m.debug->locations.size()));
      for (const DebugLocation& d : m.debug->locations) {
        w.u32(d.level);
        w.u32(d.instruction);
        w.u32(d.file);
        w.u32(d.line);
      }
    });
  }
  return std::move(out.bytes());
}

std::vector<uint8_t> write_smb(const Module& m, std::string_view source_name) {
  std::vector<uint8_t> bytes = encode_smb_unchecked(m);
  ReadOptions options;
  options.source_name = std::string(source_name);
  read_smb(bytes, options);  // one validator for reading and writing
  return bytes;
}

}  // namespace formats
