#pragma once
/// @file
/// The plugin contract: what every result of a `PdeModel` must satisfy before the framework
/// uses it. One checker, three callers:
///  - the host, which wraps every model it creates (plugin/checked_model.h), so a violation is a
///    PluginError naming the plugin, the method and what was expected, never an abort deep in a
///    design;
///  - `pdeode plugin-check`, which reports every violation (pde/conformance.h);
///  - the GoogleTest kit (pdeode/testing/conformance_suite.h), through plugin-check's report.
///
/// Each function returns the violations it found, one sentence each, empty when the contract
/// holds. The sentences name the method ("Discretize(100): B_h is 99 x 1, expected 100 x 1 ...")
/// but not the plugin: callers prefix it.

#include <string>
#include <vector>

#include "pdeode/pde/operator.h"

namespace pdeode {

/// Info(): roles, names, resolution, order, the abscissa of the stable part stated and finite.
std::vector<std::string> InfoViolations(const ModelInfo& info);

/// Discretize(resolution) against Info(): A_h n × n, B_h n × m, C_h q × n, D_h q × m with
/// m = input_names.size(), q = output_names.size(); finite entries; gram n × n, symmetric, with
/// a positive diagonal; each profile map (number of nodes) × n.
std::vector<std::string> DiscreteViolations(const ModelInfo& info, const DiscreteSystem& system,
                                            int resolution);

/// The value of TransferFunction(s) (`method` names the call in messages): q × m and finite.
std::vector<std::string> TransferViolations(const ModelInfo& info, const Eigen::MatrixXcd& value,
                                            Complex s, const char* method);

/// UnstableModes(): finite eigenvalues with Re ≥ 0, couplings of q and m finite entries.
std::vector<std::string> UnstableModeViolations(const ModelInfo& info,
                                                const std::vector<UnstableMode>& modes);

/// KnownEigenvalues(count): at most `count`, finite, in order of decreasing real part.
std::vector<std::string> KnownEigenvalueViolations(const std::vector<Complex>& eigenvalues,
                                                   int count);

/// Schema(): every parameter has a doc; each default has the parameter's type, is finite, lies
/// in its range or among its choices, and, written as text, passes the validation a user's value
/// passes; the empty parameter set validates. `plugin` names the plugin in validation messages.
std::vector<std::string> SchemaViolations(const ParameterSchema& schema, const std::string& plugin);

/// "2 x 3".
std::string ShapeText(Eigen::Index rows, Eigen::Index cols);

}  // namespace pdeode
