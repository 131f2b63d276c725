// The material-model registry (model.hpp; docs/constitutive.md, "Adding a model").
//
// To add a model: write constitutive/src/model_<name>.cpp defining
//     MaterialModel <name>_model();
// (its table, its build function and its Material), add the file to constitutive/CMakeLists.txt
// and add one line X(<name>) to CLASTIC_MATERIAL_MODELS below.
#include "clastic/constitutive/model.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"

#include <algorithm>
#include <stdexcept>

// The registered models, one line each, in the order `clastic params` lists them.
#define CLASTIC_MATERIAL_MODELS(X)                                                                 \
  X(mcc)                                                                                           \
  X(breakage_cam_clay)                                                                             \
  X(linear_elastic)

namespace clastic::constitutive {

#define CLASTIC_DECLARE_MODEL(n) MaterialModel n##_model();
CLASTIC_MATERIAL_MODELS(CLASTIC_DECLARE_MODEL)
#undef CLASTIC_DECLARE_MODEL

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names)
    s += (s.empty() ? "" : ", ") + n;
  return s;
}

} // namespace

const std::vector<std::string>& material_model_names() {
  // Names only: the tables (which list these names as the choices of `model`) are built later.
#define CLASTIC_MODEL_NAME(n) #n,
  static const std::vector<std::string> names = {CLASTIC_MATERIAL_MODELS(CLASTIC_MODEL_NAME)};
#undef CLASTIC_MODEL_NAME
  return names;
}

const std::vector<MaterialModel>& material_models() {
#define CLASTIC_MODEL_ENTRY(n) n##_model(),
  static const std::vector<MaterialModel> models = {CLASTIC_MATERIAL_MODELS(CLASTIC_MODEL_ENTRY)};
#undef CLASTIC_MODEL_ENTRY
  return models;
}

const MaterialModel& material_model(const std::string& name) {
  for (const auto& m : material_models())
    if (m.name == name) return m;
  throw std::invalid_argument("unknown material model '" + name +
                              "' (registered: " + joined(material_model_names()) + ")");
}

ParamValues read_material(const Section& section) {
  std::string name = "mcc";
  if (section.is_map() && section.has("model")) {
    const YAML::Node n = section.node()["model"];
    const auto& names = material_model_names();
    if (!n.IsScalar() || std::find(names.begin(), names.end(), n.Scalar()) == names.end())
      throw InputError(section.where(n), section.key_path("model"),
                       n.IsScalar() ? n.Scalar() : "<not a scalar>", "unknown material model",
                       "one of: " + joined(names));
    name = n.Scalar();
  }
  return section.read(material_model(name).table());
}

ParamValues material_values(const std::string& model, const std::map<std::string, double>& reals,
                            const std::map<std::string, std::string>& choices,
                            const std::string& origin) {
  const auto& names = material_model_names();
  if (std::find(names.begin(), names.end(), model) == names.end())
    throw InputError({origin, 0, 0}, "material.model", model, "unknown material model",
                     "one of: " + joined(names));
  std::map<std::string, std::string> texts = choices;
  texts["model"] = model;
  return material_model(model).table().values(reals, texts, "material", origin);
}

const std::string& model_name(const ParamValues& material) {
  return material.text("model");
}

MaterialPtr build_material(const ParamValues& material, const StepOptions& integrator) {
  return material_model(model_name(material)).build(material, integrator);
}

} // namespace clastic::constitutive
