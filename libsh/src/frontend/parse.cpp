// The recursive-descent parser of a definition's token stream (section 2 of
// the paper): instructions and control keywords become an ir::Program
// over structured control flow.
//
//   block  := { INSTR | if | while | do | for | BREAK }
//   if     := IF block { MARK cond ELSEIF block } [ ELSE block ] ENDIF
//   while  := MARK cond WHILE block ENDWHILE
//   do     := DO block MARK cond UNTIL
//   for    := MARK cond FOR inc FORBODY block ENDFOR
//
// where `cond` and `inc` are instructions only. The condition of a loop is
// computed again at the top (WHILE, FOR) or bottom (UNTIL) of each
// iteration; an ELSEIF condition only on the else path.
#include <unordered_map>

#include "frontend/shader_def.h"
#include "sh/error.h"
#include "sh/shader.h"

namespace sh::detail {

namespace {

using formats::Opcode;

const char* token_name(int kind) {
  switch (kind) {
    case kTokIf: return "SH_IF";
    case kTokElseIf: return "SH_ELSEIF";
    case kTokElse: return "SH_ELSE";
    case kTokEndIf: return "SH_ENDIF";
    case kTokWhile: return "SH_WHILE";
    case kTokEndWhile: return "SH_ENDWHILE";
    case kTokDo: return "SH_DO";
    case kTokUntil: return "SH_UNTIL";
    case kTokFor: return "SH_FOR";
    case kTokEndFor: return "SH_ENDFOR";
    case kTokBreak: return "SH_BREAK";
    case kTokMark: return "a condition";
    case kTokForBody: return "the body of SH_FOR";
    default: return "an instruction";
  }
}

class Parser {
 public:
  explicit Parser(ShaderDef& d) : d_(d), p_(d.program) {}

  void run() {
    p_ = ir::Program{};
    p_.level = d_.level;
    p_.name = d_.name;
    p_.loc = d_.loc;
    declare_interface();
    p_.body = block({});
    if (pos_ < d_.tokens.size()) {
      const Token& t = d_.tokens[pos_];
      throw DefinitionError(t.loc, std::string(token_name(t.kind)) + " without a matching opening keyword");
    }
  }

 private:
  void declare_interface() {
    for (const VarPtr& v : d_.inputs) {
      ir::ValueId id = p_.add_value(ir::ValueKind::Input, v->size, v->position, v->name, v->loc);
      values_[v.get()] = id;
      p_.inputs.push_back(id);
      p_.input_decls.push_back(decl(*v));
    }
    for (const VarPtr& v : d_.outputs) {
      ir::ValueId id = p_.add_value(ir::ValueKind::Output, v->size, v->position, v->name, v->loc);
      values_[v.get()] = id;
      p_.outputs.push_back(id);
      p_.output_decls.push_back(decl(*v));
    }
    if (d_.level == 0) {
      if (d_.outputs.empty() || d_.outputs.back()->size != 4 || d_.outputs.back()->storage != formats::Storage::F32)
        throw DefinitionError(d_.outputs.empty() ? d_.loc : d_.outputs.back()->loc,
                              "the last output of a vertex shader is the device-space position the rasterizer "
                              "reads: declare it last, as ShOutputPoint4f");
    } else {
      check_raster(d_.inputs, p_.input_decls, "inputs", "ShInputParam1f pdz; ShInputParam2us pdxy;");
      check_raster(d_.outputs, p_.output_decls, "outputs",
                   "ShOutputParam1f fpdz(pdz); ShOutputParam2us fpdxy(pdxy);");
    }
  }

  // The last two parameters of a fragment packet are the rasterizer's
  // depth and pixel position (section 5.1.2).
  void check_raster(const std::vector<VarPtr>& vars, std::vector<formats::ParamDecl>& decls, const char* what,
                    const char* example) {
    size_t n = vars.size();
    bool ok = n >= 2 && vars[n - 2]->size == 1 && vars[n - 2]->storage == formats::Storage::F32 &&
              vars[n - 1]->size == 2;
    if (!ok)
      throw DefinitionError(n ? vars.back()->loc : d_.loc,
                            std::string("the last two ") + what +
                                " of a fragment shader are the fragment depth and 2D position: declare them "
                                "last, as in " + example);
    decls[n - 1].normalized = false;  // pixel coordinates, not fractions
  }

