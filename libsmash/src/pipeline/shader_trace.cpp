// Shader traces in readable form (smash/shader_trace.h): text, JSON, and
// grouped by C++ line with the source text beside the values.
#include "smash/shader_trace.h"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "formats/text.h"

namespace smash {

using nlohmann::json;

std::vector<std::optional<SourceLine>> source_lines(const formats::Module& m, uint32_t level) {
  const formats::Program* p = nullptr;
  if (level == formats::kHostLevel) p = &m.host;
  for (const formats::Level& l : m.levels)
    if (l.level == level) p = &l.program;
  std::vector<std::optional<SourceLine>> lines(p ? p->code.size() : 0);
  if (!m.debug) return lines;
  // Entries need not be sorted or unique (SPEC "Debug section"): the first
  // recorded for an instruction names it.
  for (const formats::DebugLocation& d : m.debug->locations)
    if (d.level == level && d.instruction < lines.size() && !lines[d.instruction] && d.file < m.debug->files.size())
      lines[d.instruction] = SourceLine{m.debug->files[d.file], d.line};
  return lines;
}

std::string from_source(const std::optional<SourceLine>& line) {
  return line ? " from " + line->file + ":" + std::to_string(line->line) : std::string();
}

const char* fragment_fate_name(FragmentFate f) {
  switch (f) {
    case FragmentFate::Written: return "written";
    case FragmentFate::Killed: return "killed";
    case FragmentFate::DepthFailed: return "depth test failed";
    case FragmentFate::OutsideFramebuffer: return "outside the framebuffer";
  }
  return "?";
}

namespace {

const char* const kQuadLaneNames[4] = {"top-left", "top-right", "bottom-left", "bottom-right"};

const formats::Level* find(const formats::Module& m, uint32_t level) {
  for (const formats::Level& l : m.levels)
    if (l.level == level) return &l;
  return nullptr;
}

// The shortest text that reads back as the value in the mode's working type
// (float, or double in the reference mode).
std::string number(double v, Precision p) {
  char buf[64];
  const auto r = p == Precision::Reference ? std::to_chars(buf, buf + sizeof buf, v)
                                           : std::to_chars(buf, buf + sizeof buf, float(v));
  return std::string(buf, r.ptr);
}

std::string tuple(const double* v, uint32_t n, Precision p) {
  if (n == 1) return number(v[0], p);
  std::string s = "(";
  for (uint32_t c = 0; c < n; ++c) s += (c ? ", " : "") + number(v[c], p);
  return s + ")";
}

// The components of a write mask's values, in order.
std::string masked(const TraceStep& s, uint8_t mask, Precision p) {
  double v[4];
  uint32_t n = 0;
  for (uint32_t c = 0; c < 4; ++c)
    if (mask >> c & 1) v[n++] = s.values[c];
  return tuple(v, n, p);
}

std::string mask_name(uint8_t mask) {
  std::string s;
  for (uint32_t c = 0; c < 4; ++c)
    if (mask >> c & 1) s += "xyzw"[c];
  return s;
}

std::string short_file(const std::string& path) { return std::filesystem::path(path).filename().string(); }

std::string where(const std::optional<SourceLine>& l) {
  return l ? short_file(l->file) + ":" + std::to_string(l->line) : std::string("(no debug line)");
}

std::string iterations_text(const std::vector<uint32_t>& it) {
  if (it.empty()) return "";
  std::string s = "[iteration ";
  for (size_t k = 0; k < it.size(); ++k) s += (k ? "." : "") + std::to_string(it[k]);
  return s + "] ";
}

std::string param_name(const TracedValue& v, const char* kind, size_t index) {
  return v.name.empty() ? std::string(kind) + " " + std::to_string(index) + " (" +
                              std::string(formats::semantic_name(v.semantic)) + ", unnamed)"
                        : v.name;
}

// What a step did for the traced lane, in words.
std::string effect(const formats::Instruction& in, const TraceStep& s, Precision p) {
  const formats::OpInfo& info = in.info();
  if (!s.active) {
    if (info.has(formats::kIfElse)) return s.active_after ? "lane takes the ELSE arm" : "lane not in this arm";
    if (info.has(formats::kIfClose | formats::kLoopClose) && s.active_after) return "lane active again";
    return "lane inactive";
  }
  if (info.has(formats::kIfOpen)) return s.active_after ? "IF taken" : "IF not taken";
  if (info.has(formats::kIfElse)) return "lane leaves the IF arm (it took the IF)";
  if (info.has(formats::kLoopBreak)) return s.active_after ? "lane stays in the loop" : "lane leaves the loop";
  if (info.has(formats::kLoopClose)) return s.active_after ? "loop repeats for the lane" : "loop ends";
  if (info.has(formats::kLoopOpen)) return "lane enters the loop";
  if (in.op == formats::Opcode::Kil) return s.killed_after ? "lane killed" : "lane not killed";
  if (info.has_dst()) return "-> " + masked(s, in.dst.mask, p);
  return "";
}

std::string values_text(const std::vector<TracedValue>& vs, const char* kind, Precision p, const std::string& indent) {
  std::string out;
  size_t width = 0;
  for (size_t i = 0; i < vs.size(); ++i) width = std::max(width, param_name(vs[i], kind, i).size());
  for (size_t i = 0; i < vs.size(); ++i) {
    std::string n = param_name(vs[i], kind, i);
    out += indent + n + std::string(width - n.size(), ' ') + " = " + tuple(vs[i].value.data(), vs[i].components, p) + "\n";
  }
  return out;
}

std::string pad(std::string s, size_t n) { return s.size() >= n ? s + " " : s + std::string(n - s.size(), ' '); }

// The steps of one program run, one line each; a run of steps without the
// lane is one line.
std::string steps_text(const ProgramTrace& t, const formats::Module& m) {
  const formats::Level* level = find(m, t.level);
  if (!level) return "";
  const auto lines = source_lines(m, t.level);
  std::string out;
  for (size_t k = 0; k < t.steps.size();) {
    const TraceStep& s = t.steps[k];
    const formats::Instruction& in = level->program.code[s.pc];
    const bool quiet = !s.active && !s.active_after && !in.info().has(formats::kIfOpen | formats::kLoopOpen);
    if (quiet) {
      size_t e = k;
      while (e + 1 < t.steps.size() && !t.steps[e + 1].active && !t.steps[e + 1].active_after) ++e;
      if (e > k) {
        out += "    " + iterations_text(s.iterations) + std::to_string(e - k + 1) +
               " instructions ran for other lanes of the quad, not this one (#" + std::to_string(s.pc) + " .. #" +
               std::to_string(t.steps[e].pc) + ")\n";
        k = e + 1;
        continue;
      }
    }
    out += "    " + pad("#" + std::to_string(s.pc), 6) + pad(formats::format_instruction(in), 34) +
           pad(where(lines[s.pc]), 26) + iterations_text(s.iterations) + effect(in, s, t.precision) + "\n";
    ++k;
  }
  return out;
}

std::string loops_text(const ProgramTrace& t, const formats::Module& m) {
  if (t.loops.empty()) return "";
  const auto lines = source_lines(m, t.level);
  std::string out = "  loops:\n";
  for (const TracedLoop& l : t.loops)
    out += "    LOOP #" + std::to_string(l.loop_pc) + " .. ENDLOOP #" + std::to_string(l.endloop_pc) + " (" +
           where(lines[l.loop_pc]) + "): " + std::to_string(l.iterations) + " iteration" +
           (l.iterations == 1 ? "" : "s") + " for this lane\n";
  return out;
}

std::string program_text(const ProgramTrace& t, const formats::Module& m) {
  std::string out = "  inputs (level " + std::to_string(t.level) + "):\n";
  out += values_text(t.inputs, "input", t.precision, "    ");
  out += "  instructions (" + std::to_string(t.steps.size()) + " run, " + std::string(precision_name(t.precision)) +
         " precision):\n";
  out += steps_text(t, m);
  out += loops_text(t, m);
  out += "  outputs:\n" + values_text(t.outputs, "output", t.precision, "    ");
  return out;
}

std::string heading(const ShaderTrace& t) {
  std::string what;
  if (t.request.pixel)
    what = "pixel (" + std::to_string((*t.request.pixel)[0]) + ", " + std::to_string((*t.request.pixel)[1]) + ")";
  if (t.request.vertex) what += (what.empty() ? "" : " and ") + std::string("vertex ") + std::to_string(*t.request.vertex);
  std::string s = "trace of " + what + " of '" + t.program + "': " + std::to_string(t.fragments.size()) + " fragment" +
                  (t.fragments.size() == 1 ? "" : "s") + " in " + std::to_string(t.draws) + " draw" +
                  (t.draws == 1 ? "" : "s") + "\n";
  s += "(run by the interpreter; the native engine computes the same bits)\n";
  if (t.request.vertex && !t.vertex)
    s += "vertex " + std::to_string(*t.request.vertex) + ": no draw referenced it, so it was not shaded\n";
  return s;
}

std::string fragment_heading(const FragmentTrace& f, size_t index) {
  std::string s = "\nfragment " + std::to_string(index + 1) + ": draw " + std::to_string(f.draw) + ", triangle " +
                  std::to_string(f.primitive);
  s += f.quads ? ", the " + std::string(kQuadLaneNames[f.quad_lane & 3]) + " lane of its 2x2 quad\n"
               : " (the program takes no derivatives: no quad)\n";
  return s;
}

std::string fate_text(const FragmentTrace& f) {
  std::string s = "  fate: " + std::string(fragment_fate_name(f.fate));
  if (f.fate != FragmentFate::Killed && f.fate != FragmentFate::OutsideFramebuffer) {
    s += "; depth " + number(f.depth, Precision::Accurate);
    s += f.depth_before ? " against " + number(*f.depth_before, Precision::Accurate) + " in the depth buffer"
                        : " (no depth test)";
  }
  if (f.fate == FragmentFate::Written) {
    double c[4] = {f.color[0], f.color[1], f.color[2], f.color[3]};
    s += "; colour written " + tuple(c, 4, Precision::Accurate);
  }
  s += "\n";
  if (!f.outputs_match) s += "  WARNING: the traced outputs differ from the render's (a bug in libsmash: please report it)\n";
  return s;
}

json values_json(const std::vector<TracedValue>& vs) {
  json a = json::array();
  for (const TracedValue& v : vs)
    a.push_back({{"name", v.name},
                 {"semantic", std::string(formats::semantic_name(v.semantic))},
                 {"components", v.components},
                 {"value", std::vector<double>(v.value.begin(), v.value.begin() + v.components)}});
  return a;
}

json program_json(const ProgramTrace& t, const formats::Module& m) {
  const formats::Level* level = find(m, t.level);
  const auto lines = source_lines(m, t.level);
  json steps = json::array();
  for (const TraceStep& s : t.steps) {
    const formats::Instruction& in = level->program.code[s.pc];
    json j = {{"pc", s.pc},
              {"opcode", std::string(in.info().mnemonic)},
              {"instruction", formats::format_instruction(in)},
              {"active", s.active},
              {"active_after", s.active_after},
              {"iterations", s.iterations}};
    if (lines[s.pc]) {
      j["file"] = lines[s.pc]->file;
      j["line"] = lines[s.pc]->line;
    }
    if (s.killed_after) j["killed_after"] = true;
    if (s.active && in.info().has_dst()) {
      std::vector<double> v;
      for (uint32_t c = 0; c < 4; ++c)
        if (in.dst.mask >> c & 1) v.push_back(s.values[c]);
      j["mask"] = mask_name(in.dst.mask);
      j["written"] = v;
    }
    steps.push_back(std::move(j));
  }
  json loops = json::array();
  for (const TracedLoop& l : t.loops) {
    json j = {{"loop_pc", l.loop_pc}, {"endloop_pc", l.endloop_pc}, {"iterations", l.iterations}};
    if (lines[l.loop_pc]) {
      j["file"] = lines[l.loop_pc]->file;
      j["line"] = lines[l.loop_pc]->line;
    }
    loops.push_back(std::move(j));
  }
  return {{"level", t.level},
          {"precision", std::string(precision_name(t.precision))},
          {"inputs", values_json(t.inputs)},
          {"steps", std::move(steps)},
          {"loops", std::move(loops)},
          {"outputs", values_json(t.outputs)},
          {"killed", t.killed}};
}

// The text of a source file's lines, read once.
class SourceFiles {
 public:
  explicit SourceFiles(const std::vector<std::string>& dirs) : dirs_(dirs) {}
  // Line `n` (from 1), or nullopt where the file cannot be read.
  const std::vector<std::string>* lines(const std::string& file) {
    auto it = files_.find(file);
    if (it == files_.end()) {
      std::optional<std::vector<std::string>> text;
      std::ifstream in(file);
      for (size_t d = 0; !in && std::filesystem::path(file).is_relative() && d < dirs_.size(); ++d)
        in = std::ifstream(std::filesystem::path(dirs_[d]) / file);
      if (in) {
        text.emplace();
        for (std::string l; std::getline(in, l);) text->push_back(l);
      }
      it = files_.emplace(file, std::move(text)).first;
    }
    return it->second ? &*it->second : nullptr;
  }

