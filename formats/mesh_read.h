// Reading a user's scene mesh (a chair.obj) as a triangle mesh for kine's collision boxes
// (kine/mesh/obb_fit.h, kine/mesh/obb_tree.h): OBJ, OFF, PLY (ASCII and binary) and STL (ASCII and
// binary), through OpenMesh, polygons fan-triangulated. Coordinates as in the file.
#pragma once

#include <string>

#include "kine/mesh/obb_fit.h"

namespace kine::formats {

// The mesh in `path`, chosen by its extension (.obj, .off, .ply, .stl, any case). Every face
// with more than three corners becomes a fan of triangles from its first corner (exact for
// the convex polygons that files hold; a concave one may gain area outside it). Materials,
// normals, colours and texture coordinates are ignored; an OBJ's `mtllib` is never opened.
// Throws InputError naming the file and what was expected when the file is missing,
// unreadable, not a regular file, larger than KINE_MAX_INPUT_BYTES, of an unknown extension,
// not readable as its format (truncated, malformed), without faces, or with a non-finite
// coordinate.
kine::TriangleMesh readMesh(const std::string& path);

}  // namespace kine::formats
