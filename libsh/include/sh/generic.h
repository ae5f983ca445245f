// Tuples of the language: ShGeneric (an expression handle), the value
// classes (ShColor3f, ShRegPoint3f, ...), inputs, outputs and attributes,
// and the operators of section 5 of the paper.
#pragma once

#include <initializer_list>
#include <source_location>
#include <type_traits>

#include "sh/detail/record.h"

namespace sh {

using formats::Semantic;
using Opcode = formats::Opcode;

template <int N, Semantic S>
class ShGeneric;

namespace detail {
// The semantic of a + b and a - b: Point - Point is a Vector, Point +/-
// Vector is a Point; otherwise the left operand's.
constexpr Semantic add_semantic(Semantic a, Semantic b, bool subtract) {
  if (a == Semantic::Point && b == Semantic::Point && subtract) return Semantic::Vector;
  if (a == Semantic::Vector && b == Semantic::Point && !subtract) return Semantic::Point;
  return a;
}

// Compile-time messages for tuples whose sizes disagree (docs/language.md,
// "Compile-time errors"). Each catch-all overload below is chosen only when
// the sizes are wrong, and its body instantiates one of these, so the
// message is the compiler's first error instead of a list of candidates.
template <bool B>
inline constexpr bool always = B;
#define SH_DETAIL_SIZE_PAIR(A, B, PREFIX, MID, SUFFIX) static_assert(!(kA == A && kB == B), PREFIX #A MID #B SUFFIX);
#define SH_DETAIL_SIZE_PAIRS(PREFIX, MID, SUFFIX)                                                         \
  SH_DETAIL_SIZE_PAIR(1, 2, PREFIX, MID, SUFFIX) SH_DETAIL_SIZE_PAIR(1, 3, PREFIX, MID, SUFFIX)           \
  SH_DETAIL_SIZE_PAIR(1, 4, PREFIX, MID, SUFFIX) SH_DETAIL_SIZE_PAIR(2, 1, PREFIX, MID, SUFFIX)           \
  SH_DETAIL_SIZE_PAIR(2, 3, PREFIX, MID, SUFFIX) SH_DETAIL_SIZE_PAIR(2, 4, PREFIX, MID, SUFFIX)           \
  SH_DETAIL_SIZE_PAIR(3, 1, PREFIX, MID, SUFFIX) SH_DETAIL_SIZE_PAIR(3, 2, PREFIX, MID, SUFFIX)           \
  SH_DETAIL_SIZE_PAIR(3, 4, PREFIX, MID, SUFFIX) SH_DETAIL_SIZE_PAIR(4, 1, PREFIX, MID, SUFFIX)           \
  SH_DETAIL_SIZE_PAIR(4, 2, PREFIX, MID, SUFFIX) SH_DETAIL_SIZE_PAIR(4, 3, PREFIX, MID, SUFFIX)
// `to` components are assigned (or initialized) from `from`.
template <int To, int From>
constexpr void assignment_sizes() {
  constexpr int kA = From, kB = To;
  SH_DETAIL_SIZE_PAIRS("sh: a ", "-component value is assigned to a ",
                       "-component tuple; the sizes must agree (select components with a swizzle, v(0, 1, 2), "
                       "or build the tuple from its components)")
}
// A binary operator or function of two tuples.
template <int A, int B>
constexpr void operand_sizes() {
  constexpr int kA = A, kB = B;
  SH_DETAIL_SIZE_PAIRS("sh: the operands have ", " and ",
                       " components; they must have the same size, or one of them 1 component or a number "
                       "(select components with a swizzle, v(0, 1, 2))")
}
// A tuple initialized (constructed or returned) from a tuple of another size.
template <int To, int From>
constexpr void initialization_sizes() {
  constexpr int kA = To, kB = From;
  SH_DETAIL_SIZE_PAIRS("sh: a ", "-component tuple is initialized from a ",
                       "-component value; the sizes must agree (select components with a swizzle, v(0, 1, 2), "
                       "or build the tuple from parts whose sizes add up, ShPoint4f(p, 1.0))")
}
// Two tuples of a function that must have the same size (mix's ends,
// reflect, refract, faceforward).
template <int A, int B>
constexpr void same_sizes() {
  constexpr int kA = A, kB = B;
  SH_DETAIL_SIZE_PAIRS("sh: the tuples have ", " and ",
                       " components; they must have the same size (select components with a swizzle, v(0, 1, 2))")
}
// A scalar argument (mix's weight t, step's and smoothstep's edges) of a
// function of an N-tuple: 1 component or N.
template <int M, int N>
constexpr void scalar_or_same_sizes() {
  constexpr int kA = M, kB = N;
  SH_DETAIL_SIZE_PAIRS("sh: an argument of ", " components is given with a ",
                       "-component tuple; a weight (mix, lerp) or an edge (step, smoothstep) has 1 component, is a "
                       "number, or has as many components as that tuple")
}
#undef SH_DETAIL_SIZE_PAIRS
#undef SH_DETAIL_SIZE_PAIR

// The parts of a concatenating constructor, ShPoint4f(p3, 1.0): a C++
// number is 1 component, a tuple its size; anything else 0 (not a part).
template <int M, Semantic S>
constexpr int tuple_size_of(const ShGeneric<M, S>*) {
  return M;
}
constexpr int tuple_size_of(const void*) { return 0; }
template <class T>
inline constexpr int part_size = std::is_arithmetic_v<T> ? 1 : tuple_size_of(static_cast<const T*>(nullptr));
template <class... T>
inline constexpr bool all_parts = ((part_size<T> > 0) && ...);
template <int N, class... T>
inline constexpr bool parts_fit = all_parts<T...> && (part_size<T> + ...) == N;

// The message for parts whose sizes do not add up to the tuple's.
#define SH_DETAIL_TOTAL(T, N)                                                                                 \
  static_assert(!(kTotal == T && kN == N), "sh: the arguments give " #T " components to a " #N                  \
                                           "-component tuple; the sizes of the parts (a number is 1) must add " \
                                           "up to the tuple's (ShPoint4f(p3, 1.0) is 3 + 1)");
#define SH_DETAIL_TOTALS(T) SH_DETAIL_TOTAL(T, 1) SH_DETAIL_TOTAL(T, 2) SH_DETAIL_TOTAL(T, 3) SH_DETAIL_TOTAL(T, 4)
template <int N, class... T>
constexpr void constructor_sizes() {
  static_assert(all_parts<T...>, "sh: each argument of a tuple constructor is a number or a tuple (ShPoint4f(p3, 1.0))");
  if constexpr (all_parts<T...>) {
    constexpr int kTotal = (part_size<T> + ...), kN = N;
    // (At least 2 parts: a total of 2 to 16.)
    SH_DETAIL_TOTALS(2) SH_DETAIL_TOTALS(3) SH_DETAIL_TOTALS(4) SH_DETAIL_TOTALS(5) SH_DETAIL_TOTALS(6)
    SH_DETAIL_TOTALS(7) SH_DETAIL_TOTALS(8) SH_DETAIL_TOTALS(9) SH_DETAIL_TOTALS(10) SH_DETAIL_TOTALS(11)
    SH_DETAIL_TOTALS(12) SH_DETAIL_TOTALS(13) SH_DETAIL_TOTALS(14) SH_DETAIL_TOTALS(15) SH_DETAIL_TOTALS(16)
    static_assert(kTotal <= 16, "sh: the arguments give more components than the tuple has; the sizes of the parts "
                                "must add up to the tuple's");
  }
}
#undef SH_DETAIL_TOTALS
#undef SH_DETAIL_TOTAL
// Components [first, first + count) of r.
inline Ref components(Ref r, int first, int count) {
  for (int k = 0; k < count; ++k) r.swz[size_t(k)] = r.swz[size_t(first + k)];
  for (int k = count; k < 4; ++k) r.swz[size_t(k)] = r.swz[size_t(count - 1)];
  r.count = uint8_t(count);
  return r;
}
}  // namespace detail

// The right side of an assignment: captures where the assignment is. A
// number is broadcast to every component.
template <int N>
struct ShRhs {
  detail::Ref ref;
  ir::SourceLoc loc;
  template <Semantic S>
  ShRhs(const ShGeneric<N, S>& g, std::source_location l = std::source_location::current())
      : ref(g.ref()), loc(detail::to_loc(l)) {}
  ShRhs(double v, std::source_location l = std::source_location::current())
      : ref(detail::literal_ref(v, N)), loc(detail::to_loc(l)) {}
};
// A 1-component right side: v *= s scales every component of v.
struct ShScalarRhs {
  detail::Ref ref;
  ir::SourceLoc loc;
  template <Semantic S>
  ShScalarRhs(const ShGeneric<1, S>& g, std::source_location l = std::source_location::current())
      : ref(g.ref()), loc(detail::to_loc(l)) {}
};
// A handle to N components of a variable or expression node. Copying a
// handle shares the node; the value classes below copy values.
template <int N, Semantic S>
class ShGeneric {
  static_assert(N >= 1 && N <= 4, "tuples have 1 to 4 components");

