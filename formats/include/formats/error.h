// Errors of the formats layer.
//
// A FormatError is a user error: a bad artifact, a bad text program, a bad
// manifest. It names the rule that was broken (a stable kebab-case id that
// tests and docs/errors.md refer to), where (the source name, the section and
// the byte offset, or the line and column of a text form) and what to do.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace formats {

class FormatError : public std::runtime_error {
 public:
  // `where` is already formatted ("phong.smb: byte 0x1c (section CODE level 1)").
  FormatError(std::string rule, std::string where, std::string what)
      : std::runtime_error(where.empty() ? what + " [" + rule + "]"
                                         : where + ": " + what + " [" + rule + "]"),
        rule_(std::move(rule)),
        where_(std::move(where)),
        what_(std::move(what)) {}

  const std::string& rule() const { return rule_; }
  const std::string& where() const { return where_; }
  const std::string& detail() const { return what_; }

 private:
  std::string rule_, where_, what_;
};

}  // namespace formats
