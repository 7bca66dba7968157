#include "hdf5_file.hpp"

#include <aftmesh/core/error.hpp>

#include <sys/stat.h>
#include <algorithm>
#include <cmath>
#include <limits>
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
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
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
  if (count > 0 &&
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
  if (H5Aread(a.get(), mem.get(), v.data()) < 0) throw InputError(shown_, place, "unreadable");
  v.resize(std::min(v.find('\0'), v.size()));
  while (!v.empty() && v.back() == ' ') v.pop_back();  // Fortran's space padding
  return v;
}

template <class T>
void File::write(const std::string& name, const T* data, const std::vector<hsize_t>& dims) {
  Handle space(H5Screate_simple(int(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  hsize_t count = 1;
  for (hsize_t n : dims) count *= n;
  const WriteOptions& o = options_;
  if (!dims.empty() && count * sizeof(T) > o.compress_above_bytes) {
    // Chunks of whole rows; shuffle + deflate level 1 by default (most of the gain of higher
    // levels on mesh data, at a fraction of the time; bench/README.md).
    std::vector<hsize_t> chunk = dims;
    const hsize_t row_bytes = (count / std::max<hsize_t>(dims[0], 1)) * sizeof(T);
    chunk[0] = std::clamp<hsize_t>(o.chunk_bytes / std::max<hsize_t>(row_bytes, 1), 1,
                                   std::max<hsize_t>(dims[0], 1));
    H5Pset_chunk(dcpl.get(), int(chunk.size()), chunk.data());
    if (o.deflate_level > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
      if (o.shuffle) H5Pset_shuffle(dcpl.get());
      H5Pset_deflate(dcpl.get(), unsigned(o.deflate_level));
    }
  }
  const Handle lcpl = link_creation_list();
  Handle d(H5Dcreate2(file_.get(), name.c_str(), native_type<T>(), space.get(), lcpl.get(),
                      dcpl.get(), H5P_DEFAULT),
           H5Dclose);
  if (!d.valid() ||
      (count > 0 && H5Dwrite(d.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
    throw WorkError(shown_ + ": cannot write dataset " + name + ": " + hdf5_reason());
}

void File::create_group(const std::string& name) {
  if (exists(name)) return;
  const Handle lcpl = link_creation_list();
  // Members listed in creation order (members()), so that fields read back in written order.
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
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
