#pragma once
// A libFuzzer custom mutator for HDF5 files (hdf5_fuzz, cgns_fuzz): it mutates only the raw
// data of the file's datasets (coordinates, connectivity, markers, fields, CGNS node data: the
// contiguous ones whole, the chunked ones chunk by chunk) and keeps the file's metadata
// (superblock, object headers, heaps, B-trees) intact.
//
// Why not every byte: byte-level mutation of the metadata fuzzes libhdf5 itself, and Debian 12's
// libhdf5 1.10.8 fails within a minute (ASan: memcpy-param-overlap in H5HG_read while reading a
// variable-length string attribute whose global-heap length was mutated; direct leaks on its
// error paths). Those are the library's bugs, which our reader cannot guard against (the
// attribute's heap length is not visible through the API). AFTMESH_FUZZ_BYTES=1 mutates whole
// files anyway, for exploring that (tests/fuzz/README.md).
#include <hdf5.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "fuzz_input.hpp"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace aftmesh::fuzz {

// [offset, offset + size) of each contiguous dataset's data in the file image (empty when the
// image is not an HDF5 file HDF5 opens).
inline std::vector<std::pair<std::size_t, std::size_t>> hdf5_data_regions(const std::uint8_t* data,
                                                                          std::size_t size) {
  std::vector<std::pair<std::size_t, std::size_t>> regions;
  const InputFile file(data, size, ".mutate.h5");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (H5Fis_hdf5(file.path().c_str()) <= 0) return regions;
  const hid_t f = H5Fopen(file.path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return regions;
  struct Visit {
    hid_t file;
    std::size_t image_size;
    std::vector<std::pair<std::size_t, std::size_t>>* regions;
  } visit{f, size, &regions};
  H5Ovisit2(
      f, H5_INDEX_NAME, H5_ITER_NATIVE,
      [](hid_t, const char* name, const H5O_info_t* info, void* op) -> herr_t {
        auto& v = *static_cast<Visit*>(op);
        if (info->type != H5O_TYPE_DATASET) return 0;
        const hid_t d = H5Dopen2(v.file, name, H5P_DEFAULT);
        if (d < 0) return 0;
        const auto add = [&](haddr_t offset, hsize_t bytes) {
          if (offset != HADDR_UNDEF && bytes > 0 && bytes <= v.image_size &&
              offset <= v.image_size - bytes)
            v.regions->push_back({std::size_t(offset), std::size_t(bytes)});
        };
        // Contiguous: one region (H5Dget_offset is HADDR_UNDEF for other layouts). Chunked:
        // each stored chunk, compressed or not (mutated deflate streams reach the inflate path).
        add(H5Dget_offset(d), H5Dget_storage_size(d));
        const hid_t space = H5Dget_space(d);
        hsize_t chunks = 0;
        if (space >= 0 && H5Dget_num_chunks(d, space, &chunks) >= 0)
          for (hsize_t k = 0; k < chunks && k < 64; ++k) {
            haddr_t address = HADDR_UNDEF;
            hsize_t stored = 0;
            unsigned mask = 0;
            if (H5Dget_chunk_info(d, space, k, nullptr, &mask, &address, &stored) >= 0)
              add(address, stored);
          }
        if (space >= 0) H5Sclose(space);
        H5Dclose(d);
        return 0;
      },
      &visit, H5O_INFO_BASIC);
  H5Fclose(f);
  H5Eclear2(H5E_DEFAULT);
  return regions;
}

// LLVMFuzzerCustomMutator's body: libFuzzer's own mutations applied to one dataset's bytes,
// which keep their place and length.
inline std::size_t mutate_hdf5_data(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                    unsigned seed) {
  static const bool whole_file = std::getenv("AFTMESH_FUZZ_BYTES") != nullptr;
  if (whole_file) return LLVMFuzzerMutate(data, size, max_size);
  // libFuzzer asks for at most max_size bytes (below size when it minimizes a crash): cut the
  // file there, which HDF5 reads as a truncated file.
  if (size > max_size) return max_size;
  const auto regions = hdf5_data_regions(data, size);
  if (regions.empty()) return size;  // not an HDF5 file we can open: leave it as it is
  std::minstd_rand rng(seed);
  const auto [offset, length] = regions[rng() % regions.size()];
  std::vector<std::uint8_t> bytes(data + offset, data + offset + length);
  const std::size_t kept = LLVMFuzzerMutate(bytes.data(), length, length);
  std::memcpy(data + offset, bytes.data(), std::min(kept, length));
  return size;
}

}  // namespace aftmesh::fuzz