 public:
  static constexpr int size = N;
  static constexpr Semantic semantic = S;

  explicit ShGeneric(detail::Ref r) : ref_(std::move(r)) { ref_.count = uint8_t(N); }
  // Semantics convert freely between tuples of the same size
  // (ShVector3f(pv) where pv is a point).
  template <Semantic S2>
    requires(S2 != S)
  explicit ShGeneric(const ShGeneric<N, S2>& o) : ref_(o.ref()) {}
  // A scalar from a host number: ShGeneric<1, Param>(16.0). (Explicit, so
  // that `s = 1.0` has one meaning; operators and functions take numbers
  // directly.)
  explicit ShGeneric(double v)
    requires(N == 1)
      : ref_(detail::literal_ref(v, 1)) {}
  // A copy shares the node; it notes where it was made, which is where an
  // assignment `x = y` taking it by value is (see operator=).
  ShGeneric(const ShGeneric& o, std::source_location l = std::source_location::current()) : ref_(o.ref_) {
    detail::note_loc(detail::to_loc(l));
  }
  ShGeneric(ShGeneric&&) = default;
  // A handle does not view a tuple of another size (ShGeneric<3, S> h =
  // c4): the compile-time message says which sizes disagree, where the
  // compiler alone would only say that no conversion exists.
  template <int M, Semantic S2>
    requires(M != N)
  ShGeneric(const ShGeneric<M, S2>&) {
    detail::initialization_sizes<N, M>();
  }

