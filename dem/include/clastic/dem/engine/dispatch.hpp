// Choosing a kernel once per pass: runtime flags become compile-time template arguments, so the
// instantiated pass carries no branch for a disabled effect (LIGGGHTS templates its contact
// styles the same way; docs/architecture.md, "Disabled physics costs nothing").
// dispatch(f, a, b) calls f(bool_constant<a>, bool_constant<b>).
#pragma once

#include <type_traits>

namespace clastic::dem {

template <class F> void dispatch(F&& f) {
  f();
}

template <class F, class... Bs> void dispatch(F&& f, bool b, Bs... rest) {
  if (b)
    dispatch([&](auto... c) { f(std::true_type{}, c...); }, rest...);
  else
    dispatch([&](auto... c) { f(std::false_type{}, c...); }, rest...);
}

} // namespace clastic::dem
