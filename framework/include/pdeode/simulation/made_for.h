#pragma once
/// @file
/// What a design of a scenario is made for (synthesis::DesignMadeFor): stored with every design,
/// compared when a stored design is reused (`pdeode run --design FILE.h5`).

#include "pdeode/plugin/registry.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/synthesis/design.h"

namespace pdeode::simulation {

/// The entries, in this order: pde.plugin, pde.plugin_version, pde.role, pde.resolution (the one
/// used), pde.parameters.<name> for every parameter of the plugin's schema (defaults included),
/// plant.E, plant.F, plant.G, plant.H, plant.J, every real as the shortest text that reads back
/// as the same double, design.method,
/// design.type, design.controller, design.observer (how the gain is chosen, with its poles,
/// weights or gain), design.input_filter, design.backstepping, and with a regulation section
/// regulation.frequencies, regulation.output.G, regulation.output.H.
/// What may differ between the design and the run reusing it: everything else — simulation,
/// perturb, storage, the initial state w0.
synthesis::DesignMadeFor DesignMadeForScenario(const Scenario& scenario, const PluginRegistry& registry,
                                               int resolution);

}  // namespace pdeode::simulation
