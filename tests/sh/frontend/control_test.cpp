// Control constructs: tokens parsed into structured IR, and the errors of
// misplaced or unmatched keywords.
#include <gtest/gtest.h>

#include <sh/sh.h>

#include "ir_query.h"

using formats::Opcode;
using sh::ir::StmtKind;
using shtest::count_stmt;
using shtest::definition_error;

namespace {

#define FRAGMENT_IO                \
  ShInputParam2f u;                \
  ShInputParam1f pdz;              \
  ShInputParam2us pdxy;            \
  ShOutputColor3f fc;              \
  ShOutputParam1f fpdz(pdz);       \
  ShOutputParam2us fpdxy(pdxy);

TEST(Control, IfElseIfElse) {
  ShShader s = SH_BEGIN_SHADER(1) {
    FRAGMENT_IO
    fc = ShColor3f(0.0, 0.0, 0.0);
    SH_IF(u(0) < 0.25) {
      fc = ShColor3f(1.0, 0.0, 0.0);
    } SH_ELSEIF(u(0) < 0.5) {
      fc = ShColor3f(0.0, 1.0, 0.0);
    } SH_ELSE {
      fc = ShColor3f(0.0, 0.0, 1.0);
    } SH_ENDIF
  } SH_END_SHADER;
  const sh::ir::Block& b = s.program().body;
  EXPECT_EQ(count_stmt(b, StmtKind::If), 2);
  // The ELSEIF condition is computed on the else path only.
  const sh::ir::Stmt* outer = nullptr;
  for (const auto& st : b)
    if (st.kind == StmtKind::If) outer = &st;
  ASSERT_NE(outer, nullptr);
  EXPECT_EQ(shtest::count_op(outer->else_body, Opcode::Slt), 1);
  EXPECT_EQ(outer->else_body.back().kind, StmtKind::If);
  EXPECT_FALSE(outer->else_body.back().else_body.empty());
}

TEST(Control, WhileConditionIsInsideTheLoop) {
  ShAttributeParam1f n("n", 8.0);
  ShShader s = SH_BEGIN_SHADER(1) {
    FRAGMENT_IO
    ShRegParam1f i = 0.0;
    SH_WHILE(i < n) {
      i += 1;
    } SH_ENDWHILE;
    fc = ShColor3f(1.0, 1.0, 1.0) * i;
  } SH_END_SHADER;
  const sh::ir::Block& b = s.program().body;
  ASSERT_EQ(count_stmt(b, StmtKind::Loop), 1);
  for (const auto& st : b)
    if (st.kind == StmtKind::Loop) {
      EXPECT_EQ(st.body[0].instr.op, Opcode::Slt);  // the condition first
      EXPECT_EQ(shtest::count_op(st.body, Opcode::Brk), 1);
    }
  EXPECT_EQ(shtest::count_op(b, Opcode::Slt), 1);  // and nowhere else
}

TEST(Control, DoUntilAndFor) {
  ShShader s = SH_BEGIN_SHADER(1) {
    FRAGMENT_IO
    ShRegParam1f acc = 0.0;
    SH_DO {
      acc += u(0);
    } SH_UNTIL(acc > 1.0);
    SH_FOR(ShRegParam1f k = 0.0, k < 4.0, k += 1) {
      acc += k;
    } SH_ENDFOR;
    fc = ShColor3f(1.0, 1.0, 1.0) * acc;
  } SH_END_SHADER;
  const sh::ir::Block& b = s.program().body;
  ASSERT_EQ(count_stmt(b, StmtKind::Loop), 2);
  std::vector<const sh::ir::Stmt*> loops;
  for (const auto& st : b)
    if (st.kind == StmtKind::Loop) loops.push_back(&st);
  // DO: the break comes last. FOR: condition first, increment last.
  EXPECT_EQ(loops[0]->body.back().instr.op, Opcode::Brk);
  EXPECT_EQ(loops[1]->body.front().instr.op, Opcode::Slt);
  EXPECT_EQ(loops[1]->body.back().instr.op, Opcode::Mov);
}

TEST(Control, Errors) {
  EXPECT_NE(definition_error([] {
              ShShader s = SH_BEGIN_SHADER(1) {
                FRAGMENT_IO
                fc = ShColor3f(0.0, 0.0, 0.0);
                SH_ENDIF
              } SH_END_SHADER;
            }).find("SH_ENDIF without a matching"),
            std::string::npos);
  std::string open_if = definition_error([] {
    ShShader s = SH_BEGIN_SHADER(1) {
      FRAGMENT_IO
      fc = ShColor3f(0.0, 0.0, 0.0);
      SH_IF(u(0) > 0.0) {
        fc = ShColor3f(1.0, 0.0, 0.0);
      }
    } SH_END_SHADER;
  });
  EXPECT_NE(open_if.find("SH_IF is not closed"), std::string::npos) << open_if;
  EXPECT_NE(open_if.find("control_test.cpp:"), std::string::npos) << open_if;
  std::string mismatch = definition_error([] {
    ShShader s = SH_BEGIN_SHADER(1) {
      FRAGMENT_IO
      fc = ShColor3f(0.0, 0.0, 0.0);
      SH_WHILE(u(0) > 0.0) {
      } SH_ENDIF
    } SH_END_SHADER;
  });
  EXPECT_NE(mismatch.find("SH_ENDIF where SH_ENDWHILE"), std::string::npos) << mismatch;
  std::string brk = definition_error([] {
    ShShader s = SH_BEGIN_SHADER(1) {
      FRAGMENT_IO
      fc = ShColor3f(0.0, 0.0, 0.0);
      SH_BREAK
    } SH_END_SHADER;
  });
  EXPECT_NE(brk.find("SH_BREAK outside a loop"), std::string::npos) << brk;
  EXPECT_NE(definition_error([] { shEndShader(); }).find("without a matching SH_BEGIN_SHADER"), std::string::npos);
  std::string nested = definition_error([] {
    ShShader a = shBeginShader(1);
    ShShader b = shBeginShader(1);
  });
  EXPECT_NE(nested.find("never ended"), std::string::npos) << nested;
}

TEST(Control, DefinitionErrorsNameTheLine) {
  ShTextureColor3f t(SH_TEXTURE_2D, "t");  // a target chosen at run time: checked as the lookup is defined
  std::string dims = definition_error([&] {
    ShShader s = SH_BEGIN_SHADER(1) {
      FRAGMENT_IO
      ShInputParam4f bad;
      fc = t[bad];
    } SH_END_SHADER;
  });
  EXPECT_NE(dims.find("texture 't' (2D) is looked up with a 4-component coordinate"), std::string::npos) << dims;
  EXPECT_NE(dims.find("control_test.cpp:"), std::string::npos);
  std::string read_out = definition_error([] {
    ShShader s = SH_BEGIN_SHADER(1) {
      FRAGMENT_IO
      fc *= ShColor3f(1.0, 1.0, 1.0);
    } SH_END_SHADER;
  });
  EXPECT_NE(read_out.find("read before anything is assigned"), std::string::npos) << read_out;
  std::string no_position = definition_error([] {
    ShShader s = SH_BEGIN_SHADER(0) {
      ShInputPoint3f p;
      ShOutputPoint3f o;
      o = p;
    } SH_END_SHADER;
  });
  EXPECT_NE(no_position.find("ShOutputPoint4f"), std::string::npos) << no_position;
  std::string raster = definition_error([] {
    ShShader s = SH_BEGIN_SHADER(1) {
      ShInputColor3f c;
      ShOutputColor3f fc;
      fc = c;
    } SH_END_SHADER;
  });
  EXPECT_NE(raster.find("fragment depth and 2D position"), std::string::npos) << raster;
  std::string outside = definition_error([] { ShInputColor3f c; });
  EXPECT_NE(outside.find("outside a shader definition"), std::string::npos) << outside;
  // A variable of one shader used in another.
  std::string other;
  {
    ShShader a = SH_BEGIN_SHADER(0) {
      ShInputPoint4f p;
      ShOutputPoint4f pd;
      pd = p;
      other = definition_error([&] {
        shEndShader();
        ShShader b = SH_BEGIN_SHADER(0) {
          ShOutputPoint4f pd2;
          pd2 = p;
        } SH_END_SHADER;
      });
    }
  }
  EXPECT_NE(other.find("in another shader definition"), std::string::npos) << other;
}

}  // namespace
