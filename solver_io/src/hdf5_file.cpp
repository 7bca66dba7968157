#include "hdf5_file.hpp"

#include <aftmesh/core/error.hpp>

#include <libdeflate.h>
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <thread>
#include <type_traits>

namespace aftmesh::h5 {
namespace {

// HDF5 prints its error stack to stderr by default; our errors say what went wrong instead.
void silence_hdf5() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

// The innermost HDF5 error message of the current stack ("" if none), for WorkErrors.
std::string hdf5_reason() {
  std::string reason;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* out) -> herr_t {
        if (n == 0 && e->desc) *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &reason);
  H5Eclear2(H5E_DEFAULT);
  return reason;
}

template <class T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
  if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
}

const char* class_name(H5T_class_t c) {
  switch (c) {
    case H5T_INTEGER:
      return "integer";
    case H5T_FLOAT:
      return "floating-point";
    case H5T_STRING:
      return "string";
    case H5T_COMPOUND:
      return "compound";
    default:
      return "non-numeric";
  }
}

Handle link_creation_list() {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  return lcpl;
}

// Runs f(i) for every i in [0, n) on up to `threads` threads, the caller's among them. f must
// not throw (it records failures instead).
template <class F>
void parallel_for(std::size_t n, unsigned threads, const F& f) {
  const std::size_t t = std::min<std::size_t>(threads, n);
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) f(i);
  };
  std::vector<std::jthread> pool;
  for (std::size_t k = 1; k < t; ++k) pool.emplace_back(work);
  work();
}

// HDF5's shuffle filter (H5Zshuffle.c): byte j of element i goes to j * n + i, so that the
// bytes of equal significance lie together (the high bytes of indices, all zero, compress to
// nothing). `unshuffle` undoes it.
void shuffle(const unsigned char* in, unsigned char* out, std::size_t n, std::size_t size) {
  for (std::size_t j = 0; j < size; ++j)
    for (std::size_t i = 0; i < n; ++i) out[j * n + i] = in[i * size + j];
}
void unshuffle(const unsigned char* in, unsigned char* out, std::size_t n, std::size_t size) {
  for (std::size_t j = 0; j < size; ++j)
    for (std::size_t i = 0; i < n; ++i) out[i * size + j] = in[j * n + i];
}

// HDF5's deflate filter stores each chunk as a zlib stream (RFC 1950), what zlib's compress2
// makes and uncompress reads. libdeflate writes and reads the same format about twice as fast
// as zlib at the same level (bench/README.md), so every reader still sees an ordinary deflate
// dataset.
struct CompressorFree {
  void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};
struct DecompressorFree {
  void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};
using Compressor = std::unique_ptr<libdeflate_compressor, CompressorFree>;
using Decompressor = std::unique_ptr<libdeflate_decompressor, DecompressorFree>;

// A chunked dataset whose filters are shuffle (optional) then deflate, in that order, and
// nothing else: what File::write makes, and what h5py's compression="gzip", shuffle=True makes.
// Such chunks can be inflated here, on several threads; any other pipeline goes through HDF5.
bool shuffle_deflate_pipeline(hid_t dcpl, bool& shuffled) {
  const int n = H5Pget_nfilters(dcpl);
  if (n < 1 || n > 2) return false;
  unsigned flags = 0;
  std::size_t nvalues = 0;
  char name[64];
  unsigned config = 0;
  const auto filter = [&](int k) {
    nvalues = 0;
    return H5Pget_filter2(dcpl, unsigned(k), &flags, &nvalues, nullptr, sizeof name, name, &config);
  };
  shuffled = n == 2;
  if (shuffled && filter(0) != H5Z_FILTER_SHUFFLE) return false;
  return filter(n - 1) == H5Z_FILTER_DEFLATE;
}

}  // namespace

namespace {
std::atomic<unsigned> default_filter_threads{0};
}

unsigned filter_threads(unsigned requested) {
  if (requested > 0) return requested;
  if (const unsigned t = default_filter_threads.load()) return t;
  return std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
}

void set_filter_threads(unsigned threads) { default_filter_threads = threads; }

