// h5::File (solver_io/src/hdf5_file.hpp): round trips of each type, and each check of read<T>
// on files made with the raw HDF5 API.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <aftmesh/core/error.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "hdf5_file.hpp"

namespace aftmesh {
namespace {

namespace fs = std::filesystem;

class Hdf5FileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aftmesh_hdf5_file_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // The message of the InputError that `f` throws ("" and a test failure if none).
  template <class F>
  static std::string input_error(F&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.message();
    }
    ADD_FAILURE() << "no InputError";
    return "";
  }

  fs::path dir_;
};

// A file made with plain HDF5 calls, as a solver would write it.
class RawFile {
 public:
  explicit RawFile(const std::string& path)
      : id_(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)) {}
  ~RawFile() { H5Fclose(id_); }
  RawFile(const RawFile&) = delete;
  RawFile& operator=(const RawFile&) = delete;
  // A dataset of `file_type` written from `memory_type` data, at the root.
  void dataset(const char* name, hid_t file_type, hid_t memory_type, const void* data,
               std::vector<hsize_t> dims) {
    const hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
    const hid_t d = H5Dcreate2(id_, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    H5Dclose(d);
    H5Sclose(space);
  }
  hid_t id() const { return id_; }

 private:
  hid_t id_;
};

TEST_F(Hdf5FileTest, RoundTripOfEachTypeAndAttributes) {
  const std::vector<double> x = {0.1,     -2.5e300, 3, std::numeric_limits<double>::denorm_min(),
                                 1.0 / 3, -0.0};
  const std::vector<std::int64_t> i64 = {
      0, -1, std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::min(),
      7, 8};
  const std::vector<std::int32_t> i32 = {1, 2, -3, std::numeric_limits<std::int32_t>::max()};
  {
    h5::File out = h5::File::create(path("a.h5"), path("a.h5"));
    out.write("/Mesh/coordinates", x.data(), {3, 2});
    out.write("/Mesh/cells", i64.data(), {2, 3});
    out.write("/Deep/er/markers", i32.data(), {4});
    out.create_group("/Fields/Vertex");
    out.write_int_attribute("/", "version", 1);
    out.write_string_attribute("/", "format", "aftmesh");
    out.write_string_attribute("/Mesh/coordinates", "kind", "vector");
    out.close();
  }
  const h5::File in = h5::File::open(path("a.h5"));
  const h5::Array<double> rx = in.read<double>("/Mesh/coordinates", 2);
  EXPECT_EQ(rx.dims, (std::vector<hsize_t>{3, 2}));
  EXPECT_EQ(rx.rows(), 3u);
  EXPECT_EQ(rx.cols(), 2u);
  ASSERT_EQ(rx.data.size(), x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    EXPECT_EQ(std::signbit(rx.data[i]), std::signbit(x[i])) << i;
  EXPECT_EQ(rx.data, x);  // bit-exact (no NaN here, so == is bitwise up to -0)
  EXPECT_EQ(in.read<std::int64_t>("/Mesh/cells", 2).data, i64);
  const h5::Array<std::int32_t> m = in.read<std::int32_t>("/Deep/er/markers", 1);
  EXPECT_EQ(m.data, i32);
  EXPECT_EQ(m.rows(), 4u);
  EXPECT_EQ(m.cols(), 1u);
  // Integers widen to doubles and to int64.
  EXPECT_EQ(in.read<double>("/Deep/er/markers", 1).data,
            (std::vector<double>{1, 2, -3, 2147483647}));
  EXPECT_EQ(in.read<std::int64_t>("/Deep/er/markers", 1).data.size(), 4u);
  // A (n) dataset read as (n, 1).
  const h5::Array<std::int32_t> m2 = in.read<std::int32_t>("/Deep/er/markers", 2, true);
  EXPECT_EQ(m2.dims, (std::vector<hsize_t>{4, 1}));

  EXPECT_TRUE(in.exists("/"));
  EXPECT_TRUE(in.exists("/Mesh"));
  EXPECT_TRUE(in.exists("/Mesh/cells"));
  EXPECT_TRUE(in.exists("/Fields/Vertex"));
  EXPECT_FALSE(in.exists("/Mesh/nothing"));
  EXPECT_FALSE(in.exists("/Nothing/at/all"));
  EXPECT_FALSE(in.exists("/Mesh/cells/below"));  // below a dataset
  EXPECT_TRUE(in.is_group("/Mesh"));
  EXPECT_FALSE(in.is_group("/Mesh/cells"));
  EXPECT_FALSE(in.is_group("/Nothing"));
  EXPECT_EQ(in.members("/Mesh"), (std::vector<std::string>{"cells", "coordinates"}));
  EXPECT_TRUE(in.members("/Fields/Vertex").empty());
  EXPECT_TRUE(in.members("/Nothing").empty());

  EXPECT_TRUE(in.has_attribute("/", "version"));
  EXPECT_FALSE(in.has_attribute("/", "nothing"));
  EXPECT_FALSE(in.has_attribute("/Nothing", "version"));
  EXPECT_EQ(in.read_int_attribute("/", "version"), 1);
  EXPECT_EQ(in.read_string_attribute("/", "format"), "aftmesh");
  EXPECT_EQ(in.read_string_attribute("/Mesh/coordinates", "kind"), "vector");
  EXPECT_EQ(input_error([&] { in.read_int_attribute("/", "format"); }),
            path("a.h5") + ":attribute format: expected one integer");
  EXPECT_EQ(input_error([&] { in.read_string_attribute("/", "version"); }),
            path("a.h5") + ":attribute version: expected a string");
  EXPECT_EQ(input_error([&] { in.read_int_attribute("/Mesh", "dimension"); }),
            path("a.h5") + ":/Mesh attribute dimension: missing attribute");
}

TEST_F(Hdf5FileTest, EmptyDatasets) {
  {
    h5::File out = h5::File::create(path("e.h5"), "e.h5");
    out.write<std::int64_t>("/facets", nullptr, {0, 2});
    out.write<double>("/values", nullptr, {0});
    out.close();
  }
  const h5::File in = h5::File::open(path("e.h5"));
  const h5::Array<std::int64_t> f = in.read<std::int64_t>("/facets", 2);
  EXPECT_EQ(f.dims, (std::vector<hsize_t>{0, 2}));
  EXPECT_TRUE(f.data.empty());
  EXPECT_TRUE(in.read<double>("/values", 1).data.empty());
}

TEST_F(Hdf5FileTest, LargeDatasetsAreChunkedAndCompressedSmallOnesNot) {
  const std::size_t n = 300000;  // 300000 x 2 doubles = 4.8 MB
  std::vector<double> x(2 * n);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::sin(double(i));
  const std::vector<double> small = {1, 2, 3};
  {
    h5::File out = h5::File::create(path("c.h5"), "c.h5");
    out.write("/big", x.data(), {n, 2});
    out.write("/small", small.data(), {3});
    out.close();
  }
  const hid_t f = H5Fopen(path("c.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t big = H5Dopen2(f, "/big", H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(big);
  EXPECT_EQ(H5Pget_layout(dcpl), H5D_CHUNKED);
  hsize_t chunk[2] = {0, 0};
  EXPECT_EQ(H5Pget_chunk(dcpl, 2, chunk), 2);
  EXPECT_EQ(chunk[1], 2u);
  EXPECT_GT(chunk[0], 1000u);
  EXPECT_LT(chunk[0], n);
  bool deflate = false;
  for (int i = 0; i < H5Pget_nfilters(dcpl); ++i) {
    unsigned flags = 0, values[4];
    std::size_t nvalues = 4;
    char name[64];
    unsigned config = 0;
    if (H5Pget_filter2(dcpl, unsigned(i), &flags, &nvalues, values, sizeof name, name, &config) ==
        H5Z_FILTER_DEFLATE)
      deflate = true;
  }
  EXPECT_TRUE(deflate);
  H5Pclose(dcpl);
  H5Dclose(big);
  const hid_t sm = H5Dopen2(f, "/small", H5P_DEFAULT);
  const hid_t sdcpl = H5Dget_create_plist(sm);
  EXPECT_NE(H5Pget_layout(sdcpl), H5D_CHUNKED);
  H5Pclose(sdcpl);
  H5Dclose(sm);
  H5Fclose(f);
  EXPECT_EQ(h5::File::open(path("c.h5")).read<double>("/big", 2).data, x);
}

TEST_F(Hdf5FileTest, RankErrors) {
  const std::vector<double> x = {1, 2, 3, 4, 5, 6};
  {
    RawFile f(path("r.h5"));
    f.dataset("x2", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, x.data(), {3, 2});
    f.dataset("x1", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, x.data(), {6});
    f.dataset("x3", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, x.data(), {1, 3, 2});
  }
  const h5::File in = h5::File::open(path("r.h5"));
  const std::string p = path("r.h5");
  EXPECT_EQ(input_error([&] { in.read<double>("/x2", 1); }),
            p + ":/x2: expected a rank-1 dataset, found rank 2");
  EXPECT_EQ(input_error([&] { in.read<double>("/x1", 2); }),
            p + ":/x1: expected a rank-2 dataset, found rank 1");
  EXPECT_EQ(input_error([&] { in.read<double>("/x3", 2, true); }),
            p + ":/x3: expected a rank-2 dataset, found rank 3");
  EXPECT_EQ(in.read<double>("/x1", 2, true).dims, (std::vector<hsize_t>{6, 1}));
}

TEST_F(Hdf5FileTest, MissingDatasetAndGroup) {
  {
    h5::File out = h5::File::create(path("m.h5"), "m.h5");
    out.create_group("/Mesh");
    out.close();
  }
  const h5::File in = h5::File::open(path("m.h5"));
  const std::string p = path("m.h5");
  EXPECT_EQ(input_error([&] { in.read<double>("/Mesh/coordinates", 2); }),
            p + ":/Mesh/coordinates: missing dataset");
  EXPECT_EQ(input_error([&] { in.read<double>("/Nothing/coordinates", 2); }),
            p + ":/Nothing/coordinates: missing dataset");
  EXPECT_EQ(input_error([&] { in.read<double>("/Mesh", 2); }), p + ":/Mesh: not a dataset");
}

TEST_F(Hdf5FileTest, NanAndInfAreRejected) {
  const std::vector<double> x = {0, 1, 2, std::nan(""), 4, 5};
  const std::vector<float> y = {0, 1, 2, 3, std::numeric_limits<float>::infinity(), 5};
  {
    RawFile f(path("n.h5"));
    f.dataset("x", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, x.data(), {3, 2});
    f.dataset("y", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, y.data(), {3, 2});
  }
  const h5::File in = h5::File::open(path("n.h5"));
  const std::string p = path("n.h5");
  EXPECT_EQ(input_error([&] { in.read<double>("/x", 2); }), p + ":/x: NaN at row 1, column 1");
  EXPECT_EQ(input_error([&] { in.read<double>("/y", 2); }), p + ":/y: Inf at row 2, column 0");
}

// Fixed-length string attributes that fill their bytes, as h5py writes np.bytes_ (null-padded)
// and Fortran writes CHARACTER*N (space-padded), and a null-terminated one with its
// terminator: each reads back whole. (Read into a null-terminated memory type, the first two
// lost their last character: "aftmes".)
TEST_F(Hdf5FileTest, FixedLengthStringAttributesOfEveryPaddingReadWhole) {
  {
    RawFile f(path("strings.h5"));
    const auto attribute = [&](const char* name, const char* text, std::size_t size,
                               H5T_str_t pad) {
      const hid_t type = H5Tcopy(H5T_C_S1);
      H5Tset_size(type, size);
      H5Tset_strpad(type, pad);
      const hid_t space = H5Screate(H5S_SCALAR);
      const hid_t a = H5Acreate2(f.id(), name, type, space, H5P_DEFAULT, H5P_DEFAULT);
      std::string bytes(text);
      bytes.resize(size, pad == H5T_STR_SPACEPAD ? ' ' : '\0');
      H5Awrite(a, type, bytes.data());
      H5Aclose(a);
      H5Sclose(space);
      H5Tclose(type);
    };
    attribute("nullpad", "aftmesh", 7, H5T_STR_NULLPAD);
    attribute("spacepad", "aftmesh", 7, H5T_STR_SPACEPAD);
    attribute("spacepad_longer", "scalar", 10, H5T_STR_SPACEPAD);
    attribute("nullterm", "aftmesh", 8, H5T_STR_NULLTERM);
  }
  const h5::File in = h5::File::open(path("strings.h5"));
  EXPECT_EQ(in.read_string_attribute("/", "nullpad"), "aftmesh");
  EXPECT_EQ(in.read_string_attribute("/", "spacepad"), "aftmesh");
  EXPECT_EQ(in.read_string_attribute("/", "spacepad_longer"), "scalar");
  EXPECT_EQ(in.read_string_attribute("/", "nullterm"), "aftmesh");
}

TEST_F(Hdf5FileTest, TypeChecks) {
  const std::vector<double> x = {0.5, 1};
  const std::vector<float> xf = {0.5f, 1};
  const std::vector<std::int64_t> big = {1, std::int64_t(1) << 40};
  const std::vector<std::uint8_t> bytes = {1, 2};
  {
    RawFile f(path("t.h5"));
    f.dataset("x", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, x.data(), {2});
    f.dataset("xf", H5T_IEEE_F32BE, H5T_NATIVE_FLOAT, xf.data(), {2});  // big-endian float32
    f.dataset("big", H5T_STD_I64BE, H5T_NATIVE_INT64, big.data(), {2});
    f.dataset("bytes", H5T_STD_U8LE, H5T_NATIVE_UINT8, bytes.data(), {2});
    const hid_t str = H5Tcopy(H5T_C_S1);
    H5Tset_size(str, 4);
    const char text[] = "abcdefgh";
    f.dataset("text", str, str, text, {2});
    H5Tclose(str);
  }
  const h5::File in = h5::File::open(path("t.h5"));
  const std::string p = path("t.h5");
  EXPECT_EQ(input_error([&] { in.read<std::int64_t>("/x", 1); }),
            p + ":/x: expected integers, found floating-point data");
  EXPECT_EQ(input_error([&] { in.read<double>("/text", 1); }),
            p + ":/text: expected numbers, found string data");
  EXPECT_EQ(input_error([&] { in.read<std::int32_t>("/text", 1); }),
            p + ":/text: expected integers, found string data");
  EXPECT_EQ(input_error([&] { in.read<std::int32_t>("/big", 1); }),
            p + ":/big: value 1099511627776 at row 1 out of range");
  EXPECT_EQ(in.read<std::int64_t>("/big", 1).data, big);
  EXPECT_EQ(in.read<double>("/xf", 1).data, x);
  EXPECT_EQ(in.read<std::int32_t>("/bytes", 1).data, (std::vector<std::int32_t>{1, 2}));
}

TEST_F(Hdf5FileTest, MissingNotHdf5AndTruncatedFiles) {
  const std::string missing = path("missing.h5");
  EXPECT_EQ(input_error([&] { h5::File::open(missing); }), missing + ": no such file");
  const std::string text = path("text.h5");
  std::ofstream(text) << "MeshVersionFormatted 2\nDimension 2\n";
  EXPECT_EQ(input_error([&] { h5::File::open(text); }), text + ": not an HDF5 file (or truncated)");
  const std::string empty = path("empty.h5");
  std::ofstream(empty).close();
  EXPECT_EQ(input_error([&] { h5::File::open(empty); }),
            empty + ": not an HDF5 file (or truncated)");
  const std::string dir = path("folder.h5");
  fs::create_directories(dir);
  EXPECT_NE(input_error([&] { h5::File::open(dir); }), "");

  // A file cut in half: the superblock is intact, the data is not.
  const std::string whole = path("whole.h5");
  std::vector<double> x(100000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = double(i);
  {
    h5::File out = h5::File::create(whole, whole);
    out.write("/Mesh/coordinates", x.data(), {50000, 2});
    out.close();
  }
  const std::string cut = path("cut.h5");
  fs::copy_file(whole, cut);
  fs::resize_file(cut, fs::file_size(whole) / 2);
  const std::string message = input_error([&] {
    const h5::File in = h5::File::open(cut);
    in.read<double>("/Mesh/coordinates", 2);
  });
  EXPECT_EQ(message.rfind(cut + ":", 0), 0u) << message;
  EXPECT_NE(message.find("truncated"), std::string::npos) << message;
}

// The bytes of a file.
std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A dataset read with HDF5's own filter pipeline (H5Dread), not h5::File's threads.
template <class T>
std::vector<T> hdf5_read(const std::string& file, const char* name, hid_t memory_type,
                         std::size_t count) {
  std::vector<T> v(count);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  EXPECT_GE(H5Dread(d, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0) << name;
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

// Compressed chunks are shuffled and deflated on several threads and stored with
// H5Dwrite_chunk: HDF5's own pipeline must read them back, the file must not depend on the
// thread count, and partial last chunks and several batches of chunks must round-trip.
TEST_F(Hdf5FileTest, ChunksFilteredOnThreadsAreOrdinaryShuffleDeflateChunks) {
  const std::size_t n = 10007;  // a prime: the last chunk is partial
  std::vector<std::int64_t> cells(3 * n);
  std::vector<std::int32_t> markers(n);
  std::vector<double> x(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) cells[3 * i + k] = std::int64_t((i * 7919 + 13 * k) % n);
    markers[i] = int(i % 5) - 2;
    x[2 * i] = std::sin(double(i));
    x[2 * i + 1] = std::cos(double(i));
  }
  std::string first_bytes;
  for (unsigned threads : {1u, 2u, 3u, 8u}) {
    h5::WriteOptions o;
    o.compress_above_bytes = 0;
    o.chunk_bytes = 4096;  // dozens of chunks: more than one batch of 4 per thread
    o.threads = threads;
    const std::string file = path("t" + std::to_string(threads) + ".h5");
    {
      h5::File out = h5::File::create(file, file);
      out.set_write_options(o);
      out.write("/cells", cells.data(), {n, 3});
      out.write("/markers", markers.data(), {n});
      out.write("/x", x.data(), {n, 2});
      out.close();
    }
    SCOPED_TRACE(threads);
    EXPECT_EQ(hdf5_read<std::int64_t>(file, "/cells", H5T_NATIVE_INT64, cells.size()), cells);
    EXPECT_EQ(hdf5_read<std::int32_t>(file, "/markers", H5T_NATIVE_INT32, n), markers);
    EXPECT_EQ(hdf5_read<double>(file, "/x", H5T_NATIVE_DOUBLE, x.size()), x);
    for (unsigned read_threads : {1u, 3u}) {
      h5::set_filter_threads(read_threads);
      const h5::File in = h5::File::open(file);
      EXPECT_EQ(in.read<std::int64_t>("/cells", 2).data, cells);
      EXPECT_EQ(in.read<std::int32_t>("/markers", 1).data, markers);
      EXPECT_EQ(in.read<double>("/x", 2).data, x);
    }
    h5::set_filter_threads(0);
    if (first_bytes.empty())
      first_bytes = file_bytes(file);
    else
      EXPECT_TRUE(file_bytes(file) == first_bytes) << "the file depends on the thread count";
  }
}

// What other writers make: HDF5's own shuffle + deflate, deflate alone, and a pipeline the
// threaded reader leaves to HDF5 (Fletcher32 checksums first), each read back exactly.
TEST_F(Hdf5FileTest, ReadsChunksFilteredByHdf5Itself) {
  const std::size_t n = 5003;
  std::vector<std::int64_t> v(2 * n);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::int64_t(i * i % 100003) - 5000;
  for (int pipeline = 0; pipeline < 3; ++pipeline) {
    const std::string file = path("p" + std::to_string(pipeline) + ".h5");
    {
      RawFile raw(file);
      const hsize_t dims[2] = {n, 2}, chunk[2] = {700, 2};
      const hid_t space = H5Screate_simple(2, dims, nullptr);
      const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
      H5Pset_chunk(dcpl, 2, chunk);
      if (pipeline == 2) H5Pset_fletcher32(dcpl);
      if (pipeline != 1) H5Pset_shuffle(dcpl);
      H5Pset_deflate(dcpl, 6);
      const hid_t d =
          H5Dcreate2(raw.id(), "/v", H5T_STD_I64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
      H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      H5Dclose(d);
      H5Pclose(dcpl);
      H5Sclose(space);
    }
    SCOPED_TRACE(pipeline);
    EXPECT_EQ(h5::File::open(file).read<std::int64_t>("/v", 2).data, v);
    EXPECT_EQ(h5::File::open(file).read<double>("/v", 2).data,
              std::vector<double>(v.begin(), v.end()));
  }
}

// A compressed chunk overwritten with garbage: an InputError naming the dataset.
TEST_F(Hdf5FileTest, DamagedCompressedChunkIsAnInputError) {
  const std::size_t n = 200000;
  std::vector<std::int64_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = std::int64_t(i / 3);
  const std::string file = path("damaged.h5");
  {
    h5::File out = h5::File::create(file, file);
    out.write("/Mesh/cells", v.data(), {n});
    out.close();
  }
  haddr_t address = 0;
  hsize_t size = 0;
  {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, "/Mesh/cells", H5P_DEFAULT);
    const hid_t space = H5Dget_space(d);
    hsize_t chunks = 0;
    EXPECT_GE(H5Dget_num_chunks(d, space, &chunks), 0);
    EXPECT_GE(chunks, 2u);
    hsize_t offset[1];
    unsigned mask = 0;
    EXPECT_GE(H5Dget_chunk_info(d, space, 1, offset, &mask, &address, &size), 0);
    H5Sclose(space);
    H5Dclose(d);
    H5Fclose(f);
  }
  ASSERT_GT(size, 16u);
  {
    std::fstream io(file, std::ios::binary | std::ios::in | std::ios::out);
    io.seekp(std::streamoff(address));
    const std::string garbage(size, '\x5a');
    io.write(garbage.data(), std::streamsize(garbage.size()));
  }
  const std::string message = input_error([&] {
    const h5::File in = h5::File::open(file);
    in.read<std::int64_t>("/Mesh/cells", 1);
  });
  EXPECT_EQ(message.rfind(file + ":/Mesh/cells: cannot read the data", 0), 0u) << message;
}

TEST_F(Hdf5FileTest, CreateInAMissingFolderIsAWorkError) {
  EXPECT_THROW(h5::File::create(path("no/such/folder/x.h5"), "x.h5"), WorkError);
}

}  // namespace
}  // namespace aftmesh