  const detail::Ref& ref() const { return ref_; }

  // Swizzle, component selection and write masking: u(0), v(2,1,0). Each
  // notes its own location, so an error of the statement names its line.
  ShGeneric<1, S> operator()(int a, std::source_location l = std::source_location::current()) const {
    return ShGeneric<1, S>(detail::swizzled(ref_, {a}, noted(l)));
  }
  ShGeneric<2, S> operator()(int a, int b, std::source_location l = std::source_location::current()) const {
    return ShGeneric<2, S>(detail::swizzled(ref_, {a, b}, noted(l)));
  }
  ShGeneric<3, S> operator()(int a, int b, int c, std::source_location l = std::source_location::current()) const {
    return ShGeneric<3, S>(detail::swizzled(ref_, {a, b, c}, noted(l)));
  }
  ShGeneric<4, S> operator()(int a, int b, int c, int d,
                             std::source_location l = std::source_location::current()) const {
    return ShGeneric<4, S>(detail::swizzled(ref_, {a, b, c, d}, noted(l)));
  }

  // Assignment through a handle writes the variable it views (u(0) = ...).
  // A right side of the same type is taken by value: its copy (or the
  // swizzle that made it) noted the statement's location.
  ShGeneric& operator=(ShGeneric o) {
    detail::assign(ref_, o.ref_, detail::current_loc());
    return *this;
  }
  // Another semantic, or a number (broadcast).
  ShGeneric& operator=(const ShRhs<N>& r) {
    detail::assign(ref_, r.ref, r.loc);
    return *this;
  }
  template <int M, Semantic S2>
    requires(M != N)
  ShGeneric& operator=(const ShGeneric<M, S2>&) {
    detail::assignment_sizes<N, M>();
    return *this;
  }

