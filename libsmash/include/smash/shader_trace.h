// Shader traces: what one fragment (or one vertex) computed, instruction by
// instruction, with the C++ line each instruction came from
// (docs/debugging.md).
//
// A traced draw renders exactly as an untraced one (the same bits): the
// fragments rasterized at the traced pixel are recorded as the pipeline
// shades them, and then each one's 2x2 quad (derivatives and texture LOD
// need the quad) is run once more through the interpreter with an observer
// for the traced lane. The native engine is never traced: its bits equal
// the interpreter's (docs/engine.md), so the interpreter's trace is the
// trace of either. Context::set_trace starts a trace, Context::take_trace
// ends it; format_trace_text / _json / _source print it.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "formats/module.h"
#include "smash/precision.h"

namespace smash {

// The C++ file and line an instruction came from: the artifact's debug
// section (formats/SPEC.md, "Debug section").
struct SourceLine {
  std::string file;
  uint32_t line = 0;
};

// The source line of each instruction of level `level` (formats::kHostLevel
// for the host program), by instruction index: nullopt where the debug
// section names none or the artifact has no debug section.
std::vector<std::optional<SourceLine>> source_lines(const formats::Module& m, uint32_t level);
// " from FILE:LINE" for `line`, or "" without one: what error messages append.
std::string from_source(const std::optional<SourceLine>& line);

// One instruction as the traced lane ran it. Instructions run in lock-step
// over the quad: an instruction no lane of the quad needed (an IF arm no
// lane took) is not run and has no step; one that ran while the traced lane
// was outside the execution mask (its IF arm not taken, its loop left) has
// a step with active = false and no values.
struct TraceStep {
  uint32_t pc = 0;            // the instruction's index in the level program
  bool active = false;        // the lane was in the execution mask when it ran
  bool active_after = false;  // ... and after it (IF: took it; BRK: stayed in the loop; KIL: never cleared)
  bool killed_after = false;  // the lane had been killed (KIL) once it ran
  // The iteration of each LOOP the instruction is in (outermost first,
  // counted from 0 in lock-step over the quad).
  std::vector<uint32_t> iterations;
  // The destination's components after the instruction (those of the
  // write mask; the others 0). Set only when active and the instruction
  // writes a register.
  std::array<double, 4> values{};
};

// A named parameter of an input or output packet and its four components
// as the program saw them (missing components read (0, 0, 0, 1)).
struct TracedValue {
  std::string name;  // may be empty (an artifact without parameter names)
  formats::Semantic semantic = formats::Semantic::Param;
  uint32_t components = 4;
  std::array<double, 4> value{};
};

// One LOOP as the traced lane ran it: its body ran `iterations` times for
// the lane (the ENDLOOPs it reached while active). A loop entered twice
// (inside another loop) has one entry per entry.
struct TracedLoop {
  uint32_t loop_pc = 0, endloop_pc = 0;
  uint32_t iterations = 0;
};

// One run of a level program for the traced lane.
struct ProgramTrace {
  uint32_t level = 0;
  Precision precision = Precision::Accurate;
  std::vector<TracedValue> inputs;
  std::vector<TracedValue> outputs;  // the output registers after the program (written only when not killed)
  std::vector<TraceStep> steps;
  std::vector<TracedLoop> loops;
  bool killed = false;  // KIL with a negative component (fragment levels)
};

// What became of a traced fragment at the compositor.
enum class FragmentFate : uint8_t {
  Written,             // passed the depth test (or there is none) and was written
  Killed,              // KIL discarded it
  DepthFailed,         // the depth test discarded it
  OutsideFramebuffer,  // its position output lies outside the framebuffer
};
const char* fragment_fate_name(FragmentFate f);  // "written" "killed" "depth test failed" "outside the framebuffer"

struct FragmentTrace {
  uint32_t draw = 0;       // draws counted from the set_trace that started the trace
  uint32_t primitive = 0;  // the draw's triangle, in primitive order
  uint32_t quad_lane = 0;  // 0 top-left, 1 top-right, 2 bottom-left, 3 bottom-right
  bool quads = true;       // the program ran in whole 2x2 quads (helper lanes)
  ProgramTrace program;
  FragmentFate fate = FragmentFate::Written;
  float depth = 0;                     // the fragment's depth output, as tested
  std::optional<float> depth_before;   // the depth buffer's value it was tested against
  std::array<float, 4> color{};        // the colour written (Written only)
  // The traced outputs equal the bits the render itself produced for this
  // fragment (always true: a false one is a bug in libsmash, report it).
  bool outputs_match = true;
};

struct VertexTrace {
  uint32_t draw = 0;
  uint32_t index = 0;  // draw_elements / draw_arrays: the vertex arrays' index; begin/end: the vertex's number
  ProgramTrace program;
};

// A trace request: the fragments at pixel (x, y) of every later draw,
// and/or the vertex `vertex` of the next draw that references it.
struct TraceRequest {
  std::optional<std::array<uint32_t, 2>> pixel;
  std::optional<uint32_t> vertex;
};

struct ShaderTrace {
  TraceRequest request;
  std::string program;  // the artifact's name as bound
  std::vector<FragmentTrace> fragments;  // in draw order, then primitive order
  std::optional<VertexTrace> vertex;
  uint32_t draws = 0;  // draws traced
};

// Readable text: per fragment the inputs, every instruction (index,
// disassembly, C++ file:line, values written or why not), the loops, the
// outputs and the fate. `m` is the traced program's artifact.
std::string format_trace_text(const ShaderTrace& t, const formats::Module& m);
// The same as JSON (docs/debugging.md describes its keys).
std::string format_trace_json(const ShaderTrace& t, const formats::Module& m);
// Grouped by C++ line: each source line the program ran, its text (read from
// the file the debug section names, when it can be read: otherwise it says
// so), and beside it what its instructions wrote. A relative path is looked
// up in the working folder, then in each of `source_dirs`.
std::string format_trace_source(const ShaderTrace& t, const formats::Module& m,
                                const std::vector<std::string>& source_dirs = {});

}  // namespace smash
