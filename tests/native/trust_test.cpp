// Where native code is trusted from (docs/native.md): the per-user cache
// under its key, or a path the host names; never beside an artifact, never
// from a folder or file others may write, never through a symbolic link in
// the cache, never another program's code.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdlib>

#include "native_test_util.h"
#include "smash/engine_kind.h"

namespace {

using namespace native_test;
using smash::EngineKind;
using smash::Precision;

const char* kProgram =
    ".smash 1.0\n.const c0 2 3 4 5\n.level 0 temps 1\n.input \"a\" param f32x4\n"
    ".output \"r\" param f32x4\n.output \"pd\" point f32x4\n  MUL r0, i0, c0\n  MOV o0, r0\n  MOV o1, i0\n";
const char* kOtherProgram =
    ".smash 1.0\n.const c0 2 3 4 5\n.level 0 temps 1\n.input \"a\" param f32x4\n"
    ".output \"r\" param f32x4\n.output \"pd\" point f32x4\n  ADD r0, i0, c0\n  MOV o0, r0\n  MOV o1, i0\n";

class NativeTrust : public ::testing::Test {
 protected:
  void SetUp() override {
    cache_ = dir_.path / "cache";
    smash::native::prepare_cache_dir(cache_);
    ::setenv("SMASH_NATIVE_CACHE", cache_.c_str(), 1);
    m_ = load(kProgram);
  }
  void TearDown() override { ::unsetenv("SMASH_NATIVE_CACHE"); }

  // The program's object, compiled to `path`.
  void build(const fs::path& path, const formats::Module& m) {
    compile(smash::native::generate_source(m, best_isa(), "t"), path);
    ::chmod(path.c_str(), 0700);
  }
  fs::path in_cache() const { return smash::native::cache_path(m_, best_isa()); }

  std::string native_failure(const std::string& object = {}) {
    try {
      smash::make_level_engine(EngineKind::Native, m_, 0, "t", Precision::Accurate, {}, object);
    } catch (const smash::EngineUnavailable& e) {
      return e.what();
    }
    return "";
  }
  EngineKind auto_kind(const std::string& object = {}) {
    return smash::make_level_engine(EngineKind::Auto, m_, 0, "t", Precision::Accurate, {}, object)->kind();
  }

