#include "pdeode/synthesis/design.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>

#include "pdeode/core/error.h"

namespace pdeode::synthesis {

void DesignPromise::Add(const Eigen::VectorXcd& values, const std::string& what) {
  for (Eigen::Index i = 0; i < values.size(); ++i) targets.push_back({values(i), what});
}

void StoreGains(RecordSink& sink, const Eigen::MatrixXd& k, const Eigen::MatrixXd& l, const Eigen::MatrixXd& l_w,
                const Eigen::VectorXcd& achieved_k, const Eigen::VectorXcd& achieved_l) {
  sink.Matrix("K", k);
  sink.Matrix("L", l);
  sink.Matrix("L_w", l_w);
  sink.Eigenvalues("achieved_eigs_K", achieved_k);
  sink.Eigenvalues("achieved_eigs_L", achieved_l);
}

const DesignMethodEntry& FindDesignMethod(const MethodName& method) {
  std::string names;
  for (const auto& entry : DesignMethods()) {
    if (entry.name == method.name) return entry;
    names += (names.empty() ? "" : ", ") + entry.name;
  }
  method.at.Fail(fmt::format("unknown design method '{}'; expected one of: {}", method.name, names));
}

DesignResult Design(const CascadeProblem& problem, const DesignPde& pde,
                    const std::shared_ptr<spdlog::logger>& logger) {
  const auto start = std::chrono::steady_clock::now();
  const DesignMethodEntry& method = FindDesignMethod(problem.design.method);
  if (pde.filtered() && problem.plant.has_J) {
    throw DesignError("plant.J with a non-admissible (filtered) PDE input is not supported: the "
                      "Remark 3.8 filter state, not the law's output, is the PDE's input");
  }
  DesignResult result = method.design(problem, pde, logger);
  for (const auto& note : pde.notes()) {
    logger->warn("{}", note);
    result.warnings.push_back(note);
  }
  result.method = method.name;
  result.role = problem.role;
  result.type = problem.design.type;
  result.resolution = pde.resolution();
  result.design_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::string FormatDesignSummary(const DesignResult& design) {
  std::string text = fmt::format("design: {}, {} ({} cascade)\n", design.method, ToString(design.type),
                                 ToString(design.role));
  text += fmt::format("  law                {}\n", design.law);
  if (design.record) text += design.record->Summary();
  for (const auto& warning : design.warnings) text += "  warning: " + warning + "\n";
  text += fmt::format("  design time {:.3f} s\n", design.design_seconds);
  return text;
}

}  // namespace pdeode::synthesis
