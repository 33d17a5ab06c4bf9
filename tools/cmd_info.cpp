// mscale info FILE: what a scan holds (format, counts, bounds, attributes, spacing).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "command_line.h"
#include "commands.h"
#include "mscale/core/config.h"
#include "mscale/core/json_writer.h"
#include "mscale/io/scan_reader.h"
#include "mscale/spatial/spacing.h"

namespace mscale::cli {

CommandLine infoCommandLine() {
  CommandLine o("info", "FILE [--json]",
            "Streams FILE once and prints its format, point and face counts, bounds, attributes,\n"
            "NaN points dropped and an average spacing estimate (sqrt of the area per point).");
  o.positional("FILE", "a .ply .pcd .las .xyz .pts .txt .asc .obj or .off file, or a scanalyze .conf")
      .flag("json", "print one JSON object")
      .configFlag("info");
  return o;
}

int cmdInfo(int argc, char** argv) {
  CommandLine o = infoCommandLine();
  if (!o.parse(argc, argv)) return 0;
  // --json, else the --config file's [info] table (json = true), else text.
  // The file is read (and refused when it is not a valid config) with --json given too.
  const bool fromConfig = o.has("config") && Config::load(o.get("config"), "info", "json").boolean("json").value_or(false);
  const bool json = o.on("json") || fromConfig;
  const std::string path = o.get("FILE");
  auto reader = io::openScan(path);
  PointSet chunk;
  Bounds3 bounds;
  spatial::SpacingSampler sampler;
  uint64_t points = 0;
  while (size_t n = reader->read(chunk, 1 << 18)) {
    points += n;
    bounds.extend(chunk.bounds());
    sampler.add(chunk.positions.data(), n);
  }
  const std::vector<Triangle> triangles = reader->readFaces();
  const uint64_t faces = triangles.size();
  // A mesh's vertices that no face uses (bun_zipper.ply has 1,113): curvature gives them status 1.
  uint64_t unreferenced = 0;
  if (faces) {
    std::vector<char> used(points, 0);
    for (const auto& t : triangles)
      for (uint32_t v : t)
        if (v < points) used[v] = 1;
    unreferenced = uint64_t(std::count(used.begin(), used.end(), 0));
  }
  const auto& h = reader->header();
  const double spacing = sampler.spacing();
  if (json) {
    JsonWriter j;
    j.beginObject().key("file").value(path).key("format").value(h.format).key("variant").value(h.variant);
    j.key("points").value((unsigned long long)points).key("faces").value((unsigned long long)faces);
    if (faces) j.key("unreferenced_vertices").value((unsigned long long)unreferenced);
    j.key("bounds").beginArray();
    for (const auto* v : {&bounds.min, &bounds.max}) {
      j.beginArray();
      for (double c : *v) points ? j.value(c) : j.null();
      j.endArray();
    }
    j.endArray();
    j.key("attributes").beginArray();
    for (const auto& a : h.attributes) j.value(a.first);
    j.endArray();
    j.key("has_normals").value(h.hasNormals).key("nan_dropped").value((unsigned long long)reader->nanDropped());
    if (h.hasNormals)
      j.key("normals_made_unit").value((unsigned long long)reader->normalsMadeUnit())
          .key("normals_not_finite").value((unsigned long long)reader->normalsDropped())
          .key("normals_none").value((unsigned long long)reader->normalsNone());
    spacing > 0 ? j.key("spacing").value(spacing) : j.key("spacing").null();
    j.key("viewpoint");
    if (h.viewpoint) {
      j.beginArray();
      for (double c : *h.viewpoint) j.value(c);
      j.endArray();
    } else {
      j.null();
    }
    if (h.height > 1) j.key("organized").beginArray().value(h.width).value(h.height).endArray();
    j.endObject();
    std::printf("%s\n", j.str().c_str());
    return 0;
  }
  std::printf("file        %s\nformat      %s (%s)\npoints      %llu\nfaces       %llu\n", path.c_str(), h.format.c_str(),
              h.variant.c_str(), (unsigned long long)points, (unsigned long long)faces);
  if (unreferenced) std::printf("unused      %llu vertices no face uses\n", (unsigned long long)unreferenced);
  if (points)
    std::printf("bounds      [%.10g, %.10g, %.10g] .. [%.10g, %.10g, %.10g]\n", bounds.min[0], bounds.min[1],
                bounds.min[2], bounds.max[0], bounds.max[1], bounds.max[2]);
  std::printf("normals     %s", h.hasNormals ? "yes" : "no");
  const uint64_t zero = reader->normalsNone() - reader->normalsDropped();
  if (h.hasNormals && points > 0 && reader->normalsNone() == points)
    std::printf(" (all (0,0,0): none; analyze refuses them, normals needs --recompute)");
  else if (reader->normalsMadeUnit() || reader->normalsDropped() || zero) {
    std::string notes;
    for (const auto& [count, what] : {std::pair{reader->normalsMadeUnit(), "not of unit length, made unit"},
                                      std::pair{reader->normalsDropped(), "not finite, read as none"},
                                      std::pair{zero, "(0,0,0), none"}})
      if (count) notes += (notes.empty() ? "" : "; ") + std::to_string(count) + " " + what;
    std::printf(" (%s)", notes.c_str());
  }
  std::printf("\nattributes ");
  for (const auto& a : h.attributes) std::printf(" %s(%s)", a.first.c_str(), plyTypeName(a.second));
  std::printf("%s\nnan dropped %llu\n", h.attributes.empty() ? " none" : "", (unsigned long long)reader->nanDropped());
  // The estimate needs 7 distinct points (6 neighbours each); "spacing": null in --json.
  if (spacing > 0) std::printf("spacing     %.6g\n", spacing);
  else std::printf("spacing     none (fewer than 7 distinct points)\n");
  if (h.viewpoint) std::printf("viewpoint   %g %g %g\n", (*h.viewpoint)[0], (*h.viewpoint)[1], (*h.viewpoint)[2]);
  for (const auto& c : h.comments) std::printf("comment     %s\n", c.c_str());
  return 0;
}

}  // namespace mscale::cli
