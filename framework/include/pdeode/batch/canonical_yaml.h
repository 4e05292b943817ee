#pragma once
/// @file
/// One-line canonical text of a YAML value, as written: flow style (`[a, b]`, `{k: v}`), map keys
/// sorted, scalars kept as written (quoted only where flow YAML needs it). Two values give the
/// same text exactly when they are the same tree of the same scalars, whatever their layout and
/// comments. Used for sweep values (the text of an override and of a run id) and for telling
/// whether a run file was made from the current scenario.

#include <string>

#include "pdeode/scenario/yaml_document.h"

namespace pdeode::batch {

/// The canonical text of `node`; a top-level map key named `skip_key` is left out (so a document
/// can be compared without its `sweep` section).
std::string CanonicalYaml(const ScenarioNode& node, const std::string& skip_key = "");

/// `text` as a flow-YAML scalar: unchanged when it reads back as the same scalar, else quoted.
std::string FlowScalar(const std::string& text);

}  // namespace pdeode::batch
