#pragma once
// HDF5 files for solver_io's readers and writers (internal: only solver_io includes hdf5.h).
// Handles close themselves; every failure is an InputError naming the file and the dataset
// (reading) or a WorkError naming the file (writing), never an HDF5 error stack on stderr.
//
//   h5::File in = h5::File::open(path);                  // InputError: missing, not HDF5
//   h5::Array<double> x = in.read<double>("/Mesh/coordinates", 2);   // rank 2, (n, dim)
//   h5::File out = h5::File::create(temp_path, target);  // WorkError
//   out.write("/Mesh/coordinates", x.data.data(), {n, dim});   // groups made on the way
#include <hdf5.h>  // HDF5 1.10 API (Debian 12)

#include <cstdint>
#include <string>
#include <vector>

namespace aftmesh::h5 {

// An HDF5 identifier closed by the given function (H5Fclose, H5Dclose, ...).
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Gives up ownership without closing.
  hid_t release() {
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = H5I_INVALID_HID;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

// A dataset read into memory, row-major: data[i * cols() + j].
template <class T>
struct Array {
  std::vector<hsize_t> dims;
  std::vector<T> data;
  hsize_t rows() const { return dims.empty() ? 1 : dims[0]; }
  hsize_t cols() const {
    hsize_t c = 1;
    for (std::size_t k = 1; k < dims.size(); ++k) c *= dims[k];
    return c;
  }
};

// Above this many bytes a written dataset is chunked and compressed (by default: shuffle,
// deflate level 1; see WriteOptions).
inline constexpr std::size_t compress_above_bytes = 1 << 20;

// How File::write stores a dataset: contiguous up to compress_above_bytes; above, in chunks of
// about chunk_bytes (whole rows), through the shuffle filter and deflate at deflate_level
// (0: chunked, no filters). compress_above_bytes = SIZE_MAX: always contiguous.
// Compressed chunks are filtered on `threads` threads (0: one per core, at most 8) and
// written with H5Dwrite_chunk; the file's bytes do not depend on the thread count.
struct WriteOptions {
  std::size_t compress_above_bytes = h5::compress_above_bytes;
  std::size_t chunk_bytes = 1 << 20;
  int deflate_level = 1;
  bool shuffle = true;
  unsigned threads = 0;
};

// The threads that filter chunks when reading or writing: `requested`, or when 0 the default,
// which set_filter_threads sets (0: one per core, at most 8).
unsigned filter_threads(unsigned requested = 0);
void set_filter_threads(unsigned threads);

class File {
 public:
  // Opens for reading; InputError(path, "", ...) if missing, unreadable or not HDF5.
  static File open(const std::string& path);
  // Creates (truncates) `path` for writing; errors name `shown` (the user's target file
  // when writing through a temporary) as WorkError.
  static File create(const std::string& path, const std::string& shown);

  const std::string& path() const { return shown_; }
  hid_t id() const { return file_.get(); }

  // Whether an object (group or dataset) exists at the absolute path; false also when an
  // intermediate group is missing.
  bool exists(const std::string& name) const;
  bool is_group(const std::string& name) const;
  // Names of the members of a group, in creation order where tracked, else by name.
  std::vector<std::string> members(const std::string& group) const;

  // Reads a whole dataset of rank `rank` (or rank `rank` - 1 when `allow_lower_rank`:
  // a (n) dataset read as (n, 1)) converted to T. T is double, std::int64_t or std::int32_t.
  // InputError naming the file and dataset: missing, wrong rank, floating point data read as
  // integers (or integers read as doubles when !allow_int_as_double), a read failure (a
  // truncated file), NaN or Inf in floating-point data.
  template <class T>
  Array<T> read(const std::string& name, int rank, bool allow_lower_rank = false) const;

  // Attributes of an object ("/" for the file): InputError when missing or of another type.
  bool has_attribute(const std::string& object, const std::string& attr) const;
  std::int64_t read_int_attribute(const std::string& object, const std::string& attr) const;
  std::string read_string_attribute(const std::string& object, const std::string& attr) const;

  // Writes a dataset (intermediate groups created), chunked and compressed as the file's
  // write_options() say. T is double, std::int64_t or std::int32_t. WorkError on failure.
  template <class T>
  void write(const std::string& name, const T* data, const std::vector<hsize_t>& dims);
  const WriteOptions& write_options() const { return options_; }
  void set_write_options(const WriteOptions& options) { options_ = options; }
  // Creates a group (and the groups above it) that tracks the creation order of its members.
  void create_group(const std::string& name);
  void write_int_attribute(const std::string& object, const std::string& attr, std::int64_t v);
  void write_string_attribute(const std::string& object, const std::string& attr,
                              const std::string& v);
  // Flushes and closes; WorkError if HDF5 reports a failure (a full disk).
  void close();

 private:
  File(Handle file, std::string shown) : file_(std::move(file)), shown_(std::move(shown)) {}
  Handle file_;
  std::string shown_;
  WriteOptions options_;
};

extern template Array<double> File::read<double>(const std::string&, int, bool) const;
extern template Array<std::int64_t> File::read<std::int64_t>(const std::string&, int, bool) const;
extern template Array<std::int32_t> File::read<std::int32_t>(const std::string&, int, bool) const;
extern template void File::write<double>(const std::string&, const double*,
                                         const std::vector<hsize_t>&);
extern template void File::write<std::int64_t>(const std::string&, const std::int64_t*,
                                               const std::vector<hsize_t>&);
extern template void File::write<std::int32_t>(const std::string&, const std::int32_t*,
                                               const std::vector<hsize_t>&);

}  // namespace aftmesh::h5