  static formats::ParamDecl decl(const Var& v) {
    formats::ParamDecl p;
    p.name = v.name;
    p.semantic = v.semantic;
    p.storage = v.storage;
    p.components = v.size;
    p.normalized = true;  // u8 and u16 unpack to 0..1; f32 is never integer
    return p;
  }

  ir::ValueId value(const Ref& r) {
    Var& v = *r.var;
    switch (v.kind) {
      case VarKind::Literal: {
        formats::Vec4 x{};
        for (int k = 0; k < 4; ++k) x[size_t(k)] = v.value[size_t(r.row) * 4 + size_t(k)];
        return p_.add_literal(x, v.size);
      }
      case VarKind::Attribute:
      case VarKind::Hidden: {
        uint32_t local = 0;
        auto it = uniform_index_.find(&v);
        if (it == uniform_index_.end()) {
          local = uint32_t(d_.uniform_vars.size());
          d_.uniform_vars.push_back(r.var);
          uniform_index_[&v] = local;
        } else {
          local = it->second;
        }
        return p_.add_uniform(ir::Uniform{local, r.row}, v.size);
      }
      default: {
        auto it = values_.find(&v);
        if (it != values_.end()) return it->second;
        ir::ValueId id = p_.add_temp(v.size, v.name, v.loc);
        values_[&v] = id;
        return id;
      }
    }
  }

  ir::Operand operand(const Ref& r, const Token& t) {
    if (r.var->kind == VarKind::Output && !written_.count(r.var.get()))
      throw DefinitionError(t.loc, "output declared at " + format_loc(r.var->loc) +
                                       " is read before anything is assigned to it");
    ir::Operand o;
    o.value = value(r);
    o.swizzle = r.swz;
    o.negate = r.neg;
    o.abs = r.abs;
    return o;
  }

  ir::Stmt instruction(const Token& t) {
    ir::Stmt s;
    s.kind = ir::StmtKind::Instr;
    s.loc = t.loc;
    ir::Instr& in = s.instr;
    in.op = t.op;
    in.control = t.control;
    in.loc = t.loc;
    in.src_count = t.src_count;
    for (int i = 0; i < t.src_count; ++i) {
      const Ref& src = t.src[size_t(i)];
      in.src[size_t(i)] = operand(src, t);
      if (t.has_dst && t.op == Opcode::Mov) {
        // A MOV into a view: destination component dst.swz[k] takes
        // source component k.
        std::array<uint8_t, 4> sw{};
        for (int c = 0; c < 4; ++c) sw[size_t(c)] = src.swz[0];
        for (int k = 0; k < t.dst.count; ++k) sw[t.dst.swz[size_t(k)]] = src.swz[size_t(k)];
        in.src[size_t(i)].swizzle = sw;
      }
    }
    if (t.tex) {
      auto it = texture_index_.find(t.tex.get());
      uint32_t local;
      if (it == texture_index_.end()) {
        local = uint32_t(d_.texture_vars.size());
        d_.texture_vars.push_back(t.tex);
        texture_index_[t.tex.get()] = local;
      } else {
        local = it->second;
      }
      in.texture = p_.add_texture(ir::TextureUse{local});
    }
    if (t.has_dst) {
      // Inputs may be updated in place (the Julia listing); the backend
      // copies them into registers.
      in.dst = value(t.dst);
      uint8_t mask = 0;
      for (int k = 0; k < t.dst.count; ++k) mask = uint8_t(mask | (1u << t.dst.swz[size_t(k)]));
      in.mask = mask;
      if (t.dst.var->kind == VarKind::Output) written_.insert({t.dst.var.get(), true});
    }
    return s;
  }

