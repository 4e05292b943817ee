#pragma once
/// @file
/// The host's guard around a loaded model: every result a plugin hands over is checked against
/// the plugin contract (pde/contract.h) before the framework uses it. A violation, or an
/// exception that is not a pdeode error, becomes a PluginError naming the plugin, the method and
/// what was expected, so a plugin bug reads as one and never ends in an abort inside a design.
/// The registry wraps every model it creates (PluginRegistry::CreateModel).

#include <string>

#include "pdeode/plugin/registry.h"

namespace pdeode {

class CheckedModel final : public PdeModel {
 public:
  /// Checks Info() once (a model is immutable).
  /// @throws PluginError when Info() breaks the contract.
  CheckedModel(PdeModelPtr inner, std::string plugin);

  ModelInfo Info() const override { return info_; }
  Eigen::MatrixXcd TransferFunction(Complex s) const override;
  std::vector<Complex> KnownEigenvalues(int count) const override;
  std::vector<UnstableMode> UnstableModes() const override;
  DiscreteSystem Discretize(int resolution) const override;

 private:
  /// Runs one plugin call; exceptions other than pdeode::Error become PluginErrors.
  template <typename Call>
  auto Guarded(const char* method, Call call) const -> decltype(call());
  /// @throws PluginError unless `violations` is empty.
  void Demand(const std::vector<std::string>& violations) const;

  PdeModelPtr inner_;
  std::string plugin_;
  ModelInfo info_;
};

}  // namespace pdeode
