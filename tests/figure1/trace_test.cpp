// figure1_trace_test: shader traces (smash/shader_trace.h, shc trace) of the
// Figure 1 panels, whose artifacts figure1_render built from the paper's C++
// shaders (WORK_DIR/scenes/*.json), checked against what the shaders are
// known to do; and machine errors naming the C++ line (issue 20, items 1
// and 2). Every render is 64x64.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "formats/smb.h"
#include "formats/text.h"
#include "smash/context.h"
#include "smash/machine_error.h"
#include "smash/scene.h"
#include "smash/shader_trace.h"

namespace {

namespace fs = std::filesystem;

const std::string kWork = FIGURE1_WORK_DIR;
const std::string kSource = SH_SOURCE_DIR;
constexpr uint32_t kSize = 64;

smash::Scene scene_of(const std::string& name) {
  smash::Scene s = smash::load_scene(kWork + "/scenes/" + name + ".json");
  s.width = s.height = kSize;
  return s;
}

// Renders `s`, traced when `request` is given (the trace goes to `trace`).
smash::Framebuffer render(const smash::Scene& s, const smash::TraceRequest* request = nullptr,
                          smash::ShaderTrace* trace = nullptr, uint64_t budget = uint64_t(1) << 20) {
  smash::ContextOptions o;
  o.threads = 2;  // the tiled path
  o.instruction_budget = budget;
  smash::Context ctx(o);
  if (request) ctx.set_trace(*request);
  smash::render_scene(s, ctx);
  if (request) *trace = ctx.take_trace();
  return ctx.framebuffer();
}

smash::ShaderTrace trace_pixel(const smash::Scene& s, uint32_t x, uint32_t y, smash::Framebuffer* fb = nullptr) {
  smash::TraceRequest r;
  r.pixel = std::array<uint32_t, 2>{x, y};
  smash::ShaderTrace t;
  smash::Framebuffer f = render(s, &r, &t);
  if (fb) *fb = std::move(f);
  return t;
}

const smash::TracedValue& input(const smash::ProgramTrace& p, size_t i) { return p.inputs.at(i); }

// The 1-based line of the first line of `file` holding `text`.
uint32_t line_of(const std::string& file, const std::string& text, uint32_t after = 0) {
  std::ifstream in(file);
  std::string l;
  for (uint32_t n = 1; std::getline(in, l); ++n)
    if (n > after && l.find(text) != std::string::npos) return n;
  ADD_FAILURE() << "no line of " << file << " holds '" << text << "'";
  return 0;
}

// ---- every panel: the trace is the render's own computation, at C++ lines --

TEST(Figure1Trace, EveryPanelTracesItsPixelAtItsCppLinesAndChangesNoBit) {
  for (const char* name : {"phong", "brdf", "marble", "wood", "julia"}) {
    SCOPED_TRACE(name);
    const smash::Scene s = scene_of(name);
    const smash::Framebuffer plain = render(s);
    smash::Framebuffer traced;
    const smash::ShaderTrace t = trace_pixel(s, kSize / 2, kSize / 2, &traced);
    // Tracing changes no bit of the image.
    ASSERT_EQ(plain.color().size(), traced.color().size());
    EXPECT_EQ(std::memcmp(plain.color().data(), traced.color().data(), plain.color().size() * sizeof(float)), 0);
    ASSERT_FALSE(t.fragments.empty()) << "every panel covers its centre";
    const auto lines = smash::source_lines(s.module, 1);
    const smash::FragmentTrace* last_written = nullptr;
    for (const smash::FragmentTrace& f : t.fragments) {
      EXPECT_TRUE(f.outputs_match);
      EXPECT_FALSE(f.program.steps.empty());
      // Every instruction run comes from a C++ line of the paper's shaders.
      for (const smash::TraceStep& st : f.program.steps) {
        ASSERT_TRUE(lines.at(st.pc)) << "instruction #" << st.pc << " has no debug line";
        EXPECT_TRUE(fs::exists(fs::path(kSource) / lines[st.pc]->file)) << lines[st.pc]->file;
        EXPECT_EQ(fs::path(lines[st.pc]->file).parent_path().filename(), "shaders") << lines[st.pc]->file;
      }
      if (f.fate == smash::FragmentFate::Written) last_written = &f;
    }
    // The traced colour output is the framebuffer's pixel (f32 storage:
    // nothing between them), alpha 1 for a 3-component colour.
    ASSERT_NE(last_written, nullptr);
    const std::array<float, 4> px = traced.pixel(kSize / 2, kSize / 2);
    EXPECT_EQ(last_written->color, px);
    const smash::TracedValue& colour = last_written->program.outputs.at(0);
    for (uint32_t c = 0; c < colour.components; ++c) EXPECT_EQ(float(colour.value[c]), px[c]) << c;
    // The three forms print it; the JSON is data with the same steps.
    const std::string text = smash::format_trace_text(t, s.module);
    EXPECT_NE(text.find(fs::path(lines[t.fragments[0].program.steps[0].pc]->file).filename().string() + ":"),
              std::string::npos);
    const nlohmann::json j = nlohmann::json::parse(smash::format_trace_json(t, s.module));
    EXPECT_EQ(j.at("fragments").size(), t.fragments.size());
    EXPECT_EQ(j.at("fragments")[0].at("program").at("steps").size(), t.fragments[0].program.steps.size());
    const std::string source = smash::format_trace_source(t, s.module, {kSource});
    EXPECT_EQ(source.find("cannot be read"), std::string::npos) << source.substr(0, 2000);
  }
}

// ---- Julia (5.4): the loop's iteration count, computed again in C++ -------

TEST(Figure1Trace, JuliaIterationCountIsTheCppLoops) {
  const smash::Scene s = scene_of("julia");
  nlohmann::json scene;
  std::ifstream(kWork + "/scenes/julia.json") >> scene;
  const nlohmann::json& a = scene.at("attributes");
  const float cx = a.at("julia_c")[0].get<float>(), cy = a.at("julia_c")[1].get<float>();
  const float max_iter = a.at("julia_max_iter").get<float>();
  const std::string listings = kSource + "/examples/shaders/paper_listings.h";
  const uint32_t while_line = line_of(listings, "SH_WHILE((u | u) < 4.0 && i < julia_max_iter)");
  uint32_t most = 0;
  for (const auto& [x, y] : {std::pair{20u, 30u}, std::pair{32u, 32u}, std::pair{5u, 60u}, std::pair{40u, 26u}}) {
    SCOPED_TRACE(std::to_string(x) + "," + std::to_string(y));
    const smash::ShaderTrace t = trace_pixel(s, x, y);
    ASSERT_EQ(t.fragments.size(), 1u);  // one full-screen quad
    const smash::ProgramTrace& p = t.fragments[0].program;
    // z <- z^2 + c while |z|^2 < 4 and i < max_iter, in float (SPEC: no FMA),
    // from the traced input u.
    float zx = float(input(p, 0).value[0]), zy = float(input(p, 0).value[1]), i = 0;
    while (zx * zx + zy * zy < 4.0f && i < max_iter) {
      const float re = zx * zx - zy * zy + cx;
      zy = 2.0f * zx * zy + cy;
      zx = re;
      i += 1;
    }
    ASSERT_EQ(p.loops.size(), 1u);
    EXPECT_EQ(p.loops[0].iterations, uint32_t(i));
    // The loop is the SH_WHILE of the listing.
    EXPECT_EQ(smash::source_lines(s.module, 1).at(p.loops[0].loop_pc)->line, while_line);
    most = std::max(most, p.loops[0].iterations);
  }
  EXPECT_GE(most, 50u) << "a pixel that needed many iterations";
}

// ---- Phong (5.1): the specular term at the centre, nothing at a corner ----

TEST(Figure1Trace, PhongSpecularIsThePowerOfTheTracedVectors) {
  const smash::Scene s = scene_of("phong");
  float exponent = 0;
  for (const smash::SceneAttribute& a : s.attributes)
    if (a.name == "phong_exp") exponent = a.values.at(0);
  ASSERT_GT(exponent, 0);
  const smash::ShaderTrace t = trace_pixel(s, kSize / 2, kSize / 2);
  ASSERT_EQ(t.fragments.size(), 1u);  // the front of the sphere (back faces culled)
  const smash::ProgramTrace& p = t.fragments[0].program;
  // pow(normalize(hv) . normalize(nv), exponent) from the traced inputs hv, nv.
  double hv[3], nv[3], lh = 0, ln = 0, dot = 0;
  for (int c = 0; c < 3; ++c) {
    hv[c] = input(p, 0).value[size_t(c)];
    nv[c] = input(p, 2).value[size_t(c)];
    lh += hv[c] * hv[c];
    ln += nv[c] * nv[c];
  }
  for (int c = 0; c < 3; ++c) dot += hv[c] / std::sqrt(lh) * nv[c] / std::sqrt(ln);
  const double expected = std::pow(dot, double(exponent));
  const formats::Level& l1 = s.module.levels.at(1);
  bool found = false;
  for (const smash::TraceStep& st : p.steps)
    if (l1.program.code[st.pc].op == formats::Opcode::Pow) {
      found = true;
      EXPECT_TRUE(st.active);
      EXPECT_NEAR(st.values[0], expected, 1e-5 * std::max(1.0, expected));
    }
  EXPECT_TRUE(found) << "the specular term is a POW";
  // A corner lies outside the sphere: no fragment reaches it.
  EXPECT_TRUE(trace_pixel(s, 0, 0).fragments.empty());
  // A vertex: its inputs are the mesh arrays' values at its index.
  smash::TraceRequest r;
  r.vertex = 100;
  smash::ShaderTrace v;
  render(s, &r, &v);
  ASSERT_TRUE(v.vertex);
  const smash::Mesh& mesh = s.geometry.at(0).mesh;
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(float(v.vertex->program.inputs.at(2).value[size_t(c)]), mesh.positions.at(300 + size_t(c)));
    EXPECT_EQ(float(v.vertex->program.inputs.at(1).value[size_t(c)]), mesh.normals.at(300 + size_t(c)));
  }
  EXPECT_FALSE(v.vertex->program.steps.empty());
}