 private:
  const std::vector<std::string>& dirs_;
  std::map<std::string, std::optional<std::vector<std::string>>> files_;
};

// One program run grouped by C++ line: every line the lane ran, in file and
// line order, with its text and what each of its instructions wrote (the
// first and last values where it ran more than once).
std::string program_source(const ProgramTrace& t, const formats::Module& m, SourceFiles& files) {
  const formats::Level* level = find(m, t.level);
  const auto lines = source_lines(m, t.level);
  struct Ran {
    uint32_t times = 0;  // with the lane active
    const TraceStep* first = nullptr;
    const TraceStep* last = nullptr;
  };
  // (file, line) -> instruction -> what it did
  std::map<std::pair<std::string, uint32_t>, std::map<uint32_t, Ran>> by_line;
  std::map<uint32_t, Ran> no_line;
  for (const TraceStep& s : t.steps) {
    if (!s.active) continue;
    Ran& r = lines[s.pc] ? by_line[{lines[s.pc]->file, lines[s.pc]->line}][s.pc] : no_line[s.pc];
    if (!r.first) r.first = &s;
    r.last = &s;
    ++r.times;
  }
  auto describe = [&](uint32_t pc, const Ran& r) {
    const formats::Instruction& in = level->program.code[pc];
    std::string s = "          " + pad("#" + std::to_string(pc), 6) + pad(formats::format_instruction(in), 34);
    const std::string once = effect(in, *r.last, t.precision);
    if (r.times == 1) return s + once + "\n";
    std::string first = effect(in, *r.first, t.precision);
    return s + std::to_string(r.times) + " times: first " + first + ", last " + once + "\n";
  };
  std::string out, file;
  for (const auto& [key, ran] : by_line) {
    if (key.first != file) {
      file = key.first;
      out += "  " + file + (files.lines(file) ? ":\n" : " (cannot be read here: lines shown without their text):\n");
    }
    const std::vector<std::string>* text = files.lines(file);
    std::string shown = text && key.second >= 1 && key.second <= text->size() ? (*text)[key.second - 1] : "";
    const size_t lead = shown.find_first_not_of(" \t");
    shown = lead == std::string::npos ? "" : shown.substr(lead);
    std::string num = std::to_string(key.second);
    out += "  " + std::string(num.size() < 6 ? 6 - num.size() : 0, ' ') + num + " | " + shown + "\n";
    for (const auto& [pc, r] : ran) out += describe(pc, r);
  }
  if (!no_line.empty()) {
    out += "  instructions without a debug line:\n";
    for (const auto& [pc, r] : no_line) out += describe(pc, r);
  }
  return out;
}

}  // namespace

std::string format_trace_text(const ShaderTrace& t, const formats::Module& m) {
  std::string out = heading(t);
  if (t.vertex) {
    out += "\nvertex " + std::to_string(t.vertex->index) + " of draw " + std::to_string(t.vertex->draw) + "\n";
    out += program_text(t.vertex->program, m);
  }
  for (size_t i = 0; i < t.fragments.size(); ++i) {
    const FragmentTrace& f = t.fragments[i];
    out += fragment_heading(f, i) + program_text(f.program, m);
    out += "  killed: " + std::string(f.program.killed ? "yes (KIL)" : "no") + "\n";
    out += fate_text(f);
  }
  return out;
}

std::string format_trace_json(const ShaderTrace& t, const formats::Module& m) {
  json request = json::object();
  if (t.request.pixel) request["pixel"] = {(*t.request.pixel)[0], (*t.request.pixel)[1]};
  if (t.request.vertex) request["vertex"] = *t.request.vertex;
  json fragments = json::array();
  for (const FragmentTrace& f : t.fragments) {
    json j = {{"draw", f.draw},
              {"primitive", f.primitive},
              {"quads", f.quads},
              {"program", program_json(f.program, m)},
              {"fate", fragment_fate_name(f.fate)},
              {"depth", f.depth},
              {"outputs_match", f.outputs_match}};
    if (f.quads) j["quad_lane"] = f.quad_lane;
    if (f.depth_before) j["depth_before"] = *f.depth_before;
    if (f.fate == FragmentFate::Written) j["color"] = f.color;
    fragments.push_back(std::move(j));
  }
  json out = {{"program", t.program},
              {"engine", "interpreter"},
              {"request", std::move(request)},
              {"draws", t.draws},
              {"fragments", std::move(fragments)}};
  if (t.vertex)
    out["vertex"] = {{"draw", t.vertex->draw}, {"index", t.vertex->index}, {"program", program_json(t.vertex->program, m)}};
  return out.dump(1) + "\n";
}

std::string format_trace_source(const ShaderTrace& t, const formats::Module& m,
                                const std::vector<std::string>& source_dirs) {
  std::string out = heading(t);
  if (!m.debug) out += "(the artifact has no debug section: no C++ lines to group by; build it with shc build)\n";
  SourceFiles files(source_dirs);
  if (t.vertex) {
    out += "\nvertex " + std::to_string(t.vertex->index) + " of draw " + std::to_string(t.vertex->draw) + "\n";
    out += "  inputs:\n" + values_text(t.vertex->program.inputs, "input", t.vertex->program.precision, "    ");
    out += program_source(t.vertex->program, m, files);
    out += loops_text(t.vertex->program, m);
    out += "  outputs:\n" + values_text(t.vertex->program.outputs, "output", t.vertex->program.precision, "    ");
  }
  for (size_t i = 0; i < t.fragments.size(); ++i) {
    const FragmentTrace& f = t.fragments[i];
    out += fragment_heading(f, i);
    out += "  inputs:\n" + values_text(f.program.inputs, "input", f.program.precision, "    ");
    out += program_source(f.program, m, files);
    out += loops_text(f.program, m);
    out += "  outputs:\n" + values_text(f.program.outputs, "output", f.program.precision, "    ");
    out += fate_text(f);
  }
  return out;
}

}  // namespace smash
