#pragma once
/// @file
/// What a design hands on, and the registered design methods (`design.method`).
///
/// A design method is one function from a CascadeProblem (synthesis/problem.h) and the PDE as
/// the method needs it (DesignPde built with the method's PdeRequirements) to a DesignResult:
///  - its own record (DesignRecord: what `pdeode design` prints and the run file's /design
///    group stores), of a type only the method knows;
///  - one ControllerRealization (synthesis/realization.h), from which the closed loop is
///    assembled whatever the method;
///  - the DesignPromise that the verification (analysis/verification.h) checks on that loop.
/// The methods shipped: the Sylvester designs of the paper (sylvester_design.h) and the
/// backstepping laws (backstepping_method.h). A new method is one source file in this folder and
/// one entry in DesignMethods() (design_methods.cpp); nothing else changes.
///
/// Same plant, same PDE, same gain section for every method: this is what makes
/// `pdeode compare` a side-by-side comparison.

#include <Eigen/Dense>

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "pdeode/synthesis/cascade.h"
#include "pdeode/synthesis/problem.h"
#include "pdeode/synthesis/realization.h"

namespace spdlog {
class logger;
}

namespace pdeode::synthesis {

/// What a design promises the loop it drives (checked by analysis/verification.h): the finitely
/// many eigenvalues it places or keeps, and where the PDE part of the spectrum lies.
struct DesignPromise {
  struct Target {
    Complex value;
    std::string what;  ///< e.g. "sigma(E1 + (PiB1 + J1) K) (requested poles)"
  };
  std::vector<Target> targets;
  /// The PDE part's spectral abscissa where the design fixes it (backstepping: its target
  /// system); NaN: that of the discretised PDE's stable part (Sylvester: σ(A_s) is kept).
  double pde_abscissa{std::numeric_limits<double>::quiet_NaN()};
  std::string pde_what;
  /// Quantities the design computed twice, exactly and on the grid; when the loop misses its
  /// targets, one that disagrees is named as the likely cause (with `hint`).
  struct Agreement {
    std::string what;  ///< e.g. "PiB1"
    Eigen::MatrixXd exact, discrete;
    std::string hint;
  };
  std::vector<Agreement> agreements;

  void Add(const Eigen::VectorXcd& values, const std::string& what);
};

/// Where a record puts what it stores (the run file's /design group: storage/design_record.h).
/// Matrices and vectors become datasets, the rest attributes of the group.
class RecordSink {
 public:
  virtual ~RecordSink() = default;
  virtual void Matrix(const std::string& name, const Eigen::MatrixXd& value) = 0;
  virtual void Vector(const std::string& name, const Eigen::VectorXd& value) = 0;
  virtual void Eigenvalues(const std::string& name, const Eigen::VectorXcd& value) = 0;
  virtual void Text(const std::string& name, const std::string& value) = 0;
  virtual void Real(const std::string& name, double value) = 0;
  virtual void Integer(const std::string& name, std::int64_t value) = 0;
};

/// The datasets every method's gains are stored under: K, L, L_w, achieved_eigs_K,
/// achieved_eigs_L (docs/hdf5-layout.md, /design).
void StoreGains(RecordSink& sink, const Eigen::MatrixXd& k, const Eigen::MatrixXd& l, const Eigen::MatrixXd& l_w,
                const Eigen::VectorXcd& achieved_k, const Eigen::VectorXcd& achieved_l);

/// A method's own record of one design.
class DesignRecord {
 public:
  virtual ~DesignRecord() = default;
  /// The lines `pdeode design` prints below the common header (each indented by two spaces).
  virtual std::string Summary() const = 0;
  /// The method's matrices and attributes (docs/hdf5-layout.md, /design).
  virtual void Store(RecordSink& sink) const = 0;
};

/// What a design was made for, as (key path, canonical text) pairs in a fixed order: the plugin
/// and its version, the PDE's validated parameters, role and resolution, the plant's matrices and
/// the design section (simulation/stored_design.h). Stored with the design; a stored design is
/// reused only for a scenario with the same entries.
using DesignMadeFor = std::vector<std::pair<std::string, std::string>>;

/// One design.
struct DesignResult {
  std::string method;  ///< the registered name, e.g. "sylvester"
  std::string law;     ///< what the realization realizes, e.g. "Theorem 3.7 output feedback"
  Role role{Role::kActuator};
  DesignType type{DesignType::kState};
  int resolution{0};   ///< the discretisation the design was made on
  double design_seconds{0.0};
  std::vector<std::string> warnings;
  std::shared_ptr<const DesignRecord> record;
  ControllerRealization realization;
  DesignPromise promise;
  DesignMadeFor made_for;  ///< set by the pipeline (simulation/run.h); empty: not recorded
};

using DesignFunction = DesignResult (*)(const CascadeProblem& problem, const DesignPde& pde,
                                        const std::shared_ptr<spdlog::logger>& logger);

/// A registered design method.
struct DesignMethodEntry {
  std::string name;     ///< what `design.method` and `compare.designs` say
  std::string summary;  ///< one line: what it designs
  PdeRequirements needs;
  DesignFunction design{nullptr};
};

/// Every registered method, in the order `compare` lists them by default.
const std::vector<DesignMethodEntry>& DesignMethods();

/// @throws InputError at `method.at` naming the registered methods when there is none by that name.
const DesignMethodEntry& FindDesignMethod(const MethodName& method);

/// The design of `problem.design.method` on `pde`, which must have been built with that method's
/// `needs`; its time is measured.
/// @throws DesignError for an unsolvable design or a configuration the method does not cover
///         (named); InputError for gain sections of the wrong size.
DesignResult Design(const CascadeProblem& problem, const DesignPde& pde,
                    const std::shared_ptr<spdlog::logger>& logger);

/// What `pdeode design` prints: the method, type and role, the record's lines, the warnings and
/// the design time.
std::string FormatDesignSummary(const DesignResult& design);

}  // namespace pdeode::synthesis
