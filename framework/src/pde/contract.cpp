#include "pdeode/pde/contract.h"

#include <fmt/format.h>

#include "pdeode/core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <variant>

namespace pdeode {

namespace {

/// The first non-finite stored entry of `matrix` as "(i, j) = value", or empty.
std::string FirstNonFinite(const SparseMatrix& matrix) {
  for (Eigen::Index k = 0; k < matrix.outerSize(); ++k) {
    for (SparseMatrix::InnerIterator it(matrix, k); it; ++it) {
      if (!std::isfinite(it.value())) return fmt::format("({}, {}) = {}", it.row(), it.col(), it.value());
    }
  }
  return {};
}

void ExpectShape(const char* name, const SparseMatrix& matrix, Eigen::Index rows, Eigen::Index cols,
                 const std::string& why, const std::string& method,
                 std::vector<std::string>* violations) {
  if (matrix.rows() == rows && matrix.cols() == cols) return;
  violations->push_back(fmt::format("{}: {} is {}, expected {} ({})", method, name,
                                    ShapeText(matrix.rows(), matrix.cols()), ShapeText(rows, cols), why));
}

}  // namespace

std::string ShapeText(Eigen::Index rows, Eigen::Index cols) { return fmt::format("{} x {}", rows, cols); }

std::vector<std::string> SchemaViolations(const ParameterSchema& schema, const std::string& plugin) {
  std::vector<std::string> violations;
  for (const auto& spec : schema.specs()) {
    const auto fail = [&](std::string text) {
      violations.push_back(fmt::format("Schema(): parameter '{}': {}", spec.name, std::move(text)));
    };
    if (spec.doc.empty()) fail("has no doc");
    std::optional<double> number;
    if (const auto* real = std::get_if<double>(&spec.default_value)) {
      number = *real;
      if (spec.type != ParameterType::kReal) fail(fmt::format("the default is a real, the type {}", ToString(spec.type)));
    } else if (const auto* integer = std::get_if<long long>(&spec.default_value)) {
      number = static_cast<double>(*integer);
      if (spec.type != ParameterType::kInteger) fail(fmt::format("the default is an integer, the type {}", ToString(spec.type)));
    }
    if (number) {
      const bool inside = std::isfinite(*number) &&
                          (!spec.minimum || (spec.minimum_exclusive ? *number > *spec.minimum : *number >= *spec.minimum)) &&
                          (!spec.maximum || *number <= *spec.maximum);
      if (!inside) fail(fmt::format("the default {} is outside {}", *number, spec.AllowedText()));
    }
    if (spec.type == ParameterType::kChoice &&
        std::find(spec.choices.begin(), spec.choices.end(), spec.DefaultText()) == spec.choices.end()) {
      fail(fmt::format("the default '{}' is not one of {}", spec.DefaultText(), spec.AllowedText()));
    }
    try {
      const std::map<std::string, RawParameter> raw{{spec.name, RawParameter{spec.DefaultText(), "schema default"}}};
      const ParameterSet set = ValidateParameters(schema, raw, plugin, "schema");
      if (ToString(set.values().at(spec.name)) != spec.DefaultText()) {
        fail(fmt::format("the default {} does not survive validation as text", spec.DefaultText()));
      }
    } catch (const Error& error) {
      fail(fmt::format("the default {} (allowed {}) does not validate: {}", spec.DefaultText(), spec.AllowedText(),
                       error.what()));
    }
  }
  try {
    ValidateParameters(schema, {}, plugin, "schema");
  } catch (const Error& error) {
    violations.push_back(fmt::format("Schema(): the empty parameter set does not validate: {}", error.what()));
  }
  return violations;
}

std::vector<std::string> InfoViolations(const ModelInfo& info) {
  std::vector<std::string> violations;
  const auto fail = [&violations](std::string text) { violations.push_back("Info(): " + std::move(text)); };
  if (info.roles.empty()) fail("roles is empty (a model supports the actuator role, the sensor role or both)");
  if (info.input_names.empty()) fail("input_names is empty (one name per input, m >= 1)");
  if (info.output_names.empty()) fail("output_names is empty (one name per output, q >= 1)");
  // A default beyond pde.resolution's bound would be refused as a scenario value, and 2 N
  // (plugin-check's finest default) would overflow int.
  if (info.default_resolution < 2 || info.default_resolution > kMaxResolution) {
    fail(fmt::format("default_resolution is {}, expected 2 to {}", info.default_resolution, kMaxResolution));
  }
  if (!(info.declared_order > 0.0) || !std::isfinite(info.declared_order)) {
    fail(fmt::format("declared_order is {}, expected a finite positive order", info.declared_order));
  }
  if (std::isnan(info.stable_part_abscissa)) {
    fail("stable_part_abscissa is not set; state the rightmost real part of sigma(A) once the "
         "unstable modes are removed (negative when the rest is exponentially stable)");
  } else if (info.stable_part_abscissa == std::numeric_limits<double>::infinity()) {
    fail("stable_part_abscissa is +inf, expected a number (or -inf for an empty spectrum)");
  }
  if (info.description.empty()) fail("description is empty (one line: the PDE and its boundary conditions)");
  return violations;
}

namespace {

/// nodes (number of nodes) × d with d = 1 or 2; for d = 2 a structured grid whose tensor product
/// (x fastest) is the node list, with strictly increasing axes.
std::vector<std::string> GridViolations(const DiscreteSystem& system) {
  std::vector<std::string> violations;
  if (system.node_count() == 0) return violations;
  const Eigen::Index d = system.nodes.cols();
  if (d != 1 && d != 2) {
    violations.push_back(fmt::format("nodes has {} columns, expected 1 (an interval) or 2 (a plate)", d));
    return violations;
  }
  if (d == 1) {
    if (!system.grid.empty()) violations.push_back("grid is given for 1-D nodes (leave it empty)");
    return violations;
  }
  if (system.grid.size() != 2) {
    violations.push_back(fmt::format("grid has {} axes; 2-D nodes need the 2 axes of their structured grid",
                                     system.grid.size()));
    return violations;
  }
  const Eigen::Index nx = system.grid[0].size(), ny = system.grid[1].size();
  if (nx * ny != system.node_count()) {
    violations.push_back(fmt::format("grid is {} x {} = {} nodes, but nodes has {} rows", nx, ny, nx * ny,
                                     system.node_count()));
    return violations;
  }
  for (const auto& axis : system.grid) {
    if (axis.size() < 2 || !axis.allFinite() || !((axis.tail(axis.size() - 1) - axis.head(axis.size() - 1)).array() > 0.0).all()) {
      violations.push_back("grid: an axis has fewer than 2 values, or values that are not finite and strictly increasing");
      return violations;
    }
  }
  for (Eigen::Index j = 0; j < ny; ++j) {
    for (Eigen::Index i = 0; i < nx; ++i) {
      const Eigen::Index node = i + nx * j;
      if (system.nodes(node, 0) != system.grid[0](i) || system.nodes(node, 1) != system.grid[1](j)) {
        violations.push_back(fmt::format("nodes row {} is ({}, {}); the grid (x varying fastest) puts ({}, {}) there",
                                         node, system.nodes(node, 0), system.nodes(node, 1), system.grid[0](i),
                                         system.grid[1](j)));
        return violations;
      }
    }
  }
  return violations;
}

}  // namespace

std::vector<std::string> DiscreteViolations(const ModelInfo& info, const DiscreteSystem& system,
                                            int resolution) {
  std::vector<std::string> violations;
  const std::string method = fmt::format("Discretize({})", resolution);
  const Eigen::Index m = static_cast<Eigen::Index>(info.input_names.size());
  const Eigen::Index q = static_cast<Eigen::Index>(info.output_names.size());
  const Eigen::Index n = system.A.rows();
  if (n == 0) {
    violations.push_back(method + ": A_h is empty");
    return violations;
  }
  const std::string states = fmt::format("{} states", n);
  ExpectShape("A_h", system.A, n, n, "square", method, &violations);
  ExpectShape("B_h", system.B, n, m, fmt::format("{}, {} input{} named by Info()", states, m, m == 1 ? "" : "s"), method, &violations);
  ExpectShape("C_h", system.C, q, n, fmt::format("{} output{} named by Info(), {}", q, q == 1 ? "" : "s", states), method, &violations);
  ExpectShape("D_h", system.D, q, m, "q x m", method, &violations);
  ExpectShape("gram", system.gram, n, n, states, method, &violations);
  if (!violations.empty()) return violations;  // the checks below index by these shapes

  const std::pair<const char*, const SparseMatrix*> parts[] = {
      {"A_h", &system.A}, {"B_h", &system.B}, {"C_h", &system.C}, {"D_h", &system.D}, {"gram", &system.gram}};
  for (const auto& [name, matrix] : parts) {
    const std::string where = FirstNonFinite(*matrix);
    if (!where.empty()) violations.push_back(fmt::format("{}: {} has a non-finite entry {}", method, name, where));
  }
  // ‖z‖² = zᵀ W z: W must be symmetric with a positive diagonal (positive definite in fact; the
  // diagonal is what can be checked in O(nnz)).
  const SparseMatrix asymmetry = system.gram - SparseMatrix(system.gram.transpose());
  double scale = 0.0, skew = 0.0;
  for (Eigen::Index k = 0; k < system.gram.outerSize(); ++k) {
    for (SparseMatrix::InnerIterator it(system.gram, k); it; ++it) scale = std::max(scale, std::abs(it.value()));
  }
  for (Eigen::Index k = 0; k < asymmetry.outerSize(); ++k) {
    for (SparseMatrix::InnerIterator it(asymmetry, k); it; ++it) skew = std::max(skew, std::abs(it.value()));
  }
  if (skew > 1e-12 * scale) {
    violations.push_back(fmt::format(
        "{}: gram is not symmetric (max |W - W^T| = {:.3e}, max |W| = {:.3e}); it defines the norm "
        "||z||^2 = z^T W z", method, skew, scale));
  }
  const Eigen::VectorXd diagonal = Eigen::VectorXd(system.gram.diagonal());
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(diagonal(i) > 0.0)) {
      violations.push_back(fmt::format("{}: gram({}, {}) = {} is not positive", method, i, i, diagonal(i)));
      break;
    }
  }
  std::vector<std::string> names;
  for (const auto& profile : system.profiles) {
    if (profile.name.empty()) violations.push_back(method + ": a profile map has no name");
    // The run file stores profiles beside their axes /trajectory/z/t and /trajectory/z/x, as
    // HDF5 dataset names (no '/').
    if (profile.name == "t" || profile.name == "x" || profile.name.find('/') != std::string::npos ||
        profile.name == "." || profile.name == "..") {
      violations.push_back(fmt::format("{}: profile name '{}' is reserved or not a dataset name (not t, x, "
                                       "'.', '..' or containing '/')",
                                       method, profile.name));
    }
    if (profile.map.rows() != system.node_count() || profile.map.cols() != n) {
      violations.push_back(fmt::format("{}: profile '{}' maps with a {} matrix, expected {} ({} nodes, {})",
                                       method, profile.name, ShapeText(profile.map.rows(), profile.map.cols()),
                                       ShapeText(system.node_count(), n), system.node_count(), states));
    }
    const Eigen::Index inputs = system.B.cols();
    if (profile.input_map.size() > 0 &&
        (profile.input_map.rows() != system.node_count() || profile.input_map.cols() != inputs)) {
      violations.push_back(fmt::format("{}: profile '{}' has a {} input map, expected {} ({} nodes, {} inputs) or none",
                                       method, profile.name,
                                       ShapeText(profile.input_map.rows(), profile.input_map.cols()),
                                       ShapeText(system.node_count(), inputs), system.node_count(), inputs));
    }
    names.push_back(profile.name);
  }
  std::sort(names.begin(), names.end());
  if (std::adjacent_find(names.begin(), names.end()) != names.end()) {
    violations.push_back(method + ": two profile maps have the same name");
  }
  if (system.profiles.empty() && system.node_count() > 0) {
    violations.push_back(method + ": nodes are given but no profile map");
  }
  if (!system.nodes.allFinite()) violations.push_back(method + ": a node coordinate is not finite");
  for (const auto& violation : GridViolations(system)) violations.push_back(method + ": " + violation);
  return violations;
}