  TempDir dir_;
  fs::path cache_;
  formats::Module m_;
};

TEST_F(NativeTrust, TheCacheFolderIsCreatedForItsOwnerOnly) {
  struct stat st {};
  ASSERT_EQ(::stat(cache_.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  EXPECT_EQ(smash::native::untrusted_cache_dir(cache_), "");
}

TEST_F(NativeTrust, AnObjectInTheCacheUnderItsKeyIsLoaded) {
  EXPECT_NE(native_failure(), "");  // nothing built yet
  EXPECT_EQ(auto_kind(), EngineKind::Interpreter);
  build(in_cache(), m_);
  EXPECT_EQ(native_failure(), "");
  EXPECT_EQ(auto_kind(), EngineKind::Native);
}

TEST_F(NativeTrust, AnObjectBesideTheArtifactIsNeverLoaded) {
  // The artifact's folder holds its object under every name a loader might
  // try: the artifact's stem and the cache key.
  const fs::path artifacts = dir_.path / "artifacts";
  fs::create_directories(artifacts);
  const std::vector<uint8_t> bytes = formats::write_smb(m_);
  formats::write_file_atomic((artifacts / "t.smb").string(), bytes);
  build(artifacts / "t.so", m_);
  build(artifacts / (smash::native::cache_key(m_, best_isa()) + ".so"), m_);
  const std::string why = native_failure();
  EXPECT_NE(why.find("no native object for it in the cache"), std::string::npos) << why;
  EXPECT_EQ(auto_kind(), EngineKind::Interpreter);
}

TEST_F(NativeTrust, ACacheFolderOthersMayWriteIsRefused) {
  build(in_cache(), m_);
  ::chmod(cache_.c_str(), 0770);
  const std::string why = native_failure();
  EXPECT_NE(why.find("others may write it"), std::string::npos) << why;
  EXPECT_EQ(auto_kind(), EngineKind::Interpreter);
  EXPECT_THROW(smash::native::prepare_cache_dir(cache_), std::runtime_error);
}

TEST_F(NativeTrust, AnObjectOthersMayWriteIsRefused) {
  build(in_cache(), m_);
  ::chmod(in_cache().c_str(), 0722);
  const std::string why = native_failure();
  EXPECT_NE(why.find("others may write it"), std::string::npos) << why;
  EXPECT_EQ(auto_kind(), EngineKind::Interpreter);
}

TEST_F(NativeTrust, ASymbolicLinkInTheCacheIsNotFollowed) {
  const fs::path elsewhere = dir_.path / "elsewhere.so";
  build(elsewhere, m_);
  fs::create_symlink(elsewhere, in_cache());
  EXPECT_NE(native_failure(), "");
  EXPECT_EQ(auto_kind(), EngineKind::Interpreter);
}

TEST_F(NativeTrust, ACacheFolderThatIsASymbolicLinkIsRefused) {
  const fs::path link = dir_.path / "link";
  fs::create_symlink(cache_, link);
  ::setenv("SMASH_NATIVE_CACHE", link.c_str(), 1);
  build(smash::native::cache_path(m_, best_isa()), m_);
  const std::string why = native_failure();
  EXPECT_NE(why.find("is a symbolic link"), std::string::npos) << why;
}

TEST_F(NativeTrust, AnObjectTheHostNamesIsLoadedIfItHoldsThisProgram) {
  const fs::path object = dir_.path / "named.so";
  build(object, m_);
  EXPECT_EQ(native_failure(object.string()), "");
  EXPECT_EQ(auto_kind(object.string()), EngineKind::Native);
  // Another program's object at the named path is refused.
  const formats::Module other = load(kOtherProgram);
  const fs::path wrong = dir_.path / "other.so";
  build(wrong, other);
  const std::string why = native_failure(wrong.string());
  EXPECT_NE(why.find("holds the native code of another program"), std::string::npos) << why;
  EXPECT_EQ(auto_kind(wrong.string()), EngineKind::Interpreter);
}

TEST_F(NativeTrust, AFileThatIsNotANativeObjectIsRefused) {
  const fs::path junk = dir_.path / "junk.so";
  {
    std::ofstream out(junk);
    out << "not an ELF file";
  }
  const std::string why = native_failure(junk.string());
  EXPECT_NE(why.find("cannot load"), std::string::npos) << why;
}

TEST_F(NativeTrust, TheKeyChangesWithTheProgramAndTheIsa) {
  const formats::Module other = load(kOtherProgram);
  EXPECT_NE(smash::native::cache_key(m_, "x86-64"), smash::native::cache_key(other, "x86-64"));
  EXPECT_NE(smash::native::cache_key(m_, "x86-64"), smash::native::cache_key(m_, "x86-64-avx2"));
  EXPECT_EQ(smash::native::cache_key(m_, "x86-64"), smash::native::cache_key(load(kProgram), "x86-64"));
}

// The precompiled header is compiler input: taken only from a trusted
// cache folder, as regular files that only their owner may write.
TEST_F(NativeTrust, APrecompiledHeaderOthersMayWriteIsNotUsed) {
  const fs::path header = smash::native::precompiled_header_path(cache_, best_isa());
  const fs::path compiled = header.string() + ".gch";
  EXPECT_NE(smash::native::untrusted_precompiled_header(header).find("there is no"), std::string::npos);
  std::ofstream(header) << smash::native::precompiled_header_source();
  std::ofstream(compiled) << "not really compiled";
  ::chmod(header.c_str(), 0600);
  ::chmod(compiled.c_str(), 0600);
  EXPECT_EQ(smash::native::untrusted_precompiled_header(header), "");
  ::chmod(compiled.c_str(), 0620);
  EXPECT_NE(smash::native::untrusted_precompiled_header(header).find("others may write it"), std::string::npos);
  ::chmod(compiled.c_str(), 0600);
  const fs::path elsewhere = dir_.path / "elsewhere.gch";
  fs::rename(compiled, elsewhere);
  fs::create_symlink(elsewhere, compiled);
  EXPECT_NE(smash::native::untrusted_precompiled_header(header).find("not a regular file"), std::string::npos);
  fs::remove(compiled);
  fs::rename(elsewhere, compiled);
  ::chmod(cache_.c_str(), 0770);
  EXPECT_NE(smash::native::untrusted_precompiled_header(header).find("not trusted"), std::string::npos);
  ::chmod(cache_.c_str(), 0700);
}

// The precompiled header changes how fast an object compiles, not what it
// is: the same bytes with and without it (so it needs no key of its own in
// an object's key, beyond the inputs the object's key already names).
TEST(NativeBuild, AnObjectIsTheSameWithThePrecompiledHeader) {
  TempDir dir;
  const formats::Module m = load(kProgram);
  const std::string source = smash::native::generate_source(m, best_isa(), "t");
  ASSERT_NE(precompiled_header(best_isa()), "");
  // The same paths for both (the object names its source file).
  compile(source, dir.path / "t.so", best_isa(), true);
  fs::rename(dir.path / "t.so", dir.path / "with.so");
  compile(source, dir.path / "t.so", best_isa(), false);
  fs::rename(dir.path / "t.so", dir.path / "without.so");
  std::ifstream a(dir.path / "with.so", std::ios::binary), b(dir.path / "without.so", std::ios::binary);
  const std::string with{std::istreambuf_iterator<char>(a), {}}, without{std::istreambuf_iterator<char>(b), {}};
  EXPECT_FALSE(with.empty());
  EXPECT_TRUE(with == without) << "the objects differ (" << with.size() << " and " << without.size() << " bytes)";
}

}  // namespace
