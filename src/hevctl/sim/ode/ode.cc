// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/ode/ode.h"

#include <algorithm>
#include <variant>

namespace hevctl::sim {

std::string_view to_string(IntegratorMethod method) {
  return core::name_of(kIntegratorMethodNames, method);
}

IntegratorMethod integrator_method_from_string(std::string_view name) {
  return core::parse_name(kIntegratorMethodNames, name, "integrator");
}

std::string_view to_string(RestartPolicy policy) {
  return core::name_of(kRestartPolicyNames, policy);
}

namespace {

// An error-controlled explicit pair at the given tolerances, the other options their defaults.
IntegratorOptions erk_integrator(IntegratorMethod method, double rtol, double atol) {
  IntegratorOptions o;
  o.method = method;
  o.erk.rtol = rtol;
  o.erk.atol = atol;
  return o;
}

}  // namespace

IntegratorOptions sampled_loop_integrator() {
  return erk_integrator(IntegratorMethod::kBs32, 1e-3, 1e-9);
}

IntegratorOptions continuous_loop_integrator() {
  return erk_integrator(IntegratorMethod::kDopri5, 1e-7, 1e-9);
}

namespace {
using AnyIntegrator = std::variant<CvodeIntegrator, Rk4Integrator, ErkIntegrator>;
AnyIntegrator make_integrator(int n, double t0, std::span<const double> x0,
                              const IntegratorOptions& o) {
  switch (o.method) {
    case IntegratorMethod::kRk4:
      return AnyIntegrator(std::in_place_type<Rk4Integrator>, n, t0, x0, o.rk4);
    case IntegratorMethod::kDopri5:
    case IntegratorMethod::kBs32: {
      ErkOptions erk = o.erk;
      erk.pair = o.method == IntegratorMethod::kBs32 ? ErkPair::kBs32 : ErkPair::kDopri5;
      return AnyIntegrator(std::in_place_type<ErkIntegrator>, n, t0, x0, erk);
    }
    case IntegratorMethod::kCvodeBdf:
      break;
  }
  return AnyIntegrator(std::in_place_type<CvodeIntegrator>, n, t0, x0, o.cvode);
}
}  // namespace

Integrator::Integrator(int n, double t0, std::span<const double> x0,
                       const IntegratorOptions& options)
    : impl_(make_integrator(n, t0, x0, options)) {}

OdeResult Integrator::advance_to(RhsFunction rhs, double t_out, StepObserver observer) {
  return std::visit([&](auto& i) { return i.advance_to(rhs, t_out, observer); }, impl_);
}
OdeResult Integrator::advance_to(RhsFunction rhs, JacobianFunction jacobian, double t_out,
                                 StepObserver observer) {
  return std::visit([&](auto& i) { return i.advance_to(rhs, jacobian, t_out, observer); }, impl_);
}
void Integrator::restart() {
  std::visit([](auto& i) { i.restart(); }, impl_);
}
void Integrator::reinit(double t, std::span<const double> x) {
  std::visit([&](auto& i) { i.reinit(t, x); }, impl_);
}
void Integrator::dense(double t, std::span<double> out, int k) const {
  std::visit([&](const auto& i) { i.dense(t, out, k); }, impl_);
}
DenseInterval Integrator::dense_interval() const {
  return std::visit([](const auto& i) { return i.dense_interval(); }, impl_);
}
double Integrator::time() const {
  return std::visit([](const auto& i) { return i.time(); }, impl_);
}
std::span<const double> Integrator::state() const {
  return std::visit([](const auto& i) { return i.state(); }, impl_);
}
int Integrator::size() const {
  return std::visit([](const auto& i) { return i.size(); }, impl_);
}
OdeCounters Integrator::counters() const {
  return std::visit([](const auto& i) { return i.counters(); }, impl_);
}
IntegratorMethod Integrator::method() const {
  switch (impl_.index()) {
    case 1:
      return IntegratorMethod::kRk4;
    case 2:
      return std::get<ErkIntegrator>(impl_).pair() == ErkPair::kBs32 ? IntegratorMethod::kBs32
                                                                     : IntegratorMethod::kDopri5;
    default:
      return IntegratorMethod::kCvodeBdf;
  }
}

// ---- InputHold ----------------------------------------------------------------------------

InputHold::InputHold(int m) {
  if (m < 0) {
    throw std::invalid_argument("InputHold: the number of inputs must be >= 0, got " +
                                std::to_string(m));
  }
  u_.assign(static_cast<std::size_t>(m), 0.0);
}

bool InputHold::update(std::span<const double> u) {
  if (u.size() != u_.size()) {
    throw std::invalid_argument("InputHold::update: the input has " + std::to_string(u.size()) +
                                " entries, expected " + std::to_string(u_.size()));
  }
  const bool changed = !held_ || !std::equal(u.begin(), u.end(), u_.begin());
  std::copy(u.begin(), u.end(), u_.begin());
  held_ = true;
  return changed;
}

}  // namespace hevctl::sim