  ShGeneric& operator+=(const ShRhs<N>& r) { return compound(Opcode::Add, r.ref, false, r.loc); }
  ShGeneric& operator-=(const ShRhs<N>& r) { return compound(Opcode::Add, r.ref, true, r.loc); }
  ShGeneric& operator*=(const ShRhs<N>& r) { return compound(Opcode::Mul, r.ref, false, r.loc); }
  ShGeneric& operator/=(const ShRhs<N>& r);
  // Scaling by a scalar: lvv *= sqrt(rsq).
  ShGeneric& operator*=(const ShScalarRhs& r)
    requires(N > 1)
  {
    return compound(Opcode::Mul, detail::broadcast(r.ref, N), false, r.loc);
  }
  ShGeneric& operator/=(const ShScalarRhs& r)
    requires(N > 1);
  template <int M, Semantic S2>
    requires(M != N && M != 1)
  ShGeneric& operator*=(const ShGeneric<M, S2>&) {
    detail::assignment_sizes<N, M>();
    return *this;
  }
  template <int M, Semantic S2>
    requires(M != N && M != 1)
  ShGeneric& operator/=(const ShGeneric<M, S2>&) {
    detail::assignment_sizes<N, M>();
    return *this;
  }
  template <int M, Semantic S2>
    requires(M != N)
  ShGeneric& operator+=(const ShGeneric<M, S2>&) {
    detail::assignment_sizes<N, M>();
    return *this;
  }
  template <int M, Semantic S2>
    requires(M != N)
  ShGeneric& operator-=(const ShGeneric<M, S2>&) {
    detail::assignment_sizes<N, M>();
    return *this;
  }

 protected:
  ShGeneric& compound(Opcode op, detail::Ref src, bool negate, ir::SourceLoc loc) {
    if (negate) src.neg = !src.neg;
    detail::Ref result = detail::emit(op, N, S, {ref_, src});
    detail::assign(ref_, result, loc);
    return *this;
  }
  static ir::SourceLoc noted(const std::source_location& l) {
    ir::SourceLoc loc = detail::to_loc(l);
    detail::note_loc(loc);
    return loc;
  }
  detail::Ref ref_;
};

// A value: ShColor3f, ShRegPoint3f, function parameters and returns. Each
// value class object owns its own variable, so copies have value semantics
// (the optimizer removes the copies).
template <int N, Semantic S>
class ShTuple : public ShGeneric<N, S> {
  using Base = ShGeneric<N, S>;

 public:
  ShTuple(std::source_location l = std::source_location::current())
      : Base(detail::whole(detail::new_value(N, S, detail::to_loc(l)))), loc_(detail::to_loc(l)) {}
  template <Semantic S2>
  ShTuple(const ShGeneric<N, S2>& e, std::source_location l = std::source_location::current()) : ShTuple(l) {
    detail::assign(this->ref_, e.ref(), loc_);
  }
  ShTuple(const ShTuple& o, std::source_location l = std::source_location::current()) : ShTuple(l) {
    detail::assign(this->ref_, o.ref(), loc_);
  }
  ShTuple(ShTuple&& o) noexcept : Base(std::move(o)), loc_(o.loc_) {}
  // A number: every component (ShParam1f i = 0.0; ShColor3f black = 0.0).
  ShTuple(double x, std::source_location l = std::source_location::current()) : ShTuple(l) {
    detail::assign(this->ref_, detail::literal_ref(x, N), loc_);
  }
  // A tuple of another size does not initialize one (ShColor3f c = c4):
  // the compile-time message says which sizes disagree.
  template <int M, Semantic S2>
    requires(M != N)
  ShTuple(const ShGeneric<M, S2>&) : ShTuple(std::source_location::current()) {
    detail::initialization_sizes<N, M>();
  }
  // Concatenation: parts, each a number (1 component) or a tuple, whose
  // sizes add up to N: ShColor3f(0.0, 0.0, 0.0), ShParam4f(x, y, z, 1.0),
  // ShPoint4f(p3, 1.0), ShVector4f(v2, w2), ShParam4f(x, yz, 1.0).
  template <class A, class B>
    requires(detail::parts_fit<N, A, B>)
  ShTuple(const A& a, const B& b, std::source_location l = std::source_location::current()) : ShTuple(l) {
    concatenate({part(a), part(b)});
  }
  template <class A, class B, class C>
    requires(detail::parts_fit<N, A, B, C>)
  ShTuple(const A& a, const B& b, const C& c, std::source_location l = std::source_location::current())
      : ShTuple(l) {
    concatenate({part(a), part(b), part(c)});
  }
  template <class A, class B, class C, class D>
    requires(detail::parts_fit<N, A, B, C, D>)
  ShTuple(const A& a, const B& b, const C& c, const D& d, std::source_location l = std::source_location::current())
      : ShTuple(l) {
    concatenate({part(a), part(b), part(c), part(d)});
  }
  // Anything else is a compile-time error that says what was expected.
  template <class... A>
    requires(sizeof...(A) >= 2 && !(std::is_same_v<std::remove_cvref_t<A>, std::source_location> || ...) &&
             !detail::parts_fit<N, A...>)
  ShTuple(const A&...) : ShTuple(std::source_location::current()) {
    detail::constructor_sizes<N, A...>();
  }

