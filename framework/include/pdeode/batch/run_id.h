#pragma once
/// @file
/// Stable run ids: the same swept values give the same id on every machine and in every build
/// (which is what lets a rerun find the files of an earlier one). Hence no std::hash, whose
/// values are implementation-defined, but 64-bit FNV-1a over a canonical `key=value` list.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace pdeode::batch {

/// 64-bit FNV-1a (Fowler, Noll, Vo) of the bytes of `text`.
std::uint64_t Fnv1a64(const std::string& text);

/// The id of a run with these (key path, canonical value) assignments:
/// `<readable prefix>__<12 hex digits>`. The prefix is `last_key=value` per assignment, in key
/// path order, joined by `_`, with characters other than [A-Za-z0-9._+-] in values replaced by
/// `,`, cut at 48 characters; the hash covers the full `key.path=value` lines in key path order,
/// so the id does not depend on the order of the keys in the sweep section.
std::string StableRunId(std::vector<std::pair<std::string, std::string>> assignments);

}  // namespace pdeode::batch
