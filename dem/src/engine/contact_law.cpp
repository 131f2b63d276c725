// The declared parameters of the contact laws of the slot (contact_law.hpp): one table for
// every law, `law` choosing which; a parameter of another law than the chosen one is an error.
#include "clastic/dem/engine/contact_law.hpp"

#include <fmt/format.h>

namespace clastic::dem {

namespace {
template <class F> void for_each_law(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f(std::variant_alternative_t<I, ContactLaw>{}), ...);
  }
  (std::make_index_sequence<std::variant_size_v<ContactLaw>>{});
}
} // namespace

std::vector<ParamSpec> contact_law_specs() {
  std::vector<ParamSpec> out;
  out.push_back(choice("law", contact_law_names(), std::string(LinearContact::kName),
                       "contact law (docs/dem.md, \"Contact laws\")"));
  out.push_back(real("friction", "-", 0.0, 0.0, 100.0, "Coulomb friction coefficient"));
  for_each_law([&](auto l) {
    const auto specs = decltype(l)::param_specs();
    out.insert(out.end(), specs.begin(), specs.end());
  });
  return out;
}

ContactLaw read_contact_law(const ParamValues& v) {
  const std::string& name = v.text("law");
  ContactLaw law;
  for_each_law([&](auto l) {
    using L = decltype(l);
    if (name == L::kName) {
      law = L::from_params(v);
      return;
    }
    for (const auto& s : L::param_specs())
      v.require(!v.given(s.name), s.name, fmt::format("a parameter of law {}", L::kName),
                fmt::format("the parameters of law {} ({})", name, v.key_path("law")));
  });
  return law;
}

} // namespace clastic::dem