  // Instructions only, up to the next control token (a condition, an
  // increment).
  ir::Block straight_line(const char* what) {
    ir::Block b;
    while (pos_ < d_.tokens.size() && d_.tokens[pos_].kind == kTokInstr) b.push_back(instruction(d_.tokens[pos_++]));
    if (pos_ >= d_.tokens.size())
      throw DefinitionError(d_.tokens.back().loc, std::string(what) + " is not followed by its keyword");
    return b;
  }

  // "leave the loop when cond is false": t = (cond == 0); BRK t.
  void append_break_unless(ir::Block& b, const Token& t) {
    ir::Operand c = operand(t.cond, t);
    ir::ValueId z = p_.add_temp(1, {}, t.loc);
    ir::Stmt seq;
    seq.loc = t.loc;
    seq.instr.op = Opcode::Seq;
    seq.instr.dst = z;
    seq.instr.mask = 1;
    seq.instr.src[0] = c;
    seq.instr.src[1].value = p_.add_literal({0, 0, 0, 0}, 1);
    seq.instr.src_count = 2;
    seq.instr.loc = t.loc;
    b.push_back(seq);
    append_break_if(b, ir::Operand{z, {0, 0, 0, 0}, false, false}, t.loc);
  }
  static void append_break_if(ir::Block& b, const ir::Operand& c, ir::SourceLoc loc) {
    ir::Stmt brk;
    brk.loc = loc;
    brk.instr.op = Opcode::Brk;
    brk.instr.src[0] = c;
    brk.instr.src_count = 1;
    brk.instr.loc = loc;
    b.push_back(brk);
  }

  const Token& expect(int kind, const Token& opener) {
    if (pos_ >= d_.tokens.size())
      throw DefinitionError(opener.loc, std::string(token_name(opener.kind)) + " is not closed: " +
                                            token_name(kind) + " is missing before SH_END_SHADER");
    const Token& t = d_.tokens[pos_];
    if (t.kind != kind)
      throw DefinitionError(t.loc, std::string(token_name(t.kind)) + " where " + token_name(kind) + " closing the " +
                                       token_name(opener.kind) + " at " + format_loc(opener.loc) +
                                       " was expected");
    ++pos_;
    return t;
  }

  bool at(int kind) const { return pos_ < d_.tokens.size() && d_.tokens[pos_].kind == kind; }
  // A MARK followed by a condition and then `kind`.
  bool at_marked(int kind) const {
    size_t i = pos_;
    if (i >= d_.tokens.size() || d_.tokens[i].kind != kTokMark) return false;
    ++i;
    while (i < d_.tokens.size() && d_.tokens[i].kind == kTokInstr) ++i;
    return i < d_.tokens.size() && d_.tokens[i].kind == kind;
  }

  // Parses statements until a token in `stop` (not consumed). A stop may be
  // a marked keyword (ELSEIF, UNTIL): the MARK is left unconsumed too.
  ir::Block block(std::initializer_list<int> stop) {
    ir::Block b;
    while (pos_ < d_.tokens.size()) {
      const Token& t = d_.tokens[pos_];
      for (int s : stop)
        if (t.kind == s || (t.kind == kTokMark && at_marked(s))) return b;
      switch (t.kind) {
        case kTokInstr: b.push_back(instruction(t)); ++pos_; break;
        case kTokIf: b.push_back(if_statement()); break;
        case kTokMark: marked(b); break;
        case kTokDo: b.push_back(do_statement()); break;
        case kTokBreak: {
          ++pos_;
          if (loop_depth_ == 0) throw DefinitionError(t.loc, "SH_BREAK outside a loop");
          append_break_if(b, ir::Operand{p_.add_literal({1, 1, 1, 1}, 1), {0, 0, 0, 0}, false, false}, t.loc);
          break;
        }
        default:
          // A closing keyword of another construct: the caller reports
          // which one it expected.
          if (stop.size() != 0) return b;
          throw DefinitionError(t.loc, std::string(token_name(t.kind)) + " without a matching opening keyword");
      }
    }
    return b;
  }

