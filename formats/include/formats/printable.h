// Text safe to print (formats/SPEC.md, section 2, "Strings"): the names and
// strings of an artifact are UTF-8 without control characters, which the
// reader checks (rule string-text); anything else that reaches a message or
// a terminal (a scene's JSON keys, a hand-written manifest) is escaped.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

namespace formats {

namespace detail {

// The length of the UTF-8 sequence at s[i] and its code point, or 0 when the
// bytes there are not well-formed UTF-8 (overlong forms, surrogates and code
// points above U+10FFFF are not).
inline size_t utf8_sequence(std::string_view s, size_t i, uint32_t& cp) {
  const auto b = [&](size_t k) { return static_cast<uint8_t>(s[i + k]); };
  const uint8_t c = b(0);
  size_t n;
  uint32_t lo = 0x80, hi = 0xBF;  // the range of the second byte
  if (c < 0x80) {
    cp = c;
    return 1;
  } else if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
    cp = c & 0x1Fu;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    cp = c & 0x0Fu;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    cp = c & 0x07u;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    const uint8_t x = b(k);
    if (x < (k == 1 ? lo : 0x80u) || x > (k == 1 ? hi : 0xBFu)) return 0;
    cp = (cp << 6) | (x & 0x3Fu);
  }
  return n;
}

inline bool is_control(uint32_t cp) { return cp < 0x20 || (cp >= 0x7F && cp <= 0x9F); }

inline std::string hex_byte(uint8_t b) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", b);
  return buf;
}

}  // namespace detail

// Why `s` is not printable text (not UTF-8, or a control character), naming
// the byte; nullopt when it is UTF-8 without control characters.
inline std::optional<std::string> text_problem(std::string_view s) {
  for (size_t i = 0; i < s.size();) {
    uint32_t cp = 0;
    const size_t n = detail::utf8_sequence(s, i, cp);
    if (n == 0)
      return "byte " + std::to_string(i) + " (" + detail::hex_byte(static_cast<uint8_t>(s[i])) +
             ") is not part of a UTF-8 character";
    if (detail::is_control(cp))
      return "byte " + std::to_string(i) + " is the control character U+" +
             [&] {
               char buf[8];
               std::snprintf(buf, sizeof buf, "%04X", static_cast<unsigned>(cp));
               return std::string(buf);
             }();
    i += n;
  }
  return std::nullopt;
}

// `s` with every control character and every byte that is not part of a
// UTF-8 character written as \xNN (a backslash stays a backslash): safe to
// write to a terminal or a log. `keep_newlines` keeps '\n' (for text of
// several lines).
inline std::string printable(std::string_view s, bool keep_newlines = false) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size();) {
    uint32_t cp = 0;
    const size_t n = detail::utf8_sequence(s, i, cp);
    if (n == 0 || (detail::is_control(cp) && !(keep_newlines && cp == '\n'))) {
      const size_t bad = n == 0 ? 1 : n;
      for (size_t k = 0; k < bad; ++k) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(static_cast<uint8_t>(s[i + k])));
        out += buf;
      }
      i += bad;
      continue;
    }
    out.append(s.substr(i, n));
    i += n;
  }
  return out;
}

}  // namespace formats
