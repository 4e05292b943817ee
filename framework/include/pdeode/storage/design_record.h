#pragma once
/// @file
/// Writes a design into the `/design` group of a run file (layout: docs/hdf5-layout.md).

#include "pdeode/analysis/verification.h"
#include "pdeode/storage/h5_file.h"
#include "pdeode/synthesis/sylvester_design.h"

namespace pdeode {

/// /design: E1, eig_E1, margin, PiB (actuator) or CPi (sensor), K, L, achieved_eigs_K,
/// achieved_eigs_L, T, Pi_h, K_w, K_z / Pi2L, PiB_h; attributes method, type, role, ...
void WriteDesignGroup(H5File& file, const synthesis::SylvesterDesign& design);

/// /verification: eigenvalues (computed), targets, nearest, distance, met; attributes verdict,
/// spectral_abscissa, promised_abscissa, pde_abscissa, tolerance, spectrum_method, findings.
void WriteVerificationGroup(H5File& file, const analysis::Verification& verification);

/// A human-readable summary (what `pdeode design` prints).
std::string FormatDesignSummary(const synthesis::SylvesterDesign& design);

}  // namespace pdeode
