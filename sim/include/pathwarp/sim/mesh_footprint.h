// The footprint of a triangle mesh in a height band: the ground-plane region
// covered by the geometry between z_min and z_max, as simple polygons. This
// is how an environment mesh becomes the planner's obstacles
// (Scenario::obstacles) and, extruded, the MuJoCo model's static geoms.
#ifndef PATHWARP_SIM_MESH_FOOTPRINT_H_
#define PATHWARP_SIM_MESH_FOOTPRINT_H_

#include <string>
#include <vector>

#include "pathwarp/planner/scenario.h"
#include "pathwarp/sim/mesh_import.h"

namespace pathwarp {

struct FootprintOptions {
  double z_min = 0;   // band, scenario units; geometry wholly below z_min is ground
  double z_max = 1;   // geometry wholly above z_max passes over the vehicle
  double cell = 0.1;  // raster cell size (scenario units); grown when the grid
                      // would exceed max_cells
  long max_cells = 16'000'000;
};

// The footprint of `mesh` in the band [z_min, z_max] (2-D rasterization):
//  1. every triangle is clipped to the band and its projection filled (cells
//     whose centre it covers);
//  2. for a closed part, its cross-sections just inside z_min and z_max are
//     filled too (inside: nonzero winding or odd crossing count), so a solid
//     crossing the whole band is covered although its top and bottom are
//     outside it; (1) and (2) give the exact projection of the part within
//     the band, up to the raster;
//  3. an open part's projected edges mark every cell they pass through, so
//     that zero-thickness walls stay obstacles;
//  4. cells touching only at a corner get a filler cell (no pinch vertices);
//  5. each 4-connected region is traced along cell edges; a region with holes
//     is cut by vertical cuts through each hole into simply connected pieces
//     (which touch along the cuts);
//  6. collinear vertices are dropped, then Douglas-Peucker with tolerance
//     1.5 cells; a piece whose simplified outline is not a valid polygon
//     (ValidatePolygon) keeps its unsimplified outline, or as a last resort
//     becomes rectangles (runs of cells merged across rows).
// The result: counter-clockwise simple polygons with disjoint interiors,
// vertices on the grid (multiples of `cell`), each edge within about two
// cells of the true outline (exact for outlines on cell edges). Empty when nothing lies in the
// band.
std::vector<Polygon> MeshFootprint(const TriangleMesh& mesh, const FootprintOptions& options);

// The band and cell size used for a scenario's environment: z_min = 0.1 of
// the smallest wheel radius ("just above the ground"), z_max = the generated
// model's vehicle height (chassis top and wheel top: 2 wheel radii, the
// largest), cell = the narrowest body width / 40 rounded down to 1, 2 or 5
// times a power of ten (so round-numbered geometry falls on cell edges).
FootprintOptions EnvironmentFootprintOptions(const Scenario& s);

// Import options for the scenario's environment mesh (its scale and up axis;
// rejects meshes over 1 km or 10^6 triangles).
MeshImportOptions EnvironmentImportOptions(const Scenario& s);

// The obstacles the environment mesh of `s` yields (empty without one):
// ImportMesh(s.environment.mesh, EnvironmentImportOptions(s)), then
// MeshFootprint with EnvironmentFootprintOptions(s). Throws MeshError.
std::vector<Polygon> EnvironmentObstacles(const Scenario& s);

}  // namespace pathwarp

#endif  // PATHWARP_SIM_MESH_FOOTPRINT_H_
