// Tuples of the language: ShGeneric (an expression handle), the value
// classes (ShColor3f, ShRegPoint3f, ...), inputs, outputs and attributes,
// and the operators of section 5 of the paper.
#pragma once

#include <initializer_list>
#include <source_location>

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
}  // namespace detail

// The right side of an assignment: captures where the assignment is.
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
  // Scalars from host numbers: max(0, x), 1.0 / x.
  ShGeneric(double v)
    requires(N == 1)
      : ref_(detail::literal_ref(v, 1)) {}

  const detail::Ref& ref() const { return ref_; }

  // Swizzle, component selection and write masking: u(0), v(2,1,0).
  ShGeneric<1, S> operator()(int a) const { return ShGeneric<1, S>(detail::swizzled(ref_, {a}, detail::current_loc())); }
  ShGeneric<2, S> operator()(int a, int b) const {
    return ShGeneric<2, S>(detail::swizzled(ref_, {a, b}, detail::current_loc()));
  }
  ShGeneric<3, S> operator()(int a, int b, int c) const {
    return ShGeneric<3, S>(detail::swizzled(ref_, {a, b, c}, detail::current_loc()));
  }
  ShGeneric<4, S> operator()(int a, int b, int c, int d) const {
    return ShGeneric<4, S>(detail::swizzled(ref_, {a, b, c, d}, detail::current_loc()));
  }

  // Assignment through a handle writes the variable it views (u(0) = ...).
  ShGeneric& operator=(const ShRhs<N>& r) {
    detail::assign(ref_, r.ref, r.loc);
    return *this;
  }
  ShGeneric& operator=(const ShGeneric& o) {
    detail::assign(ref_, o.ref_, detail::current_loc());
    return *this;
  }
  ShGeneric(const ShGeneric&) = default;
  ShGeneric(ShGeneric&&) = default;

  ShGeneric& operator+=(const ShRhs<N>& r) { return compound(Opcode::Add, r.ref, false, r.loc); }
  ShGeneric& operator-=(const ShRhs<N>& r) { return compound(Opcode::Add, r.ref, true, r.loc); }
  ShGeneric& operator*=(const ShRhs<N>& r) { return compound(Opcode::Mul, r.ref, false, r.loc); }
  ShGeneric& operator/=(const ShRhs<N>& r);
  // Scaling by a scalar: lvv *= sqrt(rsq).
  ShGeneric& operator*=(const ShRhs<1>& r)
    requires(N > 1)
  {
    return compound(Opcode::Mul, detail::broadcast(r.ref, N), false, r.loc);
  }
  ShGeneric& operator/=(const ShRhs<1>& r)
    requires(N > 1);

 protected:
  ShGeneric& compound(Opcode op, detail::Ref src, bool negate, ir::SourceLoc loc) {
    if (negate) src.neg = !src.neg;
    detail::Ref result = detail::emit(op, N, S, {ref_, src});
    detail::assign(ref_, result, loc);
    return *this;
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
      : Base(detail::whole(detail::new_value(N, S, detail::to_loc(l)))) {}
  template <Semantic S2>
  ShTuple(const ShGeneric<N, S2>& e, std::source_location l = std::source_location::current())
      : ShTuple(l) {
    detail::assign(this->ref_, e.ref(), detail::to_loc(l));
  }
  ShTuple(const ShTuple& o) : Base(detail::whole(detail::new_value(N, S, detail::current_loc()))) {
    detail::assign(this->ref_, o.ref(), detail::current_loc());
  }
  ShTuple(ShTuple&& o) noexcept : Base(std::move(o)) {}
  ShTuple(double x, std::source_location l = std::source_location::current())
    requires(N == 1)
      : ShTuple(l) {
    detail::assign(this->ref_, detail::literal_ref(x, 1), detail::to_loc(l));
  }
  // ShColor3f(0.0, 0.0, 0.0): literal components.
  template <class... T>
    requires(sizeof...(T) == N && N > 1 && (std::is_arithmetic_v<T> && ...))
  ShTuple(T... xs) : ShTuple(std::source_location::current()) {
    float v[4] = {float(xs)...};
    detail::assign(this->ref_, detail::whole(detail::new_literal(v, N, S)), detail::current_loc());
  }
  // ShRegVector3f((vvv|t1), (vvv|t2), (vvv|nv)): one scalar per component.
  template <Semantic... S2>
    requires(sizeof...(S2) == N && N > 1)
  ShTuple(const ShGeneric<1, S2>&... xs) : ShTuple(std::source_location::current()) {
    int k = 0;
    (assign_component(k++, xs.ref()), ...);
  }

  using Base::operator=;
  ShTuple& operator=(const ShTuple& o) {
    detail::assign(this->ref_, o.ref(), detail::current_loc());
    return *this;
  }
  ShTuple& operator=(const ShRhs<N>& r) {
    detail::assign(this->ref_, r.ref, r.loc);
    return *this;
  }

 private:
  void assign_component(int k, const detail::Ref& src) {
    detail::assign(detail::swizzled(this->ref_, {k}, detail::current_loc()), src, detail::current_loc());
  }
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
  ShOutput(const ShOutput&) = delete;
  using ShGeneric<N, S>::operator=;
  ShOutput& operator=(const ShRhs<N>& r) {
    detail::assign(this->ref_, r.ref, r.loc);
    return *this;
  }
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
  ShAttribute& operator=(const ShAttribute& o) { return *this = ShRhs<N>(o); }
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

// The inner product: (a|b).
template <int N, Semantic S1, Semantic S2>
ShGeneric<1, Semantic::Param> operator|(const ShGeneric<N, S1>& a, const ShGeneric<N, S2>& b) {
  return detail::make<1, Semantic::Param>(detail::dot(a.ref(), b.ref(), N));
}
// The cross product of 3-tuples: (a&b).
template <Semantic S1, Semantic S2>
ShGeneric<3, S1> operator&(const ShGeneric<3, S1>& a, const ShGeneric<3, S2>& b) {
  return detail::make<3, S1>(detail::emit(Opcode::Xpd, 3, S1, {a.ref(), b.ref()}));
}

template <int N, Semantic S>
ShGeneric<N, S>& ShGeneric<N, S>::operator/=(const ShRhs<N>& r) {
  detail::assign(ref_, detail::divide(ref_, r.ref, N), r.loc);
  return *this;
}
template <int N, Semantic S>
ShGeneric<N, S>& ShGeneric<N, S>::operator/=(const ShRhs<1>& r)
  requires(N > 1)
{
  detail::assign(ref_, detail::divide(ref_, detail::broadcast(r.ref, N), N), r.loc);
  return *this;
}

}  // namespace sh
