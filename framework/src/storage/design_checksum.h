#pragma once
// A checksum of everything a stored design is read back into (docs/hdf5-layout.md, /design
// attribute `payload_checksum`): computed from the design when it is written and again from what
// is read back, so that `--design` refuses a file whose numbers were damaged in a way HDF5 does
// not notice (a flipped bit in a gain or a matrix). It detects damage, not forgery: anyone who
// can edit the file can recompute it.
#include <string>

#include "pdeode/synthesis/design.h"

namespace pdeode::storage_detail {

/// "crc64:" and 16 hexadecimal digits (CRC-64/XZ) over the design's fields in a fixed order, each
/// with its kind and length; lists of texts are taken as they are stored (storage/text_lines.h).
std::string DesignChecksum(const synthesis::DesignResult& design);

}  // namespace pdeode::storage_detail
