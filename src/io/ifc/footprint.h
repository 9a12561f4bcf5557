// SPDX-License-Identifier: MIT
// Private to the IFC reader: a room's footprint from its space's body.
#pragma once

#include <optional>

#include "ifc_mesh.h"

namespace luxplan::io::ifc {

/// The outline of the mesh's lowest horizontal faces (those within 1 mm of its lowest point),
/// counter-clockwise, in m (`scale`: m per mesh unit): the largest loop of their boundary edges,
/// with points on straight edges dropped. nullopt when the mesh has no such faces.
std::optional<Polygon2> lowestOutline(const Mesh& mesh, double scale);

}  // namespace luxplan::io::ifc