  // Every assignment takes its right side by value: the copy or conversion
  // that makes it records where the statement is (x = y, x = y + z,
  // x = 1.0 all name their own line in errors and in the debug section).
  ShTuple& operator=(ShTuple o) {
    detail::assign(this->ref_, o.ref(), o.loc_);
    return *this;
  }
  template <int M, Semantic S2>
    requires(M != N)
  ShTuple& operator=(const ShGeneric<M, S2>&) {
    detail::assignment_sizes<N, M>();
    return *this;
  }

 private:
  // One part of a concatenation and its size.
  struct Part {
    detail::Ref ref;
    int size;
  };
  template <class T>
  static Part part(const T& x) {
    if constexpr (std::is_arithmetic_v<T>)
      return {detail::literal_ref(double(x), 1), 1};
    else
      return {x.ref(), detail::part_size<T>};
  }
  void concatenate(std::initializer_list<Part> parts) {
    // All numbers: one literal. Otherwise each part is assigned to its
    // components.
    bool literal = true;
    float v[4] = {};
    int k = 0;
    for (const Part& p : parts)
      for (int c = 0; c < p.size; ++c, ++k) {
        literal = literal && detail::is_literal(p.ref);
        v[k] = literal ? detail::literal_value(detail::components(p.ref, c, 1)) : 0.0f;
      }
    if (literal) {
      detail::assign(this->ref_, detail::whole(detail::new_literal(v, N, S)), loc_);
      return;
    }
    k = 0;
    for (const Part& p : parts) {
      detail::assign(detail::components(this->ref_, k, p.size), p.ref, loc_);
      k += p.size;
    }
  }
  ir::SourceLoc loc_;  // where this value was made
};

// Inputs: unpacked from the incoming packet in declaration order.
template <int N, Semantic S, formats::Storage St = formats::Storage::F32>
class ShInput : public ShGeneric<N, S> {
 public:
  ShInput(std::source_location l = std::source_location::current())
      : ShGeneric<N, S>(detail::whole(detail::declare_input(N, S, St, nullptr, detail::to_loc(l)))) {}
  explicit ShInput(const char* name, std::source_location l = std::source_location::current())
      : ShGeneric<N, S>(detail::whole(detail::declare_input(N, S, St, name, detail::to_loc(l)))) {}
  ShInput(const ShInput&) = delete;
  using ShGeneric<N, S>::operator=;
};

// Outputs: packed into the outgoing packet in declaration order.
template <int N, Semantic S, formats::Storage St = formats::Storage::F32>
class ShOutput : public ShGeneric<N, S> {
 public:
  ShOutput(std::source_location l = std::source_location::current())
      : ShGeneric<N, S>(detail::whole(detail::declare_output(N, S, St, nullptr, detail::to_loc(l)))) {}
  explicit ShOutput(const char* name, std::source_location l = std::source_location::current())
      : ShGeneric<N, S>(detail::whole(detail::declare_output(N, S, St, name, detail::to_loc(l)))) {}
  // Pass-through: ShOutputTexCoord2f uo(ui).
  template <Semantic S2>
  explicit ShOutput(const ShGeneric<N, S2>& init, std::source_location l = std::source_location::current())
      : ShOutput(l) {
    detail::assign(this->ref_, init.ref(), detail::to_loc(l));
  }
  template <int M, Semantic S2>
    requires(M != N)
  explicit ShOutput(const ShGeneric<M, S2>&) : ShOutput(std::source_location::current()) {
    detail::initialization_sizes<N, M>();
  }
  ShOutput(const ShOutput&) = delete;
  // Every right side converts to ShRhs, which records the statement's
  // location (fc = c, fc = 1.0 included).
  ShOutput& operator=(const ShRhs<N>& r) {
    detail::assign(this->ref_, r.ref, r.loc);
    return *this;
  }
  ShOutput& operator=(const ShOutput& o) {
    detail::assign(this->ref_, o.ref(), detail::current_loc());
    return *this;
  }
  template <int M, Semantic S2>
    requires(M != N)
  ShOutput& operator=(const ShGeneric<M, S2>&) {
    detail::assignment_sizes<N, M>();
    return *this;
  }
  using ShGeneric<N, S>::operator+=;
  using ShGeneric<N, S>::operator-=;
  using ShGeneric<N, S>::operator*=;
  using ShGeneric<N, S>::operator/=;
};

// A named attribute: set outside definitions, read-only inside; reading
// one in a shader binds it.
template <int N, Semantic S>
class ShAttribute : public ShGeneric<N, S> {
  using Base = ShGeneric<N, S>;

