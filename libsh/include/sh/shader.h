// Shader definitions and the control constructs (sections 2 and 4).
//
//   ShShader phong1 = SH_BEGIN_SHADER(1) { ... } SH_END_SHADER;
//
// Statements between the two are recorded; control keywords are recorded
// as tokens and parsed by recursive descent when the shader ends. Host
// C++ loops and ifs simply run while the shader is defined: they unroll
// and specialize it (section 5.2.2).
#pragma once

#include <memory>
#include <source_location>
#include <string>
#include <vector>

#include "sh/generic.h"

namespace sh {

namespace detail {
struct ShaderDef;
}

// A defined shader: one program for one pipeline level.
class ShShader {
 public:
  ShShader() = default;
  explicit ShShader(std::shared_ptr<detail::ShaderDef> d) : def_(std::move(d)) {}

  bool defined() const { return def_ != nullptr; }
  int level() const;
  // The parsed program (before optimization). Throws DefinitionError if
  // the definition has not ended.
  const ir::Program& program() const;
  // The name used in messages and manifests ("level 1 shader at f.cpp:12"
  // unless set).
  const std::string& name() const;
  ShShader& set_name(std::string n);
  const std::shared_ptr<detail::ShaderDef>& def() const { return def_; }

 private:
  std::shared_ptr<detail::ShaderDef> def_;
};

ShShader shBeginShader(int level, std::source_location l = std::source_location::current());
void shEndShader(std::source_location l = std::source_location::current());
// Drops the definition being recorded, if any: after a DefinitionError
// was caught in the middle of a definition.
inline void shAbandonShader() { detail::abandon_definition(); }
// Binds a shader to its level; compile_bound() (sh/compile.h) builds the
// bound shaders into one artifact.
void shBindShader(const ShShader& s, std::source_location l = std::source_location::current());

// A condition: a 1-tuple, nonzero is true.
struct ShCondition {
  detail::Ref ref;
  ir::SourceLoc loc;
  template <Semantic S>
  ShCondition(const ShGeneric<1, S>& c, std::source_location l = std::source_location::current())
      : ref(c.ref()), loc(detail::to_loc(l)) {}
};

namespace detail {
enum TokenKind : int {
  kTokIf = 1,
  kTokElseIf,
  kTokElse,
  kTokEndIf,
  kTokWhile,
  kTokEndWhile,
  kTokDo,
  kTokUntil,
  kTokFor,
  kTokEndFor,
  kTokBreak,
};
}  // namespace detail

inline void shIF(const ShCondition& c) { detail::control_token(detail::kTokIf, &c.ref, c.loc); }
inline void shELSEIF(const ShCondition& c) { detail::control_token(detail::kTokElseIf, &c.ref, c.loc); }
inline void shELSE(std::source_location l = std::source_location::current()) {
  detail::control_token(detail::kTokElse, nullptr, detail::to_loc(l));
}
inline void shENDIF(std::source_location l = std::source_location::current()) {
  detail::control_token(detail::kTokEndIf, nullptr, detail::to_loc(l));
}
inline void shWHILE(const ShCondition& c) { detail::control_token(detail::kTokWhile, &c.ref, c.loc); }
inline void shENDWHILE(std::source_location l = std::source_location::current()) {
  detail::control_token(detail::kTokEndWhile, nullptr, detail::to_loc(l));
}
inline void shDO(std::source_location l = std::source_location::current()) {
  detail::control_token(detail::kTokDo, nullptr, detail::to_loc(l));
}
inline void shUNTIL(const ShCondition& c) { detail::control_token(detail::kTokUntil, &c.ref, c.loc); }
inline void shFOR(const ShCondition& c) { detail::control_token(detail::kTokFor, &c.ref, c.loc); }
inline void shENDFOR(std::source_location l = std::source_location::current()) {
  detail::control_token(detail::kTokEndFor, nullptr, detail::to_loc(l));
}
inline void shBREAK(std::source_location l = std::source_location::current()) {
  detail::control_token(detail::kTokBreak, nullptr, detail::to_loc(l));
}

}  // namespace sh

// The paper's macros (section 2). A condition that is evaluated again on
// every iteration (WHILE, UNTIL, FOR) or only on the else path (ELSEIF) is
// bracketed by a mark, so its instructions can be moved where they belong.
#define SH_BEGIN_SHADER(level) ::sh::shBeginShader(level);
#define SH_END_SHADER ::sh::shEndShader();
#define SH_IF(cond) ::sh::shIF(cond);
#define SH_ELSEIF(cond) ::sh::detail::mark_condition(); ::sh::shELSEIF(cond);
#define SH_ELSE ::sh::shELSE();
#define SH_ENDIF ::sh::shENDIF();
#define SH_WHILE(cond) ::sh::detail::mark_condition(); ::sh::shWHILE(cond);
#define SH_ENDWHILE ::sh::shENDWHILE();
#define SH_DO ::sh::shDO();
#define SH_UNTIL(cond) ::sh::detail::mark_condition(); ::sh::shUNTIL(cond);
#define SH_FOR(init, cond, inc) { init; ::sh::detail::mark_condition(); ::sh::shFOR(cond); inc; ::sh::detail::for_body();
#define SH_ENDFOR ::sh::shENDFOR(); }
#define SH_BREAK ::sh::shBREAK();
