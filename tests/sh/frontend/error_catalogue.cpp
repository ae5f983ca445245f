// The triggers of docs/errors.md's "Shader definitions" sections: one small
// bad shader (or bad use of the API) per DefinitionError the front end and
// the backend raise. Prints one line per trigger, `ID<TAB>message`, with the
// directory of this file removed from the message (so the catalogue does not
// depend on where the tree is checked out) and newlines written as "\n".
// scripts/gen-errors-doc.py runs it; a trigger that raises no error makes it
// fail.
//
// Line numbers in the messages are lines of this file: regenerate the
// catalogue (scripts/gen-errors-doc.py --write) after editing it.
#include <sh/sh.h>

#include <cstdio>
#include <functional>
#include <optional>
#include <regex>
#include <source_location>
#include <string>
#include <vector>

namespace {

#define FRAGMENT_IO          \
  ShInputColor3f c;          \
  ShInputParam1f pdz;        \
  ShInputParam2us pdxy;      \
  ShOutputColor3f fc;        \
  ShOutputParam1f fpdz(pdz); \
  ShOutputParam2us fpdxy(pdxy);

ShShader vertex() {
  ShShader s = SH_BEGIN_SHADER(0) {
    ShInputPoint4f p;
    ShOutputColor3f c;
    ShOutputPoint4f pd;
    c = ShColor3f(1.0, 0.5, 0.25);
    pd = p;
  } SH_END_SHADER;
  return s;
}

ShShader fragment() {
  ShShader s = SH_BEGIN_SHADER(1) {
    FRAGMENT_IO
    fc = c;
  } SH_END_SHADER;
  return s;
}

sh::Target with_level(int level, const std::function<void(sh::LevelTarget&)>& change) {
  sh::Target t = sh::default_target();
  t.name = "small";
  change(t.levels[size_t(level)]);
  return t;
}

struct Trigger {
  const char* id;
  std::function<void()> run;
};

const std::vector<Trigger>& triggers() {
  static const std::vector<Trigger> all = {
      // ---- the front end: recording a definition (record.cpp) ----
      {"io-outside-definition", [] { ShInputColor3f c; }},
      {"lookup-outside-definition",
       [] {
         ShTexture2DColor3f t("t");
         ShTexCoord2f u(0.5, 0.5);
         ShColor3f x = t[u];
       }},
      {"discard-outside-definition", [] { discard(ShParam1f(1.0)); }},
      {"keyword-outside-definition", [] { SH_ELSE }},
      {"variable-outside-definition",
       [] {
         std::optional<ShGeneric<3, Semantic::Color>> kept;
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           ShRegColor3f x = c;
           kept.emplace(x);
           fc = x;
         } SH_END_SHADER;
         ShColor3f y = *kept + ShColor3f(1.0, 1.0, 1.0);
       }},
      {"variable-of-another-shader",
       [] {
         std::optional<ShGeneric<3, Semantic::Color>> kept;
         ShShader a = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           ShRegColor3f x = c;
           kept.emplace(x);
           fc = x;
         } SH_END_SHADER;
         ShShader b = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc = *kept;
         } SH_END_SHADER;
       }},
      {"swizzle-out-of-range",
       [] {
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc = c(0, 1, 3);
         } SH_END_SHADER;
       }},
      {"write-mask-repeats",
       [] {
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc(0, 0) = c(1, 2);
         } SH_END_SHADER;
       }},
      {"assign-to-negation",
       [] {
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           ShRegColor3f x = c;
           -x = c;
           fc = x;
         } SH_END_SHADER;
       }},
      {"attribute-assigned-in-definition",
       [] {
         ShAttributeColor3f tint("tint");
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           tint = ShColor3f(1.0, 0.0, 0.0);
           fc = c * tint;
         } SH_END_SHADER;
       }},
      {"attribute-assigned-shader-value",
       [] {
         ShAttributeColor3f tint("tint");
         std::optional<ShGeneric<3, Semantic::Color>> kept;
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           ShRegColor3f x = c;
           kept.emplace(x);
           fc = x;
         } SH_END_SHADER;
         tint = *kept;
       }},
      {"attribute-expression-assigned",
       [] {
         ShAttributeColor3f a("a"), b("b");
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           (a + b) = c;
           fc = c;
         } SH_END_SHADER;
       }},
      {"host-value-assigned-in-definition",
       [] {
         ShColor3f host(1.0, 0.0, 0.0);
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           host = c;
           fc = c;
         } SH_END_SHADER;
       }},
      {"attribute-pop-without-push",
       [] {
         ShAttributeColor3f tint("tint");
         tint.pop();
       }},
      {"matrix-attribute-assigned-in-definition",
       [] {
         ShAttributeProjXform4x4f m("m"), n("n");
         ShShader s = SH_BEGIN_SHADER(0) {
           ShInputPoint4f p;
           ShOutputPoint4f pd;
           m = n;
           pd = m * p;
         } SH_END_SHADER;
       }},
      {"host-matrix-with-attribute",
       [] {
         ShAttributeProjXform4x4f m("m");
         ShProjXform4x4f host;
         ShShader s = SH_BEGIN_SHADER(0) {
           ShInputPoint4f p;
           ShOutputPoint4f pd;
           ShProjXform4x4f both = m * host;
           pd = both * p;
         } SH_END_SHADER;
       }},
      {"texture-coordinate-size",
       [] {
         ShTextureColor3f t(SH_TEXTURE_2D, "t");  // its target chosen at run time (ShTexture2D: a compile error)
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc = t[c(0)];
         } SH_END_SHADER;
       }},
      {"discard-in-vertex-shader",
       [] {
         ShShader s = SH_BEGIN_SHADER(0) {
           ShInputPoint4f p;
           ShOutputPoint4f pd;
           discard(p(0));
           pd = p;
         } SH_END_SHADER;
       }},
      {"begin-inside-begin",
       [] {
         ShShader a = SH_BEGIN_SHADER(0);
         ShShader b = SH_BEGIN_SHADER(1);
       }},
      {"shader-level-out-of-range", [] { ShShader s = SH_BEGIN_SHADER(2); }},
      {"end-without-begin", [] { SH_END_SHADER }},
      {"io-name-invalid",
       [] {
         ShShader s = SH_BEGIN_SHADER(1) {
           ShInputColor3f c("tab\there");
         } SH_END_SHADER;
       }},

      // ---- the front end: parsing a definition (parse.cpp) ----
      {"io-name-duplicate",
       [] {
         ShShader s = SH_BEGIN_SHADER(1) {
           ShInputColor3f a("rgb");
           ShInputColor3f b("rgb");
           ShInputParam1f pdz;
           ShInputParam2us pdxy;
           ShOutputColor3f fc;
           ShOutputParam1f fpdz(pdz);
           ShOutputParam2us fpdxy(pdxy);
           fc = a + b;
         } SH_END_SHADER;
       }},
      {"vertex-position-missing",
       [] {
         ShShader s = SH_BEGIN_SHADER(0) {
           ShInputPoint3f p;
           ShOutputPoint3f o;
           o = p;
         } SH_END_SHADER;
       }},
      {"fragment-raster-inputs",
       [] {
         ShShader s = SH_BEGIN_SHADER(1) {
           ShInputColor3f c;
           ShOutputColor3f fc;
           fc = c;
         } SH_END_SHADER;
       }},
      {"fragment-raster-outputs",
       [] {
         ShShader s = SH_BEGIN_SHADER(1) {
           ShInputColor3f c;
           ShInputParam1f pdz;
           ShInputParam2us pdxy;
           ShOutputColor3f fc;
           fc = c;
         } SH_END_SHADER;
       }},
      {"output-read-before-write",
       [] {
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc *= c;
         } SH_END_SHADER;
       }},
      {"unmatched-endif",
       [] {
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc = c;
           SH_ENDIF
         } SH_END_SHADER;
       }},
      {"unclosed-if",
       [] {
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc = c;
           SH_IF(c(0) > 0.5) {
             fc = ShColor3f(1.0, 1.0, 1.0);
           }
         } SH_END_SHADER;
       }},
      {"mismatched-closer",
       [] {
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc = c;
           SH_IF(c(0) > 0.5) {
             fc = ShColor3f(1.0, 1.0, 1.0);
           } SH_ENDWHILE
         } SH_END_SHADER;
       }},
      {"break-outside-loop",
       [] {
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc = c;
           SH_BREAK
         } SH_END_SHADER;
       }},
      {"condition-keyword-misplaced",
       [] {
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc = c;
           SH_ELSEIF(c(0) > 0.5) { fc = ShColor3f(1.0, 1.0, 1.0); }
         } SH_END_SHADER;
       }},
      {"unclosed-do",
       [] {
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc = c;
           SH_DO {
             fc *= c;
           }
         } SH_END_SHADER;
       }},

      // ---- shaders and modules (module.cpp) ----
      {"empty-shader-compiled", [] { sh::compile("m", {ShShader()}); }},
      {"shader-never-ended",
       [] {
         ShShader s = shBeginShader(1);
         shAbandonShader();
         sh::compile("m", {s});
       }},
      {"bind-undefined-shader", [] { shBindShader(ShShader()); }},
      {"module-level-order", [] { sh::compile("m", {fragment(), vertex()}); }},
      {"module-without-shaders", [] { sh::compile("m", {}); }},
      {"duplicate-attribute-name",
       [] {
         ShAttributeColor3f a("tint"), b("tint");
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc = c * a * b;
         } SH_END_SHADER;
         sh::compile("m", {vertex(), s});
       }},
      {"duplicate-texture-name",
       [] {
         ShTexture2DColor3f a("map"), b("map");
         ShShader s = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc = a[c(0, 1)] + b[c(1, 2)];
         } SH_END_SHADER;
         sh::compile("m", {vertex(), s});
       }},

      // ---- the backend: fitting a target ----
      {"target-level-missing", [] { sh::default_target().level(2); }},
      {"target-too-few-levels",
       [] {
         sh::Target one = sh::default_target();
         one.name = "one-level";
         one.levels.resize(1);
         sh::compile("m", {vertex(), fragment()}, one);
       }},
      {"too-many-inputs",
       [] { sh::compile("m", {vertex(), fragment()}, with_level(1, [](sh::LevelTarget& l) { l.inputs = 2; })); }},
      {"too-many-outputs",
       [] { sh::compile("m", {vertex(), fragment()}, with_level(0, [](sh::LevelTarget& l) { l.outputs = 1; })); }},
      {"interface-input-count",
       [] {
         ShShader f = SH_BEGIN_SHADER(1) {
           ShInputParam1f pdz;
           ShInputParam2us pdxy;
           ShOutputColor3f fc;
           ShOutputParam1f fpdz(pdz);
           ShOutputParam2us fpdxy(pdxy);
           fc = ShColor3f(1.0, 1.0, 1.0);
         } SH_END_SHADER;
         sh::compile("m", {vertex(), f});
       }},
      {"interface-component-mismatch",
       [] {
         ShShader f = SH_BEGIN_SHADER(1) {
           ShInputColor4f c;
           ShInputParam1f pdz;
           ShInputParam2us pdxy;
           ShOutputColor4f fc;
           ShOutputParam1f fpdz(pdz);
           ShOutputParam2us fpdxy(pdxy);
           fc = c;
         } SH_END_SHADER;
         sh::compile("m", {vertex(), f});
       }},
      {"fragment-color-missing",
       [] {
         ShShader f = SH_BEGIN_SHADER(1) {
           ShInputColor3f c;
           ShInputParam1f pdz;
           ShInputParam2us pdxy;
           ShOutputParam1f fpdz(pdz);
           ShOutputParam2us fpdxy(pdxy);
         } SH_END_SHADER;
         sh::compile("m", {vertex(), f});
       }},
      {"loop-without-branching",
       [] {
         ShShader f = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           ShRegColor3f x = c;
           SH_WHILE(x(0) < 1.0) {
             x *= x;
           } SH_ENDWHILE;
           fc = x;
         } SH_END_SHADER;
         sh::compile("m", {vertex(), f}, with_level(1, [](sh::LevelTarget& l) { l.branching = false; }));
       }},
      {"discard-unavailable",
       [] {
         ShShader f = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           discard(c(0) - 0.5);
           fc = c;
         } SH_END_SHADER;
         sh::compile("m", {vertex(), f}, with_level(1, [](sh::LevelTarget& l) { l.kill = false; }));
       }},
      {"texture-units-exceeded",
       [] {
         ShTexture2DColor3f a("a"), b("b");
         ShShader f = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc = a[c(0, 1)] + b[c(1, 2)];
         } SH_END_SHADER;
         sh::compile("m", {vertex(), f}, with_level(1, [](sh::LevelTarget& l) { l.texture_units = 1; }));
       }},
      {"register-overflow",
       [] {
         ShShader f = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           ShRegColor3f x = c * c;
           ShRegColor3f y = c + c;
           ShRegColor3f z = x * y + c;
           fc = x * y * z;
         } SH_END_SHADER;
         sh::compile("m", {vertex(), f}, with_level(1, [](sh::LevelTarget& l) { l.temps = 1; }));
       }},
      {"too-many-instructions",
       [] {
         ShShader f = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc = normalize(c) * c;
         } SH_END_SHADER;
         sh::compile("m", {vertex(), f}, with_level(1, [](sh::LevelTarget& l) { l.instructions = 1; }));
       }},
      {"too-many-constants",
       [] {
         ShAttributeColor3f a("a"), b("b");
         ShShader f = SH_BEGIN_SHADER(1) {
           FRAGMENT_IO
           fc = c * a + b;
         } SH_END_SHADER;
         sh::compile("m", {vertex(), f}, with_level(1, [](sh::LevelTarget& l) { l.constants = 1; }));
       }},
  };
  return all;
}

