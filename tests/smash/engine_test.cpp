// The engine interface (libsmash/src/unit/engine.h, docs/engine.md): the
// choice of engine, a level's shape, workers shared across threads and
// outliving their engine, the checks every run makes, and the
// floating-point environment a run refuses.
#include <gtest/gtest.h>

#include <stdlib.h>
#include <unistd.h>

#include <cfenv>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <xmmintrin.h>
#endif

#include "unit/engine.h"
#include "unit_test_util.h"

using namespace smash_test;
using smash::Precision;

namespace {

const std::string kConsts = ".const c0 1 0 0.5 0\n.const c1 2 3 4 5\n";
const std::string kTextures = ".texture \"image\" 2D 4 t1\n";

// A loop whose lanes leave at different iterations, and some arithmetic
// after it.
const std::string kLoop =
    "  MOV r0, c0.y\n"
    "  LOOP\n"
    "    MAD r0, r0, c0.z, i1\n"
    "    ADD r1.x, r1.x, c0.x\n"
    "    SGE r2.x, r1.x, i0.x\n"
    "    BRK r2.x\n"
    "  ENDLOOP\n"
    "  DP3 o0.x, r0, i2\n"
    "  RSQ o0.y, r1.x\n"
    "  MUL o1, r0, c1\n";

std::vector<Regs> loop_lanes(uint32_t count, float salt) {
  std::vector<Regs> lanes;
  for (uint32_t l = 0; l < count; ++l)
    lanes.push_back({{float(1 + l % 9), 0, 0, 0},
                     {0.25f * float(l % 7) + salt, -0.5f * float(l % 3), 1.0f / float(1 + l), salt},
                     {1.5f, float(l % 4), -2.0f, 0}});
  return lanes;
}

smash::Batch batch_of(const std::vector<Regs>& lanes, uint32_t inputs, uint32_t outputs) {
  smash::Batch b(uint32_t(lanes.size()), inputs, outputs);
  for (uint32_t l = 0; l < lanes.size(); ++l)
    for (uint32_t r = 0; r < inputs && r < lanes[l].size(); ++r)
      for (uint32_t c = 0; c < 4; ++c) b.in(r, c, l) = lanes[l][r][c];
  return b;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(Engine, AutoIsTheInterpreterWhereThereIsNoNativeCode) {
  // A cache folder with nothing in it (docs/native.md): no native code for
  // this program can be trusted.
  char dir[] = "/tmp/smash-engine-test.XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  ::setenv("SMASH_NATIVE_CACHE", dir, 1);
  formats::Module m = load(vertex_text(kConsts, kLoop));
  auto e = smash::make_level_engine(smash::EngineKind::Auto, m, 0, "auto", Precision::Accurate);
  EXPECT_EQ(e->kind(), smash::EngineKind::Interpreter);
  EXPECT_EQ(smash::make_level_engine(smash::EngineKind::Interpreter, m, 0, "i", Precision::Half)->kind(),
            smash::EngineKind::Interpreter);
  try {
    smash::make_level_engine(smash::EngineKind::Native, m, 0, "n", Precision::Accurate);
    ADD_FAILURE() << "Native made an engine without native code";
  } catch (const smash::EngineUnavailable& err) {
    const std::string what = err.what();
    // What, why and what to do, all three.
    EXPECT_NE(what.find("no trusted native code for program 'n' level 0"), std::string::npos) << what;
    EXPECT_NE(what.find("no native object for it in the cache " + std::string(dir)), std::string::npos) << what;
    EXPECT_NE(what.find("build it with `shc native ARTIFACT.smb`"), std::string::npos) << what;
    EXPECT_NE(what.find("choose the engine 'auto' or 'interpreter'"), std::string::npos) << what;
  }
  EXPECT_THROW(smash::make_level_engine(smash::EngineKind::Auto, m, 1, "none", Precision::Accurate),
               std::invalid_argument);
  EXPECT_EQ(smash::engine_kind_name(smash::EngineKind::Native), "native");
  for (smash::EngineKind k : {smash::EngineKind::Auto, smash::EngineKind::Interpreter, smash::EngineKind::Native})
    EXPECT_EQ(smash::engine_kind_from_name(smash::engine_kind_name(k)), k);
  EXPECT_FALSE(smash::engine_kind_from_name("Native"));  // names are exact, as precision names are
  EXPECT_FALSE(smash::engine_kind_from_name(""));
  ::unsetenv("SMASH_NATIVE_CACHE");
  ::rmdir(dir);
}

TEST(Engine, ShapeDescribesTheLevel) {
  formats::Module m = load(fragment_text(kConsts, "  TEX.2D r0, i0, t1\n  DDX o0, r0\n", 4, kTextures));
  auto frag = smash::make_level_engine(smash::EngineKind::Auto, m, 1, "shape", Precision::Fast);
  const smash::LevelShape& s = frag->shape();
  EXPECT_EQ(s.name, "shape");
  EXPECT_EQ(s.level, 1u);
  EXPECT_EQ(s.precision, Precision::Fast);
  EXPECT_EQ(s.inputs, 4u);
  EXPECT_EQ(s.outputs, 3u);
  EXPECT_EQ(s.constants, m.constants.size());
  EXPECT_TRUE(s.uses_textures);
  EXPECT_TRUE(s.reads_quads);
  auto vertex = smash::make_level_engine(smash::EngineKind::Auto, m, 0, "v", Precision::Fast);
  EXPECT_FALSE(vertex->shape().uses_textures);
  EXPECT_FALSE(vertex->shape().reads_quads);
}

// Workers of one engine, each on its own thread and batch, give the bits
// a ShaderUnit (one engine, one worker) gives.
TEST(Engine, WorkersOfOneEngineRunConcurrently) {
  formats::Module m = load(vertex_text(kConsts, kLoop));
  for (Precision p : kAllModes) {
    auto engine = smash::make_level_engine(smash::EngineKind::Auto, m, 0, "threads", p);
    constexpr int kThreads = 4;
    std::vector<smash::Batch> batches;
    for (int t = 0; t < kThreads; ++t) batches.push_back(batch_of(loop_lanes(300 + 37 * uint32_t(t), float(t)), 3, 3));
    std::vector<smash::Batch> expect = batches;
    smash::ShaderUnit unit(m, 0, "threads", p);
    for (smash::Batch& b : expect) unit.run(b, m.constants);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
      threads.emplace_back([&, t] {
        auto worker = engine->make_worker();
        for (int repeat = 0; repeat < 3; ++repeat) worker->run(batches[size_t(t)], m.constants);
      });
    for (std::thread& th : threads) th.join();
    for (int t = 0; t < kThreads; ++t)
      EXPECT_TRUE(same_bits(batches[size_t(t)].outputs, expect[size_t(t)].outputs)) << "thread " << t;
  }
}

TEST(Engine, AWorkerOutlivesItsEngineAndModule) {
  std::unique_ptr<smash::LevelWorker> worker;
  smash::Batch expect = batch_of(loop_lanes(100, 0.5f), 3, 3);
  smash::Batch b = expect;
  {
    formats::Module m = load(vertex_text(kConsts, kLoop));
    smash::ShaderUnit(m, 0, "alone", Precision::Reference).run(expect, m.constants);
    worker = smash::make_level_engine(smash::EngineKind::Auto, m, 0, "alone", Precision::Reference)->make_worker();
  }
  formats::Module constants_only = load(vertex_text(kConsts, kLoop));
  worker->run(b, constants_only.constants);
  EXPECT_TRUE(same_bits(b.outputs, expect.outputs));
  EXPECT_EQ(worker->shape().name, "alone");
}

TEST(Engine, EveryRunChecksBatchConstantsAndTextures) {
  formats::Module m = load(vertex_text(kConsts, "  TEX.2D o0, i0, t1\n", 4, kTextures));
  auto worker = smash::make_level_engine(smash::EngineKind::Auto, m, 0, "checks", Precision::Accurate)->make_worker();
  EchoTexture tex;
  smash::Batch wrong(4, 2, 3);
  EXPECT_THROW(worker->run(wrong, m.constants, &tex), std::invalid_argument);
  smash::Batch b(4, 3, 3);
  EXPECT_THROW(worker->run(b, {}, &tex), std::invalid_argument);
  EXPECT_THROW(worker->run(b, m.constants, nullptr), smash::MachineError);
  EXPECT_NO_THROW(worker->run(b, m.constants, &tex));
}

// ---- the floating-point environment (formats/semantics/fp_env.h) ----------

// Runs `unit` with the thread's environment changed by `set` and put back
// by `restore` right after (before any assertion runs); returns the error.
template <class Set, class Restore>
std::string error_in_environment(smash::ShaderUnit& unit, const formats::Module& m, Set set, Restore restore) {
  smash::Batch b(4, unit.input_count(), unit.output_count());
  std::string what = "(no error)";
  set();
  try {
    unit.run(b, m.constants);
  } catch (const smash::MachineError& e) {
    what = e.what();
  }
  restore();
  return what;
}

TEST(FpEnvironment, FlushToZeroAndDenormalsAreZeroStopARun) {
#if defined(__x86_64__) || defined(__i386__)
  formats::Module m = load(vertex_text(kConsts, "  MUL o0, i0, c0\n"));
  smash::ShaderUnit unit(m, 0, "ftz", Precision::Accurate);
  const unsigned csr = _mm_getcsr();
  constexpr unsigned kFlushToZero = 1u << 15, kDenormalsAreZero = 1u << 6;
  for (unsigned bit : {kFlushToZero, kDenormalsAreZero}) {
    const std::string what = error_in_environment(
        unit, m, [&] { _mm_setcsr(csr | bit); }, [&] { _mm_setcsr(csr); });
    EXPECT_NE(what.find("program 'ftz' level 0 cannot run"), std::string::npos) << what;
    EXPECT_NE(what.find(bit == kFlushToZero ? "flush-to-zero" : "denormals-are-zero"), std::string::npos) << what;
  }
  EXPECT_EQ(_mm_getcsr(), csr);
  smash::Batch b(4, 3, 3);
  EXPECT_NO_THROW(unit.run(b, m.constants));
#else
  GTEST_SKIP() << "MXCSR is x86's";
#endif
}

TEST(FpEnvironment, ARoundingModeOtherThanNearestStopsARun) {
  formats::Module m = load(vertex_text(kConsts, "  MUL o0, i0, c0\n"));
  smash::ShaderUnit unit(m, 0, "round", Precision::Half);
  const std::string what = error_in_environment(
      unit, m, [] { std::fesetround(FE_UPWARD); }, [] { std::fesetround(FE_TONEAREST); });
  EXPECT_NE(what.find("rounding mode"), std::string::npos) << what;
  smash::Batch b(4, 3, 3);
  EXPECT_NO_THROW(unit.run(b, m.constants));
}

}  // namespace
