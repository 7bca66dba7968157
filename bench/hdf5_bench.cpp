// Writing and reading a 10^6-vertex, 2·10^6-triangle mesh with 3 vertex fields (a scalar, a
// vector, a metric) in aftmesh's native HDF5 format (hdf5_mesh.hpp) and in the other formats
// (Gmsh .msh 4.1 ASCII and binary, VTK .vtu, Medit .mesh), against a plain write and read of as
// many bytes as the .h5 holds ("disk speed", as `dd` would measure it). Then the HDF5 storage
// settings (h5::WriteOptions: contiguous, chunked, shuffle + deflate levels) on the same
// datasets, which chose the default.
//
// Each figure is the median wall time of --repeat runs (5 by default) after one untimed warm-up
// run (the first run's page faults on fresh heap and page-cache pages took up to twice the
// write time on the VM of bench/README.md, and made medians of 3 swing 2x); MB/s is the file size
// over that time (10^6 bytes). Files go to --dir (default: the system temporary folder) and
// are removed at the end. Neither writes nor reads call fsync, and reads follow the writes, so
// reads come from the page cache: these are the formats' own costs, the upper bound a disk
// allows; the raw write is also timed with fsync, for the disk itself. Prints Markdown tables;
// see bench/README.md. Build: cmake --build build --target hdf5_bench; run: build/bench/hdf5_bench
// (--n 300 for a quick run: 9·10^4 vertices).
#include <malloc.h>
#include <unistd.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/metric/size_field.hpp>
#include <aftmesh/remesh/aft2d.hpp>
#include <aftmesh/remesh/domain2d.hpp>
#include <aftmesh/remesh/improve2d.hpp>
#include <aftmesh/solver_io/gmsh.hpp>
#include <aftmesh/solver_io/hdf5_mesh.hpp>
#include <aftmesh/solver_io/medit.hpp>
#include <aftmesh/solver_io/vtu.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "bench_support.hpp"
#include "hdf5_file.hpp"
#include "structured_mesh.hpp"

