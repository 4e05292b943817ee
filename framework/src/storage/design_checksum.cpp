#include "design_checksum.h"

#include <fmt/format.h>

#include <boost/crc.hpp>
#include <boost/endian/conversion.hpp>
#include <cstdint>
#include <cstring>

#include "pdeode/storage/text_lines.h"

namespace pdeode::storage_detail {

namespace {

using Crc64 = boost::crc_optimal<64, 0x42F0E1EBA9EA3693ULL, ~0ULL, ~0ULL, true, true>;

/// Feeds values with a kind letter and a length before each, so that no two different designs
/// feed the same bytes; numbers as little-endian 64-bit words, so that a design read on a machine
/// of the other byte order (HDF5 converts) has the same checksum.
class Digest final : public synthesis::RecordSink {
 public:
  void Word(std::uint64_t value) {
    const std::uint64_t little = boost::endian::native_to_little(value);
    crc_.process_bytes(&little, sizeof little);
  }
  void Head(char kind, std::size_t length) {
    crc_.process_byte(static_cast<unsigned char>(kind));
    Word(length);
  }
  void Reals(char kind, const double* values, std::size_t count) {
    Head(kind, count);
    for (std::size_t i = 0; i < count; ++i) {
      std::uint64_t bits = 0;
      std::memcpy(&bits, values + i, sizeof bits);
      Word(bits);
    }
  }
  void Text(const std::string& value) {
    Head('t', value.size());
    crc_.process_bytes(value.data(), value.size());
  }
  void Lines(const std::vector<std::string>& lines) { Text(JoinLines(SplitLines(JoinLines(lines)))); }
  void Number(double value) { Reals('r', &value, 1); }
  void Count(std::int64_t value) {
    Head('i', 1);
    Word(static_cast<std::uint64_t>(value));
  }
  void Dense(const Eigen::MatrixXd& value) {
    Count(value.rows());
    Count(value.cols());
    Reals('m', value.data(), static_cast<std::size_t>(value.size()));
  }
  void Sparse(const Eigen::SparseMatrix<double>& value) {
    Count(value.rows());
    Count(value.cols());
    for (Eigen::Index j = 0; j < value.outerSize(); ++j) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(value, j); it; ++it) {
        Count(it.row());
        Number(it.value());
      }
      Count(-1);  // the column's end
    }
  }
  void Complexes(const Eigen::VectorXcd& value) {
    Count(value.size());
    Reals('c', reinterpret_cast<const double*>(value.data()), 2 * static_cast<std::size_t>(value.size()));
  }

  // The method's record, entry by entry as it is stored and replayed.
  void Matrix(const std::string& name, const Eigen::MatrixXd& value) override {
    Text(name);
    Dense(value);
  }
  void Vector(const std::string& name, const Eigen::VectorXd& value) override {
    Text(name);
    Dense(value);
  }
  void Eigenvalues(const std::string& name, const Eigen::VectorXcd& value) override {
    Text(name);
    Complexes(value);
  }
  void Text(const std::string& name, const std::string& value) override {
    Text(name);
    Text(value);
  }
  void Real(const std::string& name, double value) override {
    Text(name);
    Number(value);
  }
  void Integer(const std::string& name, std::int64_t value) override {
    Text(name);
    Count(value);
  }

  std::string Hex() const { return fmt::format("crc64:{:016x}", static_cast<std::uint64_t>(crc_.checksum())); }

 private:
  Crc64 crc_;
};

}  // namespace

std::string DesignChecksum(const synthesis::DesignResult& design) {
  Digest digest;
  digest.Text(design.method);
  digest.Text(design.law);
  digest.Text(ToString(design.type));
  digest.Text(ToString(design.role));
  digest.Count(design.resolution);
  digest.Number(design.design_seconds);
  digest.Lines(design.warnings);
  // A design without a record reads back with an empty one.
  digest.Text(design.record ? design.record->Summary() : std::string());
  if (design.record) design.record->Store(digest);
  const auto& realization = design.realization;
  digest.Count(static_cast<std::int64_t>(realization.output));
  digest.Text(realization.law);
  digest.Sparse(realization.A.sparse);
  digest.Count(realization.A.rank());
  if (realization.A.rank() > 0) {
    digest.Sparse(realization.A.left);
    digest.Sparse(realization.A.right);
  }
  digest.Sparse(realization.C);
  for (const auto& block : realization.blocks) {
    digest.Text(block.name);
    digest.Count(block.offset);
    digest.Count(block.size);
  }
  digest.Count(static_cast<std::int64_t>(realization.inputs.size()));
  for (const auto& port : realization.inputs) {
    digest.Text(synthesis::ToString(port.signal));
    digest.Sparse(port.B);
    digest.Sparse(port.D);
  }
  const auto& promise = design.promise;
  digest.Count(static_cast<std::int64_t>(promise.targets.size()));
  for (const auto& target : promise.targets) {
    digest.Number(target.value.real());
    digest.Number(target.value.imag());
    digest.Text(target.what);
  }
  digest.Number(promise.pde_abscissa);
  digest.Text(promise.pde_what);
  digest.Count(static_cast<std::int64_t>(promise.agreements.size()));
  for (const auto& agreement : promise.agreements) {
    digest.Text(agreement.what);
    digest.Dense(agreement.exact);
    digest.Dense(agreement.discrete);
    digest.Text(agreement.hint);
  }
  for (const auto& [key, value] : design.made_for) {
    digest.Text(key);
    digest.Text(value);
  }
  return digest.Hex();
}

}  // namespace pdeode::storage_detail
