// SPDX-License-Identifier: MIT
// A scene as OBJ + MTL text (`luxplan convert model.ifc model.obj`), for other tools and for
// reading back with readObj: metres, z up, one group per room, one material per reflectance.
#pragma once

#include <string>

#include "luxplan/core/scene.h"

namespace luxplan::io {

struct ObjText {
  std::string obj;  ///< vertices and faces, with `mtllib` naming the MTL file
  std::string mtl;  ///< each material's diffuse reflectance as a grey Kd
};

/// The scene's triangles as OBJ: grouped by room (`g` with the room's name; faces outside every
/// room last, in "outside_rooms"), then by material (`usemtl`). Names have their white space
/// turned to '_', as OBJ needs. `source` is named in both files' first comment; `mtlName` is the
/// MTL's file name, as the OBJ's `mtllib` line gives it (beside the OBJ). Read back with
/// ObjOptions{unit metre, z up}.
ObjText sceneObj(const Scene& scene, const std::string& source, const std::string& mtlName);

}  // namespace luxplan::io