namespace {

using namespace aftmesh;
using bench::wall_seconds;
namespace fs = std::filesystem;

// The time of the last median_seconds call's warm-up run (what a process's first write pays).
double warm_up_seconds = -1;

double median_seconds(int repeat, const std::function<void()>& f) {
  warm_up_seconds = -1;
  if (repeat > 1) {
    const double start = wall_seconds();
    f();  // warm-up, not in the median
    warm_up_seconds = wall_seconds() - start;
  }
  std::vector<double> t;
  for (int i = 0; i < repeat; ++i) {
    const double start = wall_seconds();
    f();
    t.push_back(wall_seconds() - start);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

double megabytes(std::uintmax_t bytes) { return double(bytes) / 1e6; }

// The mesh of the benchmark: `square` meshed by the advancing front at the size giving about
// 2 n^2 triangles (vertices numbered as the front made them, as in every mesh aftmesh writes),
// or the structured (n+1)^2-vertex mesh, whose regular numbering deflate shrinks far more than
// a generated mesh's (`--mesh structured`: 99:1 on the cells against about 3:1).
Mesh2 bench_mesh(int n, bool structured) {
  Mesh2 m;
  if (structured) {
    m = test::square_mesh(n);
    test::jiggle(m, 0.2 / n, 5);
    for (Id i = 0; i < m.num_facets(); ++i) m.facet_marker[i] = 1 + int(i % 4);
  } else {
    // An equilateral triangle of side H has area sqrt(3)/4 H^2: 2 n^2 of them fill the square.
    const double h = std::sqrt(2.0 / std::sqrt(3.0)) / n;
    const Domain2 domain = read_domain_2d(std::string(AFTMESH_CASES) + "/square/domain.json");
    const ConstantSizeField<2> field(MeshParameters<2>::isotropic(h));
    Aft2Result r = advance_front_2d(discretize_boundary(domain, field).front, field);
    improve_mesh_2d(r.mesh, field, std::move(r.neighbours));
    m = std::move(r.mesh);
  }
  Field u{"u", FieldKind::scalar, 1, {}};
  Field velocity{"velocity", FieldKind::vector, 2, {}};
  Field metric{"metric", FieldKind::symmetric_tensor, 3, {}};
  for (Id v = 0; v < m.num_verts(); ++v) {
    const auto p = m.point(v);
    u.values.push_back(std::sin(7 * p[0]) * std::cos(5 * p[1]));
    velocity.values.push_back(-p[1]);
    velocity.values.push_back(p[0]);
    const double h = 0.01 + 0.1 * p[0];
    metric.values.push_back(1 / (h * h));
    metric.values.push_back(0.1 / (h * h) * p[1]);
    metric.values.push_back(1 / (4 * h * h));
  }
  m.vert_fields = {u, velocity, metric};
  return m;
}

std::uintmax_t size_of(const std::vector<std::string>& files) {
  std::uintmax_t s = 0;
  for (const std::string& f : files) s += fs::file_size(f);
  return s;
}

struct Row {
  std::string format;
  std::uintmax_t bytes;
  double write_s, read_s;     // read_s < 0: not read
  double first_write_s = -1;  // the warm-up write (< 0: not shown)
};

void print_rows(const std::vector<Row>& rows) {
  std::printf(
      "| format | size (MB) | write (s) | write (MB/s) | read (s) | read (MB/s) | first write "
      "(s) |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    std::printf("| %s | %.1f | %.2f | %.0f |", r.format.c_str(), megabytes(r.bytes), r.write_s,
                megabytes(r.bytes) / r.write_s);
    if (r.read_s >= 0)
      std::printf(" %.2f | %.0f |", r.read_s, megabytes(r.bytes) / r.read_s);
    else
      std::printf(" - | - |");
    if (r.first_write_s >= 0)
      std::printf(" %.2f |\n", r.first_write_s);
    else
      std::printf(" - |\n");
  }
}

// The dd-like baseline: `bytes` written in 1 MiB blocks, then read back.
Row raw_io(const std::string& path, std::uintmax_t bytes, int repeat, bool sync) {
  std::vector<char> block(1 << 20, 'x');
  const double write_s = median_seconds(repeat, [&] {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    for (std::uintmax_t done = 0; done < bytes; done += block.size())
      std::fwrite(block.data(), 1, std::min<std::uintmax_t>(block.size(), bytes - done), f);
    std::fflush(f);
    if (sync) ::fsync(fileno(f));
    std::fclose(f);
  });
  const double first = warm_up_seconds;
  const double read_s = median_seconds(repeat, [&] {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    while (std::fread(block.data(), 1, block.size(), f) == block.size()) {
    }
    std::fclose(f);
  });
  fs::remove(path);
  return {sync ? "raw write + fsync, read (disk speed)" : "raw write, read (dd-like)", bytes,
          write_s, sync ? -1 : read_s, first};
}

// The mesh's datasets written through h5::File with the given storage, then read back.
Row hdf5_variant(const std::string& name, const std::string& path, const Mesh2& m,
                 const h5::WriteOptions& options, int repeat, bool integers_only = false) {
  h5::WriteOptions plain = options;
  plain.deflate_level = 0;
  const h5::WriteOptions& real = integers_only ? plain : options;
  const std::vector<std::int64_t> cells(m.cell2vert.begin(), m.cell2vert.end());
  const std::vector<std::int64_t> facets(m.facet2vert.begin(), m.facet2vert.end());
  const std::vector<std::int32_t> markers(m.facet_marker.begin(), m.facet_marker.end());
  const hsize_t n = m.num_verts();
  const double write_s = median_seconds(repeat, [&] {
    h5::File f = h5::File::create(path, path);
    f.set_write_options(real);
    f.write("/Mesh/coordinates", m.coords.data(), {n, 2});
    f.set_write_options(options);
    f.write("/Mesh/cells", cells.data(), {m.num_cells(), 3});
    f.write("/Mesh/facets", facets.data(), {m.num_facets(), 2});
    f.write("/Mesh/facet_markers", markers.data(), {m.num_facets()});
    f.set_write_options(real);
    for (const Field& field : m.vert_fields)
      f.write("/Fields/Vertex/" + field.name, field.values.data(), {n, hsize_t(field.components)});
    f.close();
  });
  const double read_s = median_seconds(repeat, [&] {
    const h5::File f = h5::File::open(path);
    f.read<double>("/Mesh/coordinates", 2);
    f.read<std::int64_t>("/Mesh/cells", 2);
    f.read<std::int64_t>("/Mesh/facets", 2);
    f.read<std::int32_t>("/Mesh/facet_markers", 1);
    for (const Field& field : m.vert_fields) f.read<double>("/Fields/Vertex/" + field.name, 2);
  });
  const std::uintmax_t bytes = fs::file_size(path);
  fs::remove(path);
  return {name, bytes, write_s, read_s};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Native HDF5 mesh I/O against the other formats and the disk");
  int n = 999, repeat = 5;
  std::string dir = fs::temp_directory_path().string();
  bool skip_text = false;
  std::string mesh_kind = "aft";
  app.add_option("--n", n, "About (n+1)^2 vertices, 2 n^2 triangles (999: 10^6)");
  app.add_option("--mesh", mesh_kind, "aft: the square meshed by the front; structured: a grid")
      ->check(CLI::IsMember({"aft", "structured"}));
  app.add_option("--repeat", repeat, "Runs per figure (the median is reported)");
  app.add_option("--dir", dir, "Folder for the files");
  app.add_flag("--skip-text", skip_text, "Skip the ASCII formats (.msh ASCII, .mesh)");
  CLI11_PARSE(app, argc, argv);

  // Page faults cost about 10 us each on the VM the figures come from (a fresh 100 MB array:
  // 0.3 s), more than most formats' own work: keep freed memory in the heap for the next run,
  // as spatial_search_bench does, so that the median run measures the formats, not the VM.
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
  try {
    const Mesh2 m = bench_mesh(n, mesh_kind == "structured");
    std::printf(
        "mesh: %s, %u vertices, %u triangles, %u boundary edges, 3 vertex fields "
        "(scalar, vector, metric); median of %d runs; %u filter threads\n\n",
        mesh_kind == "aft" ? "square by the front" : "structured grid", m.num_verts(),
        m.num_cells(), m.num_facets(), repeat, h5::filter_threads());
    const std::string base =
        (fs::path(dir) / ("aftmesh_hdf5_bench_" + std::to_string(getpid()))).string();
    std::vector<Row> rows;
    const std::pair<Hdf5Compression, const char*> modes[] = {
        {Hdf5Compression::integers, "native .h5 + .xdmf, compression integers (default)"},
        {Hdf5Compression::none, "native .h5 + .xdmf, compression none"},
        {Hdf5Compression::all, "native .h5 + .xdmf, compression all"}};
    std::uintmax_t default_bytes = 0;
    for (const auto& [mode, name] : modes) {
      const std::string h5 = base + ".h5";
      const std::vector<std::string> files = {h5, hdf5_mesh_xdmf_path(h5),
                                              hdf5_mesh_facets_xdmf_path(h5)};
      const double w = median_seconds(repeat, [&] { write_hdf5_mesh(h5, m, mode); });
      const double first = warm_up_seconds;
      const double r = median_seconds(repeat, [&] { read_hdf5_mesh(h5); });
      const std::uintmax_t bytes = size_of(files);
      if (mode == Hdf5Compression::integers) default_bytes = bytes;
      rows.push_back({name, bytes, w, r, first});
      for (const std::string& f : files) fs::remove(f);
    }
    rows.push_back(raw_io(base + ".raw", default_bytes, repeat, false));
    rows.push_back(raw_io(base + ".raw", default_bytes, repeat, true));
    struct Other {
      const char* name;
      const char* ext;
      std::function<void(const std::string&)> write;
      std::function<void(const std::string&)> read;
      bool text;
    };
    const std::vector<Other> others = {
        {"Gmsh .msh 4.1 binary (no fields)", ".msh",
         [&](const std::string& p) { write_gmsh(p, m, GmshFormat::binary); },
         [](const std::string& p) { read_gmsh(p); }, false},
        {"Gmsh .msh 4.1 ASCII (no fields)", ".msh",
         [&](const std::string& p) { write_gmsh(p, m, GmshFormat::ascii); },
         [](const std::string& p) { read_gmsh(p); }, true},
        {"VTK .vtu binary (write only)", ".vtu", [&](const std::string& p) { write_vtu(p, m); },
         nullptr, false},
        {"Medit .mesh ASCII (no fields)", ".mesh", [&](const std::string& p) { write_medit(p, m); },
         [](const std::string& p) { read_medit(p); }, true},
    };
    for (const Other& o : others) {
      if (o.text && skip_text) continue;
      const std::string p = base + o.ext;
      const int runs = o.text ? 1 : repeat;  // the ASCII formats take seconds each
      const double w = median_seconds(runs, [&] { o.write(p); });
      const double r = o.read ? median_seconds(runs, [&] { o.read(p); }) : -1;
      rows.push_back({o.name + std::string(o.text ? " (1 run)" : ""), fs::file_size(p), w, r});
      fs::remove(p);
    }
    std::printf("### Formats\n\n");
    print_rows(rows);

    std::vector<Row> variants;
    h5::WriteOptions contiguous;
    contiguous.compress_above_bytes = SIZE_MAX;
    variants.push_back(
        hdf5_variant("contiguous, no filters", base + ".v.h5", m, contiguous, repeat));
    for (std::size_t chunk : {std::size_t(1) << 20, std::size_t(4) << 20}) {
      h5::WriteOptions o;
      o.chunk_bytes = chunk;
      o.deflate_level = 0;
      variants.push_back(hdf5_variant(std::to_string(chunk >> 20) + " MiB chunks, no filters",
                                      base + ".v.h5", m, o, repeat));
      for (int level : {1, 4}) {
        o.deflate_level = level;
        o.shuffle = true;
        variants.push_back(hdf5_variant(
            std::to_string(chunk >> 20) + " MiB chunks, shuffle + deflate " + std::to_string(level),
            base + ".v.h5", m, o, repeat));
      }
      o.deflate_level = 1;
      o.shuffle = true;
      variants.push_back(hdf5_variant(
          std::to_string(chunk >> 20) + " MiB chunks, shuffle + deflate 1 on integers only",
          base + ".v.h5", m, o, repeat, true));
      if (h5::filter_threads() > 1) {
        h5::set_filter_threads(1);
        variants.push_back(hdf5_variant(std::to_string(chunk >> 20) +
                                            " MiB chunks, shuffle + deflate 1 on integers only, "
                                            "1 thread",
                                        base + ".v.h5", m, o, repeat, true));
        h5::set_filter_threads(0);
      }
      o.shuffle = false;
      variants.push_back(hdf5_variant(std::to_string(chunk >> 20) + " MiB chunks, deflate 1",
                                      base + ".v.h5", m, o, repeat));
    }
    std::printf("\n### HDF5 storage (the same datasets through h5::File)\n\n");
    print_rows(variants);
  } catch (const InputError& e) {
    std::fprintf(stderr, "hdf5_bench: %s\n", e.message().c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hdf5_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
