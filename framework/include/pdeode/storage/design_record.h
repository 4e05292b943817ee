#pragma once
/// @file
/// Writes a design into the `/design` group of a run file and its verification into
/// `/verification` (layout: docs/hdf5-layout.md).

#include "pdeode/analysis/verification.h"
#include "pdeode/storage/h5_file.h"
#include "pdeode/synthesis/design.h"

namespace pdeode {

/// /design: attributes method, law, type, role, resolution, design_seconds, warnings; then what
/// the method's record stores (synthesis::DesignRecord::Store: E, T, E1, K, L, ...).
void WriteDesignGroup(H5File& file, const synthesis::DesignResult& design);

/// /verification: eigenvalues (computed), targets, nearest, distance, met; attributes verdict,
/// spectral_abscissa, promised_abscissa, pde_abscissa, tolerance, spectrum_method, findings.
void WriteVerificationGroup(H5File& file, const analysis::Verification& verification);

}  // namespace pdeode