// ---- machine errors at the user's line -------------------------------------

TEST(MachineErrorLine, BudgetExhaustedNamesTheCppLineOfTheLoop) {
  const smash::Scene s = scene_of("julia");
  const std::string listings = kSource + "/examples/shaders/paper_listings.h";
  const uint32_t first = line_of(listings, "SH_WHILE((u | u) < 4.0 && i < julia_max_iter)");
  const uint32_t last = line_of(listings, "SH_ENDWHILE", first);
  try {
    render(s, nullptr, nullptr, 200);
    FAIL() << "a budget of 200 instructions stops the Julia loop";
  } catch (const smash::MachineError& e) {
    const std::string m = e.what();
    std::smatch at;
    ASSERT_TRUE(std::regex_search(m, at, std::regex(R"(instruction #(\d+) \(\w+: [^)]*\) from (\S+):(\d+): )"))) << m;
    EXPECT_EQ(fs::path(at[2].str()).filename(), "paper_listings.h") << m;
    const uint32_t line = uint32_t(std::stoul(at[3].str()));
    EXPECT_GE(line, first) << m;
    EXPECT_LE(line, last) << m;
  }
}

TEST(MachineErrorLine, BudgetExhaustedWithoutDebugInfoNamesTheInstructionOnly) {
  // The hand-written Julia program of examples/asm: no debug section.
  std::ifstream in(kSource + "/examples/asm/julia.sasm");
  const std::string sasm((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const formats::Module module = formats::assemble(sasm, "julia.sasm");
  ASSERT_FALSE(module.debug);
  const fs::path dir = fs::temp_directory_path() / ("figure1_trace_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<uint8_t> bytes = formats::write_smb(module);
  formats::write_file_atomic((dir / "julia.smb").string(), bytes);
  nlohmann::json scene;
  std::ifstream(kSource + "/examples/scenes/julia.json") >> scene;
  scene["artifact"] = "julia.smb";
  scene.erase("output");
  scene["resolution"] = {kSize, kSize};
  const smash::Scene s = smash::parse_scene(scene.dump(), (dir / "julia.json").string());
  try {
    render(s, nullptr, nullptr, 200);
    FAIL() << "a budget of 200 instructions stops the Julia loop";
  } catch (const smash::MachineError& e) {
    const std::string m = e.what();
    EXPECT_TRUE(std::regex_search(m, std::regex(R"(instruction #\d+ \(\w+: [^)]*\): a lane ran more than 200)"))) << m;
    EXPECT_EQ(m.find(" from "), std::string::npos) << m;
  }
  fs::remove_all(dir);
}

}  // namespace