 public:
  explicit ShAttribute(const char* name = nullptr, std::source_location l = std::source_location::current())
      : Base(detail::whole(detail::declare_attribute(N, S, formats::AttributeKind::Tuple, name, nullptr,
                                                     detail::to_loc(l)))) {}
  template <class... T>
    requires(sizeof...(T) == N && (std::is_arithmetic_v<T> && ...))
  ShAttribute(const char* name, T... xs) : ShAttribute(name) {
    float v[4] = {float(xs)...};
    detail::set_attribute_values(this->ref_.var, v, N);
  }
  ShAttribute(const ShAttribute&) = delete;

  ShAttribute& operator=(const ShRhs<N>& r) {
    detail::set_attribute(this->ref_.var, r.ref, r.loc);
    return *this;
  }
  ShAttribute& operator=(const ShAttribute& o) {
    detail::set_attribute(this->ref_.var, o.ref(), detail::current_loc());
    return *this;
  }
  template <int M, Semantic S2>
    requires(M != N)
  ShAttribute& operator=(const ShGeneric<M, S2>&) {
    detail::assignment_sizes<N, M>();
    return *this;
  }
  template <class... T>
    requires(sizeof...(T) == N && (std::is_arithmetic_v<T> && ...))
  void set(T... xs) {
    float v[4] = {float(xs)...};
    detail::set_attribute_values(this->ref_.var, v, N);
  }
  std::array<float, 4> value() const { return detail::value_of(this->ref_, detail::current_loc()); }
  const std::string& name() const { return this->ref_.var->name; }
  void push() { detail::push_attribute(this->ref_.var); }
  void pop(std::source_location l = std::source_location::current()) {
    detail::pop_attribute(this->ref_.var, detail::to_loc(l));
  }
};

// ---- operators ------------------------------------------------------------

namespace detail {
template <int N, Semantic S>
ShGeneric<N, S> make(Ref r) {
  return ShGeneric<N, S>(std::move(r));
}
inline Ref negated(Ref r) {
  r.neg = !r.neg;
  return r;
}
}  // namespace detail

template <int N, Semantic S>
ShGeneric<N, S> operator-(const ShGeneric<N, S>& a) {
  return detail::make<N, S>(detail::negated(a.ref()));
}

#define SH_DETAIL_BINARY(OPNAME, BODY_SAME, SEM)                                                  \
  template <int N, Semantic S1, Semantic S2>                                                  \
  ShGeneric<N, SEM> OPNAME(const ShGeneric<N, S1>& a, const ShGeneric<N, S2>& b) {            \
    const detail::Ref &ra = a.ref(), &rb = b.ref();                                           \
    return detail::make<N, SEM>(BODY_SAME);                                                   \
  }                                                                                           \
  template <int N, Semantic S1, Semantic S2>                                                  \
    requires(N > 1)                                                                           \
  ShGeneric<N, S1> OPNAME(const ShGeneric<N, S1>& a, const ShGeneric<1, S2>& bs) {            \
    const detail::Ref& ra = a.ref();                                                          \
    detail::Ref rb = detail::broadcast(bs.ref(), N);                                          \
    return detail::make<N, S1>(BODY_SAME);                                                    \
  }                                                                                           \
  template <int N, Semantic S1, Semantic S2>                                                  \
    requires(N > 1)                                                                           \
  ShGeneric<N, S2> OPNAME(const ShGeneric<1, S1>& as, const ShGeneric<N, S2>& b) {            \
    detail::Ref ra = detail::broadcast(as.ref(), N);                                          \
    const detail::Ref& rb = b.ref();                                                          \
    return detail::make<N, S2>(BODY_SAME);                                                    \
  }                                                                                           \
  template <int N, Semantic S>                                                                \
  ShGeneric<N, S> OPNAME(const ShGeneric<N, S>& a, double bv) {                               \
    [[maybe_unused]] constexpr Semantic S1 = S, S2 = S;                                       \
    const detail::Ref& ra = a.ref();                                                          \
    detail::Ref rb = detail::literal_ref(bv, N);                                              \
    return detail::make<N, S>(BODY_SAME);                                                     \
  }                                                                                           \
  template <int N, Semantic S>                                                                \
  ShGeneric<N, S> OPNAME(double av, const ShGeneric<N, S>& b) {                               \
    [[maybe_unused]] constexpr Semantic S1 = S, S2 = S;                                       \
    detail::Ref ra = detail::literal_ref(av, N);                                              \
    const detail::Ref& rb = b.ref();                                                          \
    return detail::make<N, S>(BODY_SAME);                                                     \
  }                                                                                           \
  template <int N, int M, Semantic S1, Semantic S2>                                           \
    requires(N != M && N > 1 && M > 1)                                                        \
  ShGeneric<N, S1> OPNAME(const ShGeneric<N, S1>& a, const ShGeneric<M, S2>&) {               \
    detail::operand_sizes<N, M>();                                                            \
    return a;                                                                                 \
  }

// The result semantic of a mixed pair is the left one's except for + and -.
SH_DETAIL_BINARY(operator+, detail::emit(Opcode::Add, N, S1, {ra, rb}), detail::add_semantic(S1, S2, false))
SH_DETAIL_BINARY(operator-, detail::emit(Opcode::Add, N, S1, {ra, detail::negated(rb)}),
                 detail::add_semantic(S1, S2, true))
SH_DETAIL_BINARY(operator*, detail::emit(Opcode::Mul, N, S1, {ra, rb}), S1)
SH_DETAIL_BINARY(min, detail::emit(Opcode::Min, N, S1, {ra, rb}), S1)
SH_DETAIL_BINARY(max, detail::emit(Opcode::Max, N, S1, {ra, rb}), S1)
SH_DETAIL_BINARY(pow, detail::pow_ref(ra, rb, N), S1)
SH_DETAIL_BINARY(operator/, detail::divide(ra, rb, N), S1)

// Comparisons give 1 (true) or 0 per component; conditions use 1-tuples.
SH_DETAIL_BINARY(operator<, detail::emit(Opcode::Slt, N, Semantic::Param, {ra, rb}), Semantic::Param)
SH_DETAIL_BINARY(operator>, detail::emit(Opcode::Slt, N, Semantic::Param, {rb, ra}), Semantic::Param)
SH_DETAIL_BINARY(operator<=, detail::emit(Opcode::Sge, N, Semantic::Param, {rb, ra}), Semantic::Param)
SH_DETAIL_BINARY(operator>=, detail::emit(Opcode::Sge, N, Semantic::Param, {ra, rb}), Semantic::Param)
SH_DETAIL_BINARY(operator==, detail::emit(Opcode::Seq, N, Semantic::Param, {ra, rb}), Semantic::Param)
SH_DETAIL_BINARY(operator!=, detail::emit(Opcode::Sne, N, Semantic::Param, {ra, rb}), Semantic::Param)
// Conditions combine as 0/1 values.
SH_DETAIL_BINARY(operator&&, detail::emit(Opcode::Min, N, Semantic::Param, {ra, rb}), Semantic::Param)
SH_DETAIL_BINARY(operator||, detail::emit(Opcode::Max, N, Semantic::Param, {ra, rb}), Semantic::Param)
#undef SH_DETAIL_BINARY

template <int N, Semantic S>
ShGeneric<N, Semantic::Param> operator!(const ShGeneric<N, S>& a) {
  return detail::make<N, Semantic::Param>(
      detail::emit(Opcode::Seq, N, Semantic::Param, {a.ref(), detail::literal_ref(0.0, N)}));
}

// The inner product: (a|b); a number is that number in every component.
template <int N, Semantic S1, Semantic S2>
ShGeneric<1, Semantic::Param> operator|(const ShGeneric<N, S1>& a, const ShGeneric<N, S2>& b) {
  return detail::make<1, Semantic::Param>(detail::dot(a.ref(), b.ref(), N));
}
template <int N, Semantic S>
ShGeneric<1, Semantic::Param> operator|(const ShGeneric<N, S>& a, double b) {
  return detail::make<1, Semantic::Param>(detail::dot(a.ref(), detail::literal_ref(b, N), N));
}
template <int N, Semantic S>
ShGeneric<1, Semantic::Param> operator|(double a, const ShGeneric<N, S>& b) {
  return detail::make<1, Semantic::Param>(detail::dot(detail::literal_ref(a, N), b.ref(), N));
}
template <int N, int M, Semantic S1, Semantic S2>
  requires(N != M)
ShGeneric<1, Semantic::Param> operator|(const ShGeneric<N, S1>& a, const ShGeneric<M, S2>&) {
  detail::operand_sizes<N, M>();
  return ShGeneric<1, Semantic::Param>(a.ref());
}
// The cross product of 3-tuples: (a&b).
template <Semantic S1, Semantic S2>
ShGeneric<3, S1> operator&(const ShGeneric<3, S1>& a, const ShGeneric<3, S2>& b) {
  return detail::make<3, S1>(detail::emit(Opcode::Xpd, 3, S1, {a.ref(), b.ref()}));
}
template <Semantic S>
ShGeneric<3, S> operator&(const ShGeneric<3, S>& a, double b) {
  return detail::make<3, S>(detail::emit(Opcode::Xpd, 3, S, {a.ref(), detail::literal_ref(b, 3)}));
}
template <Semantic S>
ShGeneric<3, S> operator&(double a, const ShGeneric<3, S>& b) {
  return detail::make<3, S>(detail::emit(Opcode::Xpd, 3, S, {detail::literal_ref(a, 3), b.ref()}));
}
template <int N, int M, Semantic S1, Semantic S2>
  requires(N != 3 || M != 3)
ShGeneric<3, S1> operator&(const ShGeneric<N, S1>&, const ShGeneric<M, S2>&) {
  static_assert(detail::always<N == 3 && M == 3>,
                "sh: the cross product (a & b, cross(a, b)) is defined for 3-component tuples only");
  return ShGeneric<3, S1>(detail::Ref{});
}

template <int N, Semantic S>
ShGeneric<N, S>& ShGeneric<N, S>::operator/=(const ShRhs<N>& r) {
  detail::assign(ref_, detail::divide(ref_, r.ref, N), r.loc);
  return *this;
}
template <int N, Semantic S>
ShGeneric<N, S>& ShGeneric<N, S>::operator/=(const ShScalarRhs& r)
  requires(N > 1)
{
  detail::assign(ref_, detail::divide(ref_, detail::broadcast(r.ref, N), N), r.loc);
  return *this;
}

}  // namespace sh
