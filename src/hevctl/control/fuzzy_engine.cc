// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/control/fuzzy_engine.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include <fl/Headers.h>

#include "hevctl/core/format.h"
#include "hevctl/core/limits.h"

namespace hevctl::control {

struct FuzzyInferenceSystem::Impl {
  std::unique_ptr<fl::Engine> engine;
  std::string source;
  // Cached raw pointers into *engine (owned by it), in index order, for evaluate().
  std::vector<fl::InputVariable*> inputs;
  std::vector<fl::OutputVariable*> outputs;

  void bind() {
    inputs.clear();
    outputs.clear();
    for (std::size_t i = 0; i < engine->numberOfInputVariables(); ++i) {
      inputs.push_back(engine->getInputVariable(i));
    }
    for (std::size_t i = 0; i < engine->numberOfOutputVariables(); ++i) {
      outputs.push_back(engine->getOutputVariable(i));
    }
  }
};

namespace {

// Appends the conjuncts of a pure-"and" expression tree; false when an "or" or a hedge occurs.
bool collect_conjuncts(const fl::Expression* expression, std::vector<FuzzyProposition>& out) {
  if (expression == nullptr) return false;
  if (expression->type() == fl::Expression::Proposition) {
    const auto* p = static_cast<const fl::Proposition*>(expression);
    if (p->variable == nullptr || p->term == nullptr || !p->hedges.empty()) return false;
    out.push_back({p->variable->getName(), p->term->getName()});
    return true;
  }
  const auto* op = static_cast<const fl::Operator*>(expression);
  if (op->name != fl::Rule::andKeyword()) return false;
  return collect_conjuncts(op->left, out) && collect_conjuncts(op->right, out);
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

FuzzyInferenceSystem::FuzzyInferenceSystem(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

FuzzyInferenceSystem FuzzyInferenceSystem::from_text(std::string_view text, FuzzyFormat format,
                                                     std::string_view source) {
  // fuzzylite logs the errors it catches to stderr; hevctl reports them itself (a library must
  // not print), so its logging is switched off once, before the first import.
  static const bool kLoggingOff = [] {
    fl::fuzzylite::setLogging(false);
    return true;
  }();
  static_cast<void>(kLoggingOff);
  const char* format_name = format == FuzzyFormat::kFll ? "FLL" : "FIS";
  auto impl = std::make_unique<Impl>();
  impl->source = std::string(source);
  try {
    const std::string content(text);
    if (format == FuzzyFormat::kFll) {
      impl->engine.reset(fl::FllImporter().fromString(content));
    } else {
      impl->engine.reset(fl::FisImporter().fromString(content));
    }
  } catch (const fl::Exception& e) {
    throw FuzzyRuleBaseError(std::string("fuzzy rule base ") + impl->source + " (" + format_name +
                             "): " + e.getWhat());
  } catch (const std::exception& e) {
    throw FuzzyRuleBaseError(std::string("fuzzy rule base ") + impl->source + " (" + format_name +
                             "): " + e.what());
  }
  if (!impl->engine) {
    throw FuzzyRuleBaseError("fuzzy rule base " + impl->source + ": fuzzylite returned no engine");
  }
  fl::Engine& engine = *impl->engine;
  std::string status;
  if (!engine.isReady(&status)) {
    throw FuzzyRuleBaseError("fuzzy rule base " + impl->source + " is not ready: " + status);
  }
  std::size_t rule_count = 0;
  for (std::size_t b = 0; b < engine.numberOfRuleBlocks(); ++b) {
    const fl::RuleBlock* block = engine.getRuleBlock(b);
    for (std::size_t r = 0; r < block->numberOfRules(); ++r) {
      const fl::Rule* rule = block->getRule(r);
      if (!rule->isLoaded()) {
        throw FuzzyRuleBaseError("fuzzy rule base " + impl->source + ": rule '" + rule->getText() +
                                 "' did not load");
      }
    }
    rule_count += block->numberOfRules();
  }
  if (engine.numberOfInputVariables() == 0 || engine.numberOfOutputVariables() == 0 ||
      rule_count == 0) {
    throw FuzzyRuleBaseError(
        "fuzzy rule base " + impl->source + ": needs at least one input, " +
        "one output and one rule (has " + std::to_string(engine.numberOfInputVariables()) + ", " +
        std::to_string(engine.numberOfOutputVariables()) + ", " + std::to_string(rule_count) + ")");
  }
  for (std::size_t i = 0; i < engine.numberOfOutputVariables(); ++i) {
    fl::OutputVariable* out = engine.getOutputVariable(i);
    if (std::isnan(out->getDefaultValue())) {
      out->setDefaultValue(0.5 * (out->getMinimum() + out->getMaximum()));
    }
  }
  impl->bind();
  return FuzzyInferenceSystem(std::move(impl));
}

FuzzyInferenceSystem FuzzyInferenceSystem::from_file(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  FuzzyFormat format = FuzzyFormat::kFll;
  if (ext == ".fis") {
    format = FuzzyFormat::kFis;
  } else if (ext != ".fll") {
    throw FuzzyRuleBaseError("fuzzy rule base '" + path.string() +
                             "': expected a .fll (fuzzylite) or .fis (MATLAB) file");
  }
  std::string text;
  try {
    text = core::read_text_file(path, "fuzzy rule base");
  } catch (const std::invalid_argument& e) {
    throw FuzzyRuleBaseError(e.what());
  }
  return from_text(text, format, path.string());
}

FuzzyInferenceSystem::FuzzyInferenceSystem(const FuzzyInferenceSystem& other)
    : impl_(std::make_unique<Impl>()) {
  impl_->engine = std::make_unique<fl::Engine>(*other.impl_->engine);
  impl_->source = other.impl_->source;
  impl_->bind();
}

FuzzyInferenceSystem& FuzzyInferenceSystem::operator=(const FuzzyInferenceSystem& other) {
  if (this != &other) *this = FuzzyInferenceSystem(other);
  return *this;
}

FuzzyInferenceSystem::FuzzyInferenceSystem(FuzzyInferenceSystem&&) noexcept = default;
FuzzyInferenceSystem& FuzzyInferenceSystem::operator=(FuzzyInferenceSystem&&) noexcept = default;
FuzzyInferenceSystem::~FuzzyInferenceSystem() = default;

std::string FuzzyInferenceSystem::name() const { return impl_->engine->getName(); }

const std::string& FuzzyInferenceSystem::source() const { return impl_->source; }

namespace {

FuzzyVariable describe(const fl::Variable& v) {
  FuzzyVariable out;
  out.name = v.getName();
  out.minimum = v.getMinimum();
  out.maximum = v.getMaximum();
  for (std::size_t t = 0; t < v.numberOfTerms(); ++t) out.terms.push_back(v.getTerm(t)->getName());
  return out;
}

}  // namespace

std::vector<FuzzyVariable> FuzzyInferenceSystem::inputs() const {
  std::vector<FuzzyVariable> out;
  for (const fl::InputVariable* v : impl_->inputs) out.push_back(describe(*v));
  return out;
}

std::vector<FuzzyVariable> FuzzyInferenceSystem::outputs() const {
  std::vector<FuzzyVariable> out;
  for (const fl::OutputVariable* v : impl_->outputs) out.push_back(describe(*v));
  return out;
}

std::vector<FuzzyRule> FuzzyInferenceSystem::rules() const {
  std::vector<FuzzyRule> out;
  const fl::Engine& engine = *impl_->engine;
  for (std::size_t b = 0; b < engine.numberOfRuleBlocks(); ++b) {
    const fl::RuleBlock* block = engine.getRuleBlock(b);
    if (!block->isEnabled()) continue;
    for (std::size_t r = 0; r < block->numberOfRules(); ++r) {
      const fl::Rule* rule = block->getRule(r);
      FuzzyRule item;
      item.text = rule->getText();
      item.weight = rule->getWeight();
      item.rule_block = block->getName();
      if (!collect_conjuncts(rule->getAntecedent()->getExpression(), item.antecedent)) {
        item.antecedent.clear();
      }
      for (const fl::Proposition* p : rule->getConsequent()->conclusions()) {
        if (p->variable != nullptr && p->term != nullptr) {
          item.consequent.push_back({p->variable->getName(), p->term->getName()});
        }
      }
      out.push_back(std::move(item));
    }
  }
  return out;
}

namespace {

template <typename Variables>
std::size_t index_of(const Variables& variables, std::string_view name, const char* kind,
                     const std::string& source) {
  std::string names;
  for (std::size_t i = 0; i < variables.size(); ++i) {
    if (variables[i]->getName() == name) return i;
    names += (i == 0 ? "" : ", ") + variables[i]->getName();
  }
  throw FuzzyRuleBaseError("fuzzy rule base " + source + " has no " + kind + " variable '" +
                           std::string(name) + "' (it has: " + names + ")");
}

}  // namespace

std::size_t FuzzyInferenceSystem::input_index(std::string_view name) const {
  return index_of(impl_->inputs, name, "input", impl_->source);
}

std::size_t FuzzyInferenceSystem::output_index(std::string_view name) const {
  return index_of(impl_->outputs, name, "output", impl_->source);
}

std::string FuzzyInferenceSystem::defuzzifier(std::size_t index) const {
  if (index >= impl_->outputs.size()) {
    throw std::invalid_argument("fuzzy output index " + std::to_string(index) +
                                " >= " + std::to_string(impl_->outputs.size()));
  }
  const fl::Defuzzifier* d = impl_->outputs[index]->getDefuzzifier();
  return d == nullptr ? std::string("none") : fl::FllExporter().toString(d);
}

void FuzzyInferenceSystem::set_integral_resolution(int resolution) {
  if (resolution < 1) {
    throw std::invalid_argument("fuzzy defuzzifier resolution " + std::to_string(resolution) +
                                ": expected >= 1");
  }
  for (fl::OutputVariable* out : impl_->outputs) {
    if (auto* d = dynamic_cast<fl::IntegralDefuzzifier*>(out->getDefuzzifier())) {
      d->setResolution(resolution);
    }
  }
}

void FuzzyInferenceSystem::evaluate(std::span<const double> inputs, std::span<double> outputs) {
  if (inputs.size() != impl_->inputs.size() || outputs.size() != impl_->outputs.size()) {
    throw std::invalid_argument(
        "fuzzy evaluate: " + std::to_string(inputs.size()) + " inputs and " +
        std::to_string(outputs.size()) + " outputs given, the system has " +
        std::to_string(impl_->inputs.size()) + " and " + std::to_string(impl_->outputs.size()));
  }
  auto quote_inputs = [&]() {
    std::string s;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      s += (i == 0 ? "" : ", ") + impl_->inputs[i]->getName() + " = " +
           core::format_value(inputs[i]);
    }
    return s;
  };
  try {
    for (std::size_t i = 0; i < inputs.size(); ++i) impl_->inputs[i]->setValue(inputs[i]);
    impl_->engine->process();
    for (std::size_t i = 0; i < outputs.size(); ++i) outputs[i] = impl_->outputs[i]->getValue();
  } catch (const fl::Exception& e) {
    throw FuzzyEvaluationError("fuzzy rule base " + impl_->source + " at " + quote_inputs() + ": " +
                               e.getWhat());
  }
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    if (std::isnan(outputs[i])) {
      throw FuzzyEvaluationError("fuzzy rule base " + impl_->source + " at " + quote_inputs() +
                                 ": output '" + impl_->outputs[i]->getName() + "' is NaN");
    }
  }
}

std::string FuzzyInferenceSystem::to_text(FuzzyFormat format) const {
  try {
    if (format == FuzzyFormat::kFll) return fl::FllExporter().toString(impl_->engine.get());
    return fl::FisExporter().toString(impl_->engine.get());
  } catch (const fl::Exception& e) {
    throw FuzzyRuleBaseError("fuzzy rule base " + impl_->source +
                             ": cannot export: " + e.getWhat());
  }
}

}  // namespace hevctl::control
