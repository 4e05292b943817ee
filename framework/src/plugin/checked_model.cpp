#include "pdeode/plugin/checked_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <exception>

#include "pdeode/core/error.h"
#include "pdeode/plugin/call_limit.h"
#include "pdeode/pde/contract.h"

namespace pdeode {

template <typename Call>
auto CheckedModel::Guarded(const char* method, Call call) const -> decltype(call()) {
  const PluginCallTimer timer(plugin_, method);
  try {
    return call();
  } catch (const Error&) {
    throw;  // the plugin's own user-facing message (e.g. an unsupported resolution)
  } catch (const std::exception& error) {
    throw PluginError(fmt::format("plugin '{}': {} threw: {}", plugin_, method, error.what()));
  } catch (...) {
    throw PluginError(fmt::format("plugin '{}': {} threw a non-standard exception", plugin_, method));
  }
}

void CheckedModel::Demand(const std::vector<std::string>& violations) const {
  if (violations.empty()) return;
  // The first three: a plugin that gets one thing wrong often gets it wrong a thousand times.
  std::string text;
  for (std::size_t i = 0; i < std::min<std::size_t>(violations.size(), 3); ++i) {
    text += (text.empty() ? "" : "; ") + violations[i];
  }
  if (violations.size() > 3) text += fmt::format("; and {} more", violations.size() - 3);
  throw PluginError(fmt::format("plugin '{}' broke its contract: {} (a defect of the plugin; "
                                "`pdeode plugin-check {}` shows every check)",
                                plugin_, text, plugin_));
}

CheckedModel::CheckedModel(PdeModelPtr inner, std::string plugin)
    : inner_(std::move(inner)), plugin_(std::move(plugin)) {
  info_ = Guarded("Info()", [this] { return inner_->Info(); });
  Demand(InfoViolations(info_));
}

Eigen::MatrixXcd CheckedModel::TransferFunction(Complex s) const {
  Eigen::MatrixXcd value = Guarded("TransferFunction", [&] { return inner_->TransferFunction(s); });
  Demand(TransferViolations(info_, value, s, "TransferFunction"));
  return value;
}

std::vector<Complex> CheckedModel::KnownEigenvalues(int count) const {
  auto eigenvalues = Guarded("KnownEigenvalues", [&] { return inner_->KnownEigenvalues(count); });
  Demand(KnownEigenvalueViolations(eigenvalues, count));
  return eigenvalues;
}

std::vector<UnstableMode> CheckedModel::UnstableModes() const {
  auto modes = Guarded("UnstableModes()", [&] { return inner_->UnstableModes(); });
  Demand(UnstableModeViolations(info_, modes));
  return modes;
}

DiscreteSystem CheckedModel::Discretize(int resolution) const {
  DiscreteSystem system = Guarded("Discretize",
                                  [&] { return inner_->Discretize(resolution); });
  Demand(DiscreteViolations(info_, system, resolution));
  return system;
}

}  // namespace pdeode