  ir::Stmt if_statement() {
    const Token& t = d_.tokens[pos_++];
    ir::Stmt s;
    s.kind = ir::StmtKind::If;
    s.loc = t.loc;
    s.cond = operand(t.cond, t);
    s.body = block({kTokElseIf, kTokElse, kTokEndIf});
    if (at_marked(kTokElseIf)) {
      // ELSEIF c: the else branch computes c and holds a nested IF.
      ++pos_;  // MARK
      ir::Block cond = straight_line("a condition");
      // The nested IF takes the rest of the chain, including ENDIF.
      d_.tokens[pos_].kind = kTokIf;
      s.else_body = std::move(cond);
      s.else_body.push_back(if_statement());
      return s;
    }
    if (at(kTokElse)) {
      ++pos_;
      s.else_body = block({kTokEndIf});
    }
    expect(kTokEndIf, t);
    return s;
  }

  void marked(ir::Block& b) {
    const Token& mark = d_.tokens[pos_++];
    ir::Block cond = straight_line("a condition");
    const Token& t = d_.tokens[pos_];
    if (t.kind == kTokWhile) {
      ++pos_;
      ir::Stmt loop;
      loop.kind = ir::StmtKind::Loop;
      loop.loc = t.loc;
      loop.body = std::move(cond);
      append_break_unless(loop.body, t);
      ++loop_depth_;
      ir::Block body = block({kTokEndWhile});
      --loop_depth_;
      expect(kTokEndWhile, t);
      for (auto& s : body) loop.body.push_back(std::move(s));
      b.push_back(std::move(loop));
      return;
    }
    if (t.kind == kTokFor) {
      ++pos_;
      ir::Block inc;
      while (pos_ < d_.tokens.size() && d_.tokens[pos_].kind == kTokInstr) inc.push_back(instruction(d_.tokens[pos_++]));
      expect(kTokForBody, t);
      ir::Stmt loop;
      loop.kind = ir::StmtKind::Loop;
      loop.loc = t.loc;
      loop.body = std::move(cond);
      append_break_unless(loop.body, t);
      ++loop_depth_;
      ir::Block body = block({kTokEndFor});
      --loop_depth_;
      expect(kTokEndFor, t);
      for (auto& s : body) loop.body.push_back(std::move(s));
      for (auto& s : inc) loop.body.push_back(std::move(s));
      b.push_back(std::move(loop));
      return;
    }
    // A mark before IF (harmless) or before a keyword that does not take
    // one here.
    if (t.kind == kTokIf) {
      for (auto& s : cond) b.push_back(std::move(s));
      return;
    }
    throw DefinitionError(t.loc.known() ? t.loc : mark.loc,
                          std::string(token_name(t.kind)) + " where no condition keyword can appear");
  }

  ir::Stmt do_statement() {
    const Token& t = d_.tokens[pos_++];
    ir::Stmt loop;
    loop.kind = ir::StmtKind::Loop;
    loop.loc = t.loc;
    ++loop_depth_;
    loop.body = block({kTokUntil});
    --loop_depth_;
    if (!at_marked(kTokUntil))
      throw DefinitionError(t.loc, "SH_DO is not closed: SH_UNTIL(condition) is missing before SH_END_SHADER");
    ++pos_;  // MARK
    ir::Block cond = straight_line("a condition");
    const Token& u = d_.tokens[pos_++];
    for (auto& s : cond) loop.body.push_back(std::move(s));
    append_break_if(loop.body, operand(u.cond, u), u.loc);
    ir::Stmt s = std::move(loop);
    return s;
  }

  ShaderDef& d_;
  ir::Program& p_;
  size_t pos_ = 0;
  int loop_depth_ = 0;
  std::unordered_map<const Var*, ir::ValueId> values_;
  std::unordered_map<const Var*, uint32_t> uniform_index_;
  std::unordered_map<const TexVar*, uint32_t> texture_index_;
  std::unordered_map<const Var*, bool> written_;
};

}  // namespace

void parse_definition(ShaderDef& def) {
  def.uniform_vars.clear();
  def.texture_vars.clear();
  Parser(def).run();
}

}  // namespace sh::detail
