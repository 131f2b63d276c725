// The material-model seam (docs/constitutive.md, "Material models and the registry").
//
// A model is one source file and one registry line (constitutive/src/model_registry.cpp). It
// declares its parameter table (units, bounds and defaults, once), builds a Material from values
// read against that table (every relation check there), gives the initial state at a stress and
// names its internal variables. The element-test driver, the FE point law and the calibration
// know models only through this header: none of them names a model.
#pragma once

#include "clastic/constitutive/material.hpp"
#include "clastic/constitutive/mcc.hpp"
#include "clastic/core/params.hpp"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace clastic {
class Section;
}

namespace clastic::constitutive {

/// One internal variable of a model: MaterialState::internal[i] holds the i-th of
/// Material::internals(). `name` is a glossary name (core/src/glossary.cpp): the records'
/// series/<name> and the VTU field of the FE output.
struct InternalVariable {
  std::string name;
  std::string unit;
  std::string doc;
};

/// A material built from values: its pure step function and what drivers need around it.
class Material {
public:
  virtual ~Material() = default;

  /// The registry name of its model.
  [[nodiscard]] virtual const std::string& model() const = 0;
  /// The pure step function of material.hpp.
  [[nodiscard]] virtual StepResult step(const MaterialState& start, const Vec6& d_eps) const = 0;
  /// The elastic tangent at a state (FE predictor, drivers).
  [[nodiscard]] virtual Mat6 elastic_tangent(const MaterialState& s) const = 0;
  /// The state at `stress` with void ratio e0 and its hardening set `ocr` times the yield
  /// surface through the stress (ocr >= 1; the FE initial state). Throws clastic::Error when the
  /// stress is outside the model's domain.
  [[nodiscard]] virtual MaterialState state_from_stress(const Vec6& stress, double ocr,
                                                        double e0) const = 0;
  /// An isotropic state at p0 with preconsolidation pressure pc0 >= p0 (element tests; models
  /// without hardening ignore pc0).
  [[nodiscard]] virtual MaterialState isotropic_state(double p0, double pc0, double e0) const = 0;
  /// Its internal variables, in the order of MaterialState::internal.
  [[nodiscard]] virtual const std::vector<InternalVariable>& internals() const = 0;
  /// Whether its stiffness and strength vanish at p = 0 (an FE run then needs an initial stress).
  [[nodiscard]] virtual bool needs_confinement() const { return true; }
};

using MaterialPtr = std::shared_ptr<const Material>;

/// A registry entry.
struct MaterialModel {
  std::string name;
  std::string doc; ///< one line
  const ParamTable& (*table)() = nullptr;
  /// Builds the material from values read against table(), with every relation check (errors
  /// name the parameter). `integrator` is ignored by models that do not use one.
  MaterialPtr (*build)(const ParamValues& material, const StepOptions& integrator) = nullptr;
  bool uses_integrator = true; ///< reads the `integrator` section
};

/// Every registered model, in registry order.
const std::vector<MaterialModel>& material_models();
/// Their names (the allowed values of `material.model`).
const std::vector<std::string>& material_model_names();
/// The entry of `name`; throws std::invalid_argument naming the registered ones otherwise.
const MaterialModel& material_model(const std::string& name);

/// Reads a `material` section: its `model` key (default `mcc`; an unknown name is an InputError
/// listing the registered ones) chooses the table the section is read against.
ParamValues read_material(const Section& section);
/// Values of `model` from a name-to-value map (what an optimiser holds), through the same
/// declared bounds as a file: an unknown name, a non-finite or out-of-range value is an
/// InputError naming the parameter (at `origin`). Parameters not in the maps take their
/// defaults.
ParamValues material_values(const std::string& model, const std::map<std::string, double>& reals,
                            const std::map<std::string, std::string>& choices = {},
                            const std::string& origin = "<values>");
/// The model's name in values read by read_material or material_values.
const std::string& model_name(const ParamValues& material);
/// Builds the material of values (relation checks included; InputError naming the parameter).
MaterialPtr build_material(const ParamValues& material, const StepOptions& integrator = {});

} // namespace clastic::constitutive