namespace {

// Writes every chunk of a chunked shuffle + deflate dataset: the chunks are filtered here, on
// several threads (HDF5 1.10 filters on the calling thread only, and deflate is most of a
// compressed write's time: bench/hdf5_bench), then stored in order with H5Dwrite_chunk. A
// reader sees an ordinary shuffle + deflate dataset. Edge chunks are padded with zeros (the
// fill value), as HDF5 pads them. False (HDF5's error stack set) if a write fails.
bool write_filtered_chunks(hid_t dataset, const unsigned char* data, std::size_t elem_size,
                           const std::vector<hsize_t>& dims, hsize_t chunk_rows,
                           const WriteOptions& o) {
  std::size_t row_elems = 1;
  for (std::size_t k = 1; k < dims.size(); ++k) row_elems *= dims[k];
  const std::size_t rows = dims[0];
  const std::size_t chunk_elems = std::size_t(chunk_rows) * row_elems;
  const std::size_t chunk_bytes = chunk_elems * elem_size;
  const std::size_t chunks = (rows + chunk_rows - 1) / chunk_rows;
  const unsigned threads = filter_threads(o.threads);
  // Chunks in batches, filtered concurrently and then written in order: memory stays at a few
  // chunks per thread whatever the dataset's size.
  const std::size_t batch = std::size_t(threads) * 4;
  struct Slot {
    std::vector<unsigned char> padded, shuffled, packed;
    std::size_t packed_size = 0;
    Compressor compressor;
    bool ok = true;
  };
  std::vector<Slot> slots(std::min(batch, chunks));
  std::vector<hsize_t> offset(dims.size(), 0);
  for (std::size_t first = 0; first < chunks; first += batch) {
    const std::size_t count = std::min(batch, chunks - first);
    parallel_for(count, threads, [&](std::size_t k) {
      Slot& s = slots[k];
      const std::size_t c = first + k;
      const std::size_t begin_row = c * chunk_rows;
      const std::size_t used = std::min<std::size_t>(chunk_rows, rows - begin_row) * row_elems;
      const unsigned char* in = data + begin_row * row_elems * elem_size;
      if (used < chunk_elems) {
        s.padded.assign(chunk_bytes, 0);
        std::memcpy(s.padded.data(), in, used * elem_size);
        in = s.padded.data();
      }
      if (o.shuffle && elem_size > 1) {
        s.shuffled.resize(chunk_bytes);
        shuffle(in, s.shuffled.data(), chunk_elems, elem_size);
        in = s.shuffled.data();
      }
      // libdeflate's levels 1-9 are zlib's (and 10-12 are its own slower ones).
      if (!s.compressor)
        s.compressor.reset(libdeflate_alloc_compressor(std::clamp(o.deflate_level, 1, 9)));
      s.packed.resize(libdeflate_zlib_compress_bound(s.compressor.get(), chunk_bytes));
      s.packed_size = s.compressor ? libdeflate_zlib_compress(s.compressor.get(), in, chunk_bytes,
                                                              s.packed.data(), s.packed.size())
                                   : 0;
      s.ok = s.packed_size > 0;
    });
    for (std::size_t k = 0; k < count; ++k) {
      if (!slots[k].ok) return false;
      offset[0] = hsize_t(first + k) * chunk_rows;
      if (H5Dwrite_chunk(dataset, H5P_DEFAULT, 0, offset.data(), slots[k].packed_size,
                         slots[k].packed.data()) < 0)
        return false;
    }
  }
  return true;
}

// Reads a chunked shuffle + deflate dataset of whole-row chunks whose stored type is the
// memory type: the stored chunks are read in order with H5Dread_chunk and inflated on several
// threads. False when the layout is another one (the caller goes through H5Dread); an
// InputError for a damaged chunk.
bool read_filtered_chunks(hid_t dataset, unsigned char* out, std::size_t elem_size,
                          const std::vector<hsize_t>& dims, const std::string& file,
                          const std::string& name) {
  Handle dcpl(H5Dget_create_plist(dataset), H5Pclose);
  if (H5Pget_layout(dcpl.get()) != H5D_CHUNKED || dims.empty()) return false;
  bool shuffled = false;
  if (!shuffle_deflate_pipeline(dcpl.get(), shuffled)) return false;
  std::vector<hsize_t> chunk(dims.size());
  if (H5Pget_chunk(dcpl.get(), int(chunk.size()), chunk.data()) != int(dims.size())) return false;
  std::size_t row_elems = 1;
  for (std::size_t k = 1; k < dims.size(); ++k) {
    if (chunk[k] != dims[k]) return false;
    row_elems *= dims[k];
  }
  const std::size_t rows = dims[0], chunk_rows = chunk[0];
  if (chunk_rows == 0 || row_elems == 0) return false;
  const std::size_t chunk_bytes = chunk_rows * row_elems * elem_size;
  const std::size_t chunks = (rows + chunk_rows - 1) / chunk_rows;
  const unsigned threads = filter_threads();
  const std::size_t batch = std::size_t(threads) * 4;
  struct Slot {
    std::vector<unsigned char> packed, inflated;
    std::uint32_t mask = 0;
    Decompressor decompressor;
    bool ok = true;
  };
  std::vector<Slot> slots(std::min(batch, chunks));
  std::vector<hsize_t> offset(dims.size(), 0);
  for (std::size_t first = 0; first < chunks; first += batch) {
    const std::size_t count = std::min(batch, chunks - first);
    for (std::size_t k = 0; k < count; ++k) {
      offset[0] = hsize_t(first + k) * chunk_rows;
      hsize_t stored = 0;
      if (H5Dget_chunk_storage_size(dataset, offset.data(), &stored) < 0 ||
          stored > std::max<hsize_t>(2 * chunk_bytes, 1 << 16)) {
        H5Eclear2(H5E_DEFAULT);
        return false;  // unallocated or implausible: let HDF5 decide (fill values, errors)
      }
      slots[k].packed.resize(stored);
      if (stored == 0 || H5Dread_chunk(dataset, H5P_DEFAULT, offset.data(), &slots[k].mask,
                                       slots[k].packed.data()) < 0) {
        H5Eclear2(H5E_DEFAULT);
        return false;
      }
    }
    parallel_for(count, threads, [&](std::size_t k) {
      Slot& s = slots[k];
      const std::size_t c = first + k;
      const std::size_t begin_row = c * chunk_rows;
      const std::size_t used = std::min(chunk_rows, rows - begin_row) * row_elems * elem_size;
      // Filter mask bit i set: filter i was skipped for this chunk (deflate is optional).
      const bool skipped_shuffle = !shuffled || (s.mask & 1u);
      const bool skipped_deflate = s.mask & (shuffled ? 2u : 1u);
      const unsigned char* in = s.packed.data();
      if (!skipped_deflate) {
        s.inflated.resize(chunk_bytes);
        if (!s.decompressor) s.decompressor.reset(libdeflate_alloc_decompressor());
        std::size_t size = 0;
        s.ok = s.decompressor &&
               libdeflate_zlib_decompress(s.decompressor.get(), s.packed.data(), s.packed.size(),
                                          s.inflated.data(), chunk_bytes,
                                          &size) == LIBDEFLATE_SUCCESS &&
               size == chunk_bytes;
        in = s.inflated.data();
      } else {
        s.ok = s.packed.size() == chunk_bytes;
      }
      if (!s.ok) return;
      unsigned char* dst = out + begin_row * row_elems * elem_size;
      if (skipped_shuffle || elem_size == 1) {
        std::memcpy(dst, in, used);
      } else if (used == chunk_bytes) {
        unshuffle(in, dst, chunk_rows * row_elems, elem_size);
      } else {
        std::vector<unsigned char> full(chunk_bytes);
        unshuffle(in, full.data(), chunk_rows * row_elems, elem_size);
        std::memcpy(dst, full.data(), used);
      }
    });
    for (std::size_t k = 0; k < count; ++k)
      if (!slots[k].ok)
        throw InputError(file, name,
                         "cannot read the data: chunk " + std::to_string(first + k) +
                             " does not inflate (truncated or damaged file?)");
  }
  return true;
}

}  // namespace

