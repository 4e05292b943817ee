#pragma once
/// @file
/// A design read back from the `/design` group of a run file or a `pdeode design -o` file
/// (docs/hdf5-layout.md): the record, the realization the closed loop is built from, the promise
/// the verification checks and what it was made for. `pdeode run --design FILE.h5` and
/// `pdeode.run(..., design=FILE.h5)` reuse it instead of designing again; with the same
/// realization, bit for bit, the loop and its trajectory are the original run's.

#include <cstdint>
#include <filesystem>
#include <string>

#include "pdeode/synthesis/design.h"

namespace pdeode::stored_design {

inline constexpr const char* kRealization = "/design/realization";
inline constexpr const char* kPromise = "/design/promise";
inline constexpr const char* kMadeFor = "/design/made_for";

const char* ToString(synthesis::ControllerRealization::Output output);

/// Reads the design stored in `file`, made for `made_for` (the current scenario's). `max_states`
/// bounds the realization's size (checked before anything is allocated): the caller's cascade
/// size, times a margin.
/// @throws InputError when the file has no stored design (not a pdeode file, a file from before
///         designs were stored, an open-loop run, an incomplete file) or one made for another
///         plugin, PDE, plant or design section (FirstDifference, checked before the matrices
///         are read: a design of another resolution does not fit); IoError when its parts do not
///         read back as a design.
synthesis::DesignResult Read(const std::filesystem::path& file, const synthesis::DesignMadeFor& made_for,
                             std::int64_t max_states);

/// The first entry of `expected` (the current scenario's) that `stored` does not have with the
/// same text, as "key: the design was made for A; the scenario has B"; empty when they agree.
std::string FirstDifference(const synthesis::DesignMadeFor& stored, const synthesis::DesignMadeFor& expected);

}  // namespace pdeode::stored_design
