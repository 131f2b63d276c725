// The contact-law slot: every contact law of the engine, listed once. A law is one header
// (contact_linear.hpp, contact_hertz_mindlin.hpp: its parameter struct with the scalar kernel
// pair<Viscous, Tangential, Energy>, the SIMD batch kernel, the (wall, ball) form, the
// stiffnesses of the critical time step, strain energy and the bond-to-contact hand-over) plus
// its parameters (contact_law.cpp). System holds a ContactLaw and turns the law into a template
// argument once per pass (std::visit, as dispatch.hpp does for the effects), so no contact
// tests which law it runs (docs/dem.md, "Contact laws").
#pragma once

#include "clastic/dem/engine/contact_hertz_mindlin.hpp"
#include "clastic/dem/engine/contact_linear.hpp"

#include "clastic/core/params.hpp"

#include <cstddef>
#include <string>
#include <variant>
#include <vector>

namespace clastic::dem {

/// The registry: one alternative per law (the first is the default). Adding a law: its header
/// and one entry here; its parameters in contact_law.cpp.
using ContactLaw = std::variant<LinearContact, HertzMindlinContact>;

/// The law's name (contact.law in a scene).
[[nodiscard]] inline std::string contact_law_name(const ContactLaw& law) {
  return std::visit([](const auto& l) { return std::string(l.kName); }, law);
}
[[nodiscard]] inline std::vector<std::string> contact_law_names() {
  std::vector<std::string> out;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (out.emplace_back(std::variant_alternative_t<I, ContactLaw>::kName), ...);
  }
  (std::make_index_sequence<std::variant_size_v<ContactLaw>>{});
  return out;
}
/// The default-constructed law of alternative `index` (checkpoints store the index, then the
/// law's bytes).
[[nodiscard]] inline ContactLaw contact_law_of_index(std::size_t index) {
  ContactLaw out;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((index == I ? (void)out.emplace<I>() : (void)0), ...);
  }
  (std::make_index_sequence<std::variant_size_v<ContactLaw>>{});
  return out;
}

/// Operations every law provides, on whichever the variant holds: the preparation and the
/// protocols use these, never a law's own fields (docs/architecture.md, "Contact laws").
/// The law with its stiffness scaled by f (linear: kn; hertz_mindlin: Young's modulus).
[[nodiscard]] inline ContactLaw with_stiffness_factor(const ContactLaw& law, double f) {
  return std::visit([f](const auto& l) -> ContactLaw { return l.with_stiffness_factor(f); }, law);
}
/// The law with friction coefficient f.
[[nodiscard]] inline ContactLaw with_friction(const ContactLaw& law, double f) {
  return std::visit([f](const auto& l) -> ContactLaw { return l.with_friction(f); }, law);
}
/// The law without tangential force (no shear spring, no friction).
[[nodiscard]] inline ContactLaw without_tangential(const ContactLaw& law) {
  return std::visit([](const auto& l) -> ContactLaw { return l.without_tangential(); }, law);
}
[[nodiscard]] inline double friction_of(const ContactLaw& law) {
  return std::visit([](const auto& l) { return l.friction; }, law);
}
[[nodiscard]] inline bool is_tangential(const ContactLaw& law) {
  return std::visit([](const auto& l) { return l.tangential(); }, law);
}
/// The normal and shear stiffness a contact of two balls of radius r counts before it has an
/// overlap (linear: kn, ks; hertz_mindlin: the tangent stiffnesses at an overlap of 0.01 r):
/// the force scale of a rest criterion, the stiffness a servo wall's gain divides by.
[[nodiscard]] inline double free_stiffness(const ContactLaw& law, double r) {
  return std::visit([r](const auto& l) { return l.free_stiffness(r); }, law);
}
[[nodiscard]] inline double free_shear_stiffness(const ContactLaw& law, double r) {
  return std::visit([r](const auto& l) { return l.free_shear_stiffness(r); }, law);
}

/// The declared parameters of the contact laws in one table named `section` (scene `contact`,
/// grain materials): `law` (one of contact_law_names(), default linear) and every law's
/// parameters; those of another law than the one chosen are errors (read_contact_law).
[[nodiscard]] std::vector<ParamSpec> contact_law_specs();
/// The law a table read with contact_law_specs() declares; InputError naming the key for a
/// parameter of another law or a relation that does not hold.
[[nodiscard]] ContactLaw read_contact_law(const ParamValues& v);

} // namespace clastic::dem
