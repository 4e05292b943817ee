// H5File::RowAppender (framework/src/storage/h5_file.cpp): chunks compressed on a worker thread
// and written with H5Dwrite_chunk must read back through HDF5's own filter pipeline exactly.

#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>

#include "pdeode/storage/h5_file.h"
#include "tests/common/scratch_dir.h"

namespace pdeode {
namespace {

/// Row i of width w: values that exercise the shuffle (signs, exponents, NaN-free).
Eigen::RowVectorXd Row(int i, int width) {
  Eigen::RowVectorXd row(width);
  for (int j = 0; j < width; ++j) row(j) = std::sin(0.37 * i + 0.011 * j) * std::pow(10.0, (i + j) % 7 - 3);
  return row;
}

hsize_t ChunkRows(const std::filesystem::path& file, const char* dataset) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset, H5P_DEFAULT);
  const hid_t properties = H5Dget_create_plist(d);
  hsize_t chunk[2] = {0, 0};
  H5Pget_chunk(properties, 2, chunk);
  H5Pclose(properties);
  H5Dclose(d);
  H5Fclose(f);
  return chunk[0];
}

void ExpectRoundTrip(bool compress, int width, int rows) {
  const testing::ScratchDir scratch;
  const auto path = scratch / "rows.h5";
  {
    H5File file(path, H5File::Mode::kCreateNew);
    file.SetRowCompression(compress);
    H5File::RowAppender appender(file, "/trajectory/x", width);
    for (int i = 0; i < rows; ++i) {
      appender.Append(Row(i, width));
      // A periodic flush mid-chunk writes only full chunks; the rest follows at the end.
      if (i % 17 == 0) file.FlushCompleted();
    }
    EXPECT_EQ(appender.rows(), rows);
    file.Flush();
  }
  const H5File file(path, H5File::Mode::kReadOnly);
  const Eigen::MatrixXd data = file.ReadMatrix("/trajectory/x");
  ASSERT_EQ(data.rows(), rows);
  ASSERT_EQ(data.cols(), width);
  for (int i = 0; i < rows; ++i) {
    ASSERT_EQ(data.row(i), Row(i, width)) << "row " << i << (compress ? " (shuffle + deflate)" : " (raw)");
  }
  // About 1 MiB a chunk: 64 rows up to 2048 values, fewer beyond.
  EXPECT_EQ(ChunkRows(path, "/trajectory/x"), static_cast<hsize_t>(std::clamp((1 << 17) / width, 1, 64)));
}

TEST(RowAppender, CompressedChunksReadBackExactly) {
  ExpectRoundTrip(true, 3, 200);      // 64-row chunks, a partial last one (200 = 3·64 + 8)
  ExpectRoundTrip(true, 5000, 61);    // 26-row chunks
  ExpectRoundTrip(true, 200000, 5);   // one row a chunk
}

TEST(RowAppender, RawChunksReadBackExactly) {
  ExpectRoundTrip(false, 3, 200);
  ExpectRoundTrip(false, 5000, 61);
}

TEST(RowAppender, AnEmptyStreamIsAnEmptyDataset) {
  const testing::ScratchDir scratch;
  const auto path = scratch / "empty.h5";
  {
    H5File file(path, H5File::Mode::kCreateNew);
    H5File::RowAppender appender(file, "/x", 4);
    file.Flush();
  }
  const H5File file(path, H5File::Mode::kReadOnly);
  EXPECT_EQ(file.ReadMatrix("/x").rows(), 0);
}

}  // namespace
}  // namespace pdeode