std::vector<std::string> TransferViolations(const ModelInfo& info, const Eigen::MatrixXcd& value,
                                            Complex s, const char* method) {
  std::vector<std::string> violations;
  const Eigen::Index m = static_cast<Eigen::Index>(info.input_names.size());
  const Eigen::Index q = static_cast<Eigen::Index>(info.output_names.size());
  if (value.rows() == q && value.cols() == m && value.allFinite()) return violations;  // the usual case, cheap
  const std::string call = fmt::format("{}({:g}{:+g}i)", method, s.real(), s.imag());
  if (value.rows() != q || value.cols() != m) {
    violations.push_back(fmt::format("{}: the value is {}, expected q x m = {}", call,
                                     ShapeText(value.rows(), value.cols()), ShapeText(q, m)));
    return violations;
  }
  for (Eigen::Index i = 0; i < value.size(); ++i) {
    if (!std::isfinite(value(i).real()) || !std::isfinite(value(i).imag())) {
      violations.push_back(fmt::format("{}: entry ({}, {}) is {}{:+}i, expected a finite number (s is in the "
                                       "resolvent set)", call, i % q, i / q, value(i).real(), value(i).imag()));
      break;
    }
  }
  return violations;
}

std::vector<std::string> UnstableModeViolations(const ModelInfo& info,
                                                const std::vector<UnstableMode>& modes) {
  std::vector<std::string> violations;
  const Eigen::Index m = static_cast<Eigen::Index>(info.input_names.size());
  const Eigen::Index q = static_cast<Eigen::Index>(info.output_names.size());
  for (const auto& mode : modes) {
    const std::string call = mode.pair()
                                 ? fmt::format("UnstableModes(): the mode at {:g} +- {:g}i", mode.eigenvalue, mode.frequency)
                                 : fmt::format("UnstableModes(): the mode at {:g}", mode.eigenvalue);
    if (!std::isfinite(mode.eigenvalue) || mode.eigenvalue < 0.0) {
      violations.push_back(call + " is not a finite eigenvalue with Re >= 0");
    }
    if (!std::isfinite(mode.frequency) || mode.frequency < 0.0) {
      violations.push_back(call + ": frequency (Im of the eigenvalue) must be finite and >= 0 (a pair is given by "
                                  "its member with Im > 0)");
    }
    const auto values = [](const auto& v) {
      std::string text;
      for (Eigen::Index i = 0; i < v.size(); ++i) text += fmt::format("{}{:g}", i ? ", " : "", v(i));
      return "[" + text + "]";
    };
    if (mode.output_coupling.size() != q || !mode.output_coupling.allFinite()) {
      violations.push_back(fmt::format("{} has the output coupling C phi = {}, expected {} finite entries", call,
                                       values(mode.output_coupling), q));
    }
    if (mode.input_coupling.size() != m || !mode.input_coupling.allFinite()) {
      violations.push_back(fmt::format("{} has the input coupling <B, psi> = {}, expected {} finite entries", call,
                                       values(mode.input_coupling), m));
    }
    // Imaginary parts: empty (zero) or of the same size as the real parts.
    if ((mode.output_coupling_imag.size() != 0 && mode.output_coupling_imag.size() != q) ||
        !mode.output_coupling_imag.allFinite()) {
      violations.push_back(fmt::format("{} has Im C phi = {}, expected none or {} finite entries", call,
                                       values(mode.output_coupling_imag), q));
    }
    if ((mode.input_coupling_imag.size() != 0 && mode.input_coupling_imag.size() != m) ||
        !mode.input_coupling_imag.allFinite()) {
      violations.push_back(fmt::format("{} has Im <B, psi> = {}, expected none or {} finite entries", call,
                                       values(mode.input_coupling_imag), m));
    }
    if (!mode.pair() && ((mode.output_coupling_imag.size() > 0 && !mode.output_coupling_imag.isZero(0.0)) ||
                         (mode.input_coupling_imag.size() > 0 && !mode.input_coupling_imag.isZero(0.0)))) {
      violations.push_back(call + " is real (frequency 0) but has nonzero imaginary couplings; a real mode has real "
                                  "C phi and <B, psi>, a complex pair needs frequency > 0");
    }
  }
  return violations;
}

std::vector<std::string> KnownEigenvalueViolations(const std::vector<Complex>& eigenvalues, int count) {
  std::vector<std::string> violations;
  const std::string call = fmt::format("KnownEigenvalues({})", count);
  if (static_cast<int>(eigenvalues.size()) > std::max(count, 0)) {
    violations.push_back(fmt::format("{} returned {} eigenvalues, expected at most {}", call, eigenvalues.size(), count));
  }
  for (std::size_t i = 0; i < eigenvalues.size(); ++i) {
    if (!std::isfinite(eigenvalues[i].real()) || !std::isfinite(eigenvalues[i].imag())) {
      violations.push_back(fmt::format("{}: eigenvalue {} is not finite", call, i));
      break;
    }
    if (i == 0) continue;
    const double tolerance = 1e-9 * std::max(1.0, std::abs(eigenvalues[i]));
    if (eigenvalues[i].real() > eigenvalues[i - 1].real() + tolerance) {
      violations.push_back(fmt::format("{}: not in order of decreasing real part at index {} ({:g} after {:g})",
                                       call, i, eigenvalues[i].real(), eigenvalues[i - 1].real()));
      break;
    }
  }
  return violations;
}

}  // namespace pdeode