// The directory of this file, as the compiler names it in source locations.
std::string own_dir() {
  std::string f = std::source_location::current().file_name();
  size_t slash = f.find_last_of('/');
  return slash == std::string::npos ? std::string() : f.substr(0, slash + 1);
}

// Every absolute path in a message (this file's, or a header's where a
// value was made) reduced to its basename.
std::string printable(std::string m) {
  std::string dir = own_dir();
  if (!dir.empty())
    for (size_t at; (at = m.find(dir)) != std::string::npos;) m.erase(at, dir.size());
  m = std::regex_replace(m, std::regex("(^|[\\s('])/(?:[^\\s/:']+/)+"), "$1");
  std::string out;
  for (char ch : m) {
    if (ch == '\n') out += "\\n";
    else if (ch == '\t') out += ' ';
    else out += ch;
  }
  return out;
}

}  // namespace

int main() {
  int missing = 0;
  for (const Trigger& t : triggers()) {
    try {
      t.run();
      std::fflush(stdout);
      std::fprintf(stderr, "error_catalogue: trigger '%s' raised no DefinitionError\n", t.id);
      ++missing;
    } catch (const sh::DefinitionError& e) {
      sh::shAbandonShader();
      std::printf("%s\t%s\n", t.id, printable(e.what()).c_str());
    }
    sh::shAbandonShader();
  }
  return missing == 0 ? 0 : 1;
}