File File::open(const std::string& path) {
  silence_hdf5();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path, "", "no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path, "", "not an HDF5 file (or truncated)");
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) throw InputError(path, "", "cannot open the HDF5 file (truncated or damaged?)");
  return File(std::move(f), path);
}

File File::create(const std::string& path, const std::string& shown) {
  silence_hdf5();
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // The 1.8 format features h5py, ParaView and dolfinx all read; newer ones only where needed.
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  // No modification times (here on the root group, in File::write and create_group on the
  // others): the same data gives the same bytes (#11).
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  H5Pset_obj_track_times(fcpl.get(), false);
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose);
  if (!f.valid()) throw WorkError(shown + ": cannot create the HDF5 file: " + hdf5_reason());
  return File(std::move(f), shown);
}

bool File::exists(const std::string& name) const {
  if (name == "/") return true;
  // H5Lexists fails (rather than answering false) when an intermediate group is missing, so
  // walk the path one component at a time.
  std::size_t pos = name.front() == '/' ? 1 : 0;
  while (true) {
    const std::size_t next = name.find('/', pos);
    const std::string prefix = name.substr(0, next);
    if (H5Lexists(file_.get(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos || next + 1 == name.size()) break;
    if (!is_group(prefix)) return false;
    pos = next + 1;
  }
  return H5Oexists_by_name(file_.get(), name.c_str(), H5P_DEFAULT) > 0;
}

bool File::is_group(const std::string& name) const {
  H5O_info_t info;  // HDF5 1.10 (Debian 12)
  if (H5Oget_info_by_name2(file_.get(), name.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0)
    return false;
  return info.type == H5O_TYPE_GROUP;
}

std::vector<std::string> File::members(const std::string& group) const {
  std::vector<std::string> names;
  if (!exists(group) || !is_group(group)) return names;
  Handle g(H5Gopen2(file_.get(), group.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) return names;
  const auto collect = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  };
  hsize_t idx = 0;
  if (H5Literate(g.get(), H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, collect, &names) < 0) {
    names.clear();
    idx = 0;
    H5Eclear2(H5E_DEFAULT);
    H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect, &names);
  }
  return names;
}

template <class T>
Array<T> File::read(const std::string& name, int rank, bool allow_lower_rank) const {
  if (!exists(name)) throw InputError(shown_, name, "missing dataset");
  Handle d(H5Dopen2(file_.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) throw InputError(shown_, name, "not a dataset");
  Handle type(H5Dget_type(d.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  constexpr bool want_float = std::is_floating_point_v<T>;
  if (want_float ? (cls != H5T_FLOAT && cls != H5T_INTEGER) : cls != H5T_INTEGER)
    throw InputError(shown_, name,
                     std::string("expected ") + (want_float ? "numbers" : "integers") + ", found " +
                         class_name(cls) + " data");
  Handle space(H5Dget_space(d.get()), H5Sclose);
  const int r = H5Sget_simple_extent_ndims(space.get());
  if (r != rank && !(allow_lower_rank && r == rank - 1))
    throw InputError(
        shown_, name,
        "expected a rank-" + std::to_string(rank) + " dataset, found rank " + std::to_string(r));
  Array<T> a;
  a.dims.resize(std::size_t(std::max(r, 0)));
  H5Sget_simple_extent_dims(space.get(), a.dims.data(), nullptr);
  if (r < rank) a.dims.push_back(1);
  hsize_t count = 1;
  for (hsize_t n : a.dims) count *= n;
  if (count > hsize_t(std::numeric_limits<std::ptrdiff_t>::max() / 16))
    throw InputError(shown_, name, "dataset too large");
  // Integers go through int64 so that narrowing to int32 is checked, not clipped.
  using Read = std::conditional_t<want_float, double, std::int64_t>;
  std::vector<Read> buf(count);
  bool direct = count > 0 && H5Tequal(type.get(), native_type<Read>()) > 0 &&
                read_filtered_chunks(d.get(), reinterpret_cast<unsigned char*>(buf.data()),
                                     sizeof(Read), a.dims, shown_, name);
  if constexpr (!want_float) {
    // int32 on disk (vertex indices, markers): inflated on the cores too, then widened.
    if (count > 0 && !direct && H5Tequal(type.get(), native_type<std::int32_t>()) > 0) {
      std::vector<std::int32_t> narrow(count);
      direct = read_filtered_chunks(d.get(), reinterpret_cast<unsigned char*>(narrow.data()),
                                    sizeof(std::int32_t), a.dims, shown_, name);
      if (direct) std::copy(narrow.begin(), narrow.end(), buf.begin());
    }
  }
  if (count > 0 && !direct &&
      H5Dread(d.get(), native_type<Read>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(shown_, name, "cannot read the data (truncated or damaged file?)");
  }
  if constexpr (want_float) {
    for (hsize_t i = 0; i < count; ++i)
      if (!std::isfinite(buf[i]))
        throw InputError(shown_, name,
                         std::string(std::isnan(buf[i]) ? "NaN" : "Inf") + " at row " +
                             std::to_string(i / a.cols()) + ", column " +
                             std::to_string(i % a.cols()));
    a.data = std::move(buf);
  } else if constexpr (std::is_same_v<T, std::int64_t>) {
    a.data = std::move(buf);
  } else {
    a.data.resize(count);
    for (hsize_t i = 0; i < count; ++i) {
      if (buf[i] < std::numeric_limits<T>::min() || buf[i] > std::numeric_limits<T>::max())
        throw InputError(shown_, name,
                         "value " + std::to_string(buf[i]) + " at row " +
                             std::to_string(i / a.cols()) + " out of range");
      a.data[i] = static_cast<T>(buf[i]);
    }
  }
  return a;
}

bool File::has_attribute(const std::string& object, const std::string& attr) const {
  return exists(object) &&
         H5Aexists_by_name(file_.get(), object.c_str(), attr.c_str(), H5P_DEFAULT) > 0;
}

std::int64_t File::read_int_attribute(const std::string& object, const std::string& attr) const {
  const std::string place = object == "/" ? "attribute " + attr : object + " attribute " + attr;
  if (!has_attribute(object, attr)) throw InputError(shown_, place, "missing attribute");
  Handle a(H5Aopen_by_name(file_.get(), object.c_str(), attr.c_str(), H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose);
  Handle type(H5Aget_type(a.get()), H5Tclose);
  Handle space(H5Aget_space(a.get()), H5Sclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER || H5Sget_simple_extent_npoints(space.get()) != 1)
    throw InputError(shown_, place, "expected one integer");
  std::int64_t v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_INT64, &v) < 0) throw InputError(shown_, place, "unreadable");
  return v;
}

std::string File::read_string_attribute(const std::string& object, const std::string& attr) const {
  const std::string place = object == "/" ? "attribute " + attr : object + " attribute " + attr;
  if (!has_attribute(object, attr)) throw InputError(shown_, place, "missing attribute");
  Handle a(H5Aopen_by_name(file_.get(), object.c_str(), attr.c_str(), H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose);
  Handle type(H5Aget_type(a.get()), H5Tclose);
  Handle space(H5Aget_space(a.get()), H5Sclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Sget_simple_extent_npoints(space.get()) != 1)
    throw InputError(shown_, place, "expected a string");
  // The memory type takes the file's character set: HDF5 does not convert between ASCII and
  // UTF-8 (h5py writes UTF-8 variable-length strings).
  const H5T_cset_t cset = H5Tget_cset(type.get());
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), cset);
    char* s = nullptr;
    if (H5Aread(a.get(), mem.get(), &s) < 0 || !s) throw InputError(shown_, place, "unreadable");
    std::string v(s);
    H5free_memory(s);
    return v;
  }
  const std::size_t n = H5Tget_size(type.get());
  std::string v(n, '\0');
  Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem.get(), n);
  H5Tset_cset(mem.get(), cset);
  // Null-padded in memory: a null-terminated memory type of n bytes keeps n - 1 characters, and
  // a null- or space-padded string that fills its n bytes (h5py's np.bytes_ attributes, Fortran's
  // CHARACTER*7 'aftmesh') lost its last one. Found by hdf5_fuzz's chunked seed.
  H5Tset_strpad(mem.get(), H5T_STR_NULLPAD);
  if (H5Aread(a.get(), mem.get(), v.data()) < 0) throw InputError(shown_, place, "unreadable");
  v.resize(std::min(v.find('\0'), v.size()));
  while (!v.empty() && v.back() == ' ') v.pop_back();  // Fortran's space padding
  return v;
}

template <class T>
void File::write(const std::string& name, const T* data, const std::vector<hsize_t>& dims) {
  Handle space(H5Screate_simple(int(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_obj_track_times(dcpl.get(), false);
  hsize_t count = 1;
  for (hsize_t n : dims) count *= n;
  const WriteOptions& o = options_;
  hsize_t chunk_rows = 0;
  bool filtered = false;
  if (!dims.empty() && count * sizeof(T) > o.compress_above_bytes) {
    // Chunks of whole rows; shuffle + deflate level 1 by default (most of the gain of higher
    // levels on mesh data, at a fraction of the time; bench/README.md).
    std::vector<hsize_t> chunk = dims;
    const hsize_t row_bytes = (count / std::max<hsize_t>(dims[0], 1)) * sizeof(T);
    chunk[0] = std::clamp<hsize_t>(o.chunk_bytes / std::max<hsize_t>(row_bytes, 1), 1,
                                   std::max<hsize_t>(dims[0], 1));
    H5Pset_chunk(dcpl.get(), int(chunk.size()), chunk.data());
    chunk_rows = chunk[0];
    if (o.deflate_level > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
      if (o.shuffle) H5Pset_shuffle(dcpl.get());
      H5Pset_deflate(dcpl.get(), unsigned(o.deflate_level));
      filtered = true;
    }
  }
  const Handle lcpl = link_creation_list();
  Handle d(H5Dcreate2(file_.get(), name.c_str(), native_type<T>(), space.get(), lcpl.get(),
                      dcpl.get(), H5P_DEFAULT),
           H5Dclose);
  const auto write_all = [&] {
    if (filtered)
      return write_filtered_chunks(d.get(), reinterpret_cast<const unsigned char*>(data), sizeof(T),
                                   dims, chunk_rows, o);
    return H5Dwrite(d.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
  };
  if (!d.valid() || (count > 0 && !write_all()))
    throw WorkError(shown_ + ": cannot write dataset " + name + ": " + hdf5_reason());
}

void File::create_group(const std::string& name) {
  if (exists(name)) return;
  const Handle lcpl = link_creation_list();
  // Members listed in creation order (members()), so that fields read back in written order.
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  H5Pset_obj_track_times(gcpl.get(), false);
  Handle g(H5Gcreate2(file_.get(), name.c_str(), lcpl.get(), gcpl.get(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) throw WorkError(shown_ + ": cannot create group " + name + ": " + hdf5_reason());
}

void File::write_int_attribute(const std::string& object, const std::string& attr, std::int64_t v) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate_by_name(file_.get(), object.c_str(), attr.c_str(), H5T_STD_I64LE, space.get(),
                             H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), H5T_NATIVE_INT64, &v) < 0)
    throw WorkError(shown_ + ": cannot write attribute " + attr + ": " + hdf5_reason());
}

void File::write_string_attribute(const std::string& object, const std::string& attr,
                                  const std::string& v) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), std::max<std::size_t>(v.size(), 1));
  H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate_by_name(file_.get(), object.c_str(), attr.c_str(), type.get(), space.get(),
                             H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose);
  std::string buf = v;
  buf.resize(std::max<std::size_t>(v.size(), 1), '\0');
  if (!a.valid() || H5Awrite(a.get(), type.get(), buf.data()) < 0)
    throw WorkError(shown_ + ": cannot write attribute " + attr + ": " + hdf5_reason());
}

void File::close() {
  if (!file_.valid()) return;
  const hid_t id = file_.release();
  const bool ok = H5Fflush(id, H5F_SCOPE_LOCAL) >= 0;
  const bool closed = H5Fclose(id) >= 0;
  if (!ok || !closed) throw WorkError(shown_ + ": cannot finish the HDF5 file: " + hdf5_reason());
}

template Array<double> File::read<double>(const std::string&, int, bool) const;
template Array<std::int64_t> File::read<std::int64_t>(const std::string&, int, bool) const;
template Array<std::int32_t> File::read<std::int32_t>(const std::string&, int, bool) const;
template void File::write<double>(const std::string&, const double*, const std::vector<hsize_t>&);
template void File::write<std::int64_t>(const std::string&, const std::int64_t*,
                                        const std::vector<hsize_t>&);
template void File::write<std::int32_t>(const std::string&, const std::int32_t*,
                                        const std::vector<hsize_t>&);

}  // namespace aftmesh::h5
