// Procedural meshes. Each returns a mesh with face normals and vertex normals set: analytic
// normals where the surface is known (spheres, cylinder sides, torus), Eq 14-37 elsewhere.
#pragma once

#include <string>

#include "scene/mesh.h"

namespace shadelab {

// UV sphere: `slices` segments around the y axis, `stacks` from pole to pole. The poles are
// single vertices with triangle fans; other bands are quads. Normals: analytic (p - c) / r.
Mesh UvSphere(int slices, int stacks, float radius = 1.0f, Vec3 center = Vec3(0.0f));
// Icosahedron subdivided `level` times and projected onto the sphere. Analytic normals.
Mesh Icosphere(int level, float radius = 1.0f, Vec3 center = Vec3(0.0f));
// Axis-aligned cube of edge `size`, six quads, 8 shared vertices (Eq 14-37 gives (1,1,1)/sqrt3
// at the corners).
Mesh Cube(float size = 1.0f, Vec3 center = Vec3(0.0f));
// Cylinder around y with caps; side normals analytic, caps flat (cap vertices not shared).
Mesh Cylinder(int slices, float radius = 1.0f, float height = 2.0f, Vec3 center = Vec3(0.0f));
// Torus around y: major radius R, minor radius r.
Mesh Torus(int slices, int rings, float R = 1.0f, float r = 0.35f, Vec3 center = Vec3(0.0f));
// Grid of nx x nz quads in the y = 0 plane, `size` wide, normals +y.
Mesh PlaneGrid(int nx, int nz, float size = 2.0f, Vec3 center = Vec3(0.0f));
// A low-poly polyhedron for the flat-versus-Gouraud figure: "dodecahedron" (12 pentagons),
// "octahedron", "icosahedron" or "prism" (hexagonal prism). Normals by Eq 14-37.
Mesh Polyhedron(const std::string& kind, float radius = 1.0f, Vec3 center = Vec3(0.0f));

}  // namespace shadelab
