# SPDX-License-Identifier: MIT
"""What the office generators share: dimensions, the materials and plan defaults, the small
builders of rooms, windows and furniture boxes, the furniture of each room type, and the JSON
layout of the written files. Imported by tools/make_office_floor.py (one storey, the
data/office_floor sample) and tools/make_office_building.py (multi-storey buildings).

Python 3 standard library only; nothing here reads a clock or a random source, so the scripts'
output depends on their arguments alone.
"""

import json

WALL = 0.12           # interior walls, m
EXTERIOR = 0.35       # exterior walls, m
ROOM_HEIGHT = 2.8     # clear height, m
BAND_DEPTH = 5.4      # depth of the room bands, m
CORRIDOR_WIDTH = 1.8  # m
SLAB = 0.35           # slab_thickness of the plan defaults, m


def plan_defaults():
    """The plan's `defaults` object."""
    return {
        "wall_thickness": WALL,
        "exterior_wall_thickness": EXTERIOR,
        "room_height": ROOM_HEIGHT,
        "slab_thickness": SLAB,
        "door": {"width": 0.9, "height": 2.1, "leaf": "open"},
        "materials": {"floor": "carpet_grey", "walls": "white_paint", "ceiling": "acoustic_ceiling",
                      "door": "door_oak"},
    }


def plan_materials():
    """The plan's `materials` object (every one of them is used by a floor with a reception)."""
    return {
        "white_paint": {"reflectance": 0.8},
        "acoustic_ceiling": {"reflectance": 0.85},
        "carpet_grey": {"rgb": [0.32, 0.32, 0.34]},
        "tile_grey": {"rgb": [0.55, 0.55, 0.55]},
        "tile_white": {"reflectance": 0.75},
        "concrete": {"rgb": [0.45, 0.44, 0.42]},
        "desk_laminate": {"rgb": [0.75, 0.72, 0.66]},
        "cabinet_grey": {"rgb": [0.62, 0.62, 0.62]},
        "fabric_blue": {"rgb": [0.2, 0.3, 0.45]},
        "door_oak": {"rgb": [0.55, 0.4, 0.26]},
        "entrance_glass_frame": {"reflectance": 0.3},
    }


def r(x):
    """Rounds to 0.1 mm so the file carries no floating-point noise."""
    v = round(x, 4)
    return 0.0 if v == 0 else v


def rect(x0, y0, x1, y1):
    return [[r(x0), r(y0)], [r(x1), r(y0)], [r(x1), r(y1)], [r(x0), r(y1)]]


def box(name, room, cx, cy, w, d, h, material=None, elevation=None, rotation=None):
    item = {"type": "box", "name": name, "room": room, "center": [r(cx), r(cy)],
            "size": [r(w), r(d), r(h)]}
    if rotation:
        item["rotation_deg"] = rotation
    if elevation:
        item["elevation"] = r(elevation)
    if material:
        item["material"] = material
    return item


def window(room, x, y, width, sill=0.85, height=1.65):
    return {"type": "window", "room": room, "at": [r(x), r(y)], "width": r(width),
            "sill": r(sill), "height": r(height)}


def band_room(name, kind, x0, y0, x1, y1):
    """A room of a band (rectangle x0..x1 by y0..y1) with the settings of its type."""
    room = {"name": name, "type": kind, "polygon": rect(x0, y0, x1, y1)}
    if kind == "conference":
        room["workplane_height"] = 0.72
    if kind == "reception":
        room["border"] = 0.5
    if kind == "sanitary":
        room["materials"] = {"floor": "tile_grey", "walls": "tile_white"}
    if kind == "stairs":
        room["materials"] = {"floor": "concrete"}
    return room


def band_door(corridor, name, kind, x0, x1, wall_y, south_band, office_number=0):
    """The door (a doorway for a reception) from a band room to its corridor, in the wall whose
    middle line is y = wall_y. Offices get a closed leaf when office_number is a multiple of 3."""
    cx = 0.5 * (x0 + x1)
    if kind == "reception":
        return {"type": "doorway", "rooms": [corridor, name], "at": [r(x1 - 1.4), r(wall_y)],
                "width": 1.8, "height": 2.2}
    door = {"type": "door", "rooms": [corridor, name]}
    if kind == "office":
        door["at"] = [r(x0 + 0.75 if south_band else x1 - 0.75), r(wall_y)]
        door["leaf"] = "closed" if office_number % 3 == 0 else "open"
    elif kind == "archive":
        door["at"] = [r(x0 + 1.8), r(wall_y)]
        door["leaf"] = "closed"
    else:
        door["at"] = [r(cx), r(wall_y)]
        door["width"] = 1.0
        door["leaf"] = "closed" if kind in ("sanitary", "stairs") else "open"
    return door


def band_windows(name, kind, x0, x1, out_y):
    """The windows of a band room in its exterior wall, whose middle line is y = out_y."""
    width = x1 - x0
    cx = 0.5 * (x0 + x1)
    if kind == "office":
        return [window(name, cx, out_y, width - 1.0)]
    if kind in ("conference", "reception"):
        if kind == "reception":
            centres = (x0 + 1.5, x0 + 6.0)  # the entrance is in between
        else:
            centres = (x0 + width / 4, x1 - width / 4)
        return [window(name, c, out_y, min(2.2, width / 2 - 0.6)) for c in centres]
    if kind == "rest_room":
        return [window(name, cx, out_y, 2.4)]
    if kind == "sanitary":
        return [window(name, cx, out_y, 0.9, sill=1.7, height=0.6)]
    if kind == "stairs":
        return [window(name, cx, out_y, 1.2, sill=0.9, height=1.6)]
    return []


def furnish(name, kind, x0, x1, y0, y1, south):
    """Furniture boxes of one room; `south` is True for the band whose windows face y = 0."""
    items = []
    cx = 0.5 * (x0 + x1)
    # Distances measured from the window wall (yw) towards the corridor wall (yc).
    yw, sign = (y0, 1) if south else (y1, -1)

    def at(depth):
        return yw + sign * depth

    if kind == "office":
        items.append(box(f"{name} desk", name, x0 + 0.45, at(1.6), 0.8, 1.6, 0.74, "desk_laminate"))
        items.append(box(f"{name} cabinet", name, x1 - 0.25, at(4.0), 0.45, 1.2, 1.2, "cabinet_grey"))
        items.append(box(f"{name} shelf", name, x1 - 0.2, at(1.6), 0.35, 1.6, 1.9, "cabinet_grey"))
    elif kind == "conference":
        items.append(box(f"{name} table", name, cx, at(2.6), min(3.6, x1 - x0 - 2.0), 1.2, 0.74,
                         "desk_laminate"))
        items.append(box(f"{name} sideboard", name, x0 + 0.25, at(2.6), 0.45, 1.8, 0.9, "cabinet_grey"))
    elif kind == "reception":
        items.append(box("Reception desk", name, x0 + 5.0, at(2.6), 2.4, 0.8, 1.1, "desk_laminate"))
        items.append(box("Waiting sofa", name, x0 + 1.4, at(4.6), 2.0, 0.8, 0.8, "fabric_blue"))
        items.append(box("Waiting table", name, x0 + 1.4, at(3.6), 0.9, 0.6, 0.45, "desk_laminate"))
    elif kind == "rest_room":
        items.append(box("Kitchenette", name, x1 - 0.3, at(2.7), 0.6, 3.0, 0.9, "cabinet_grey"))
        items.append(box("Kitchenette wall cupboards", name, x1 - 0.175, at(2.7), 0.35, 3.0, 0.7,
                         "cabinet_grey", elevation=1.45))
        items.append(box("Rest room table", name, x0 + 1.5, at(2.2), 1.8, 0.9, 0.74, "desk_laminate"))
    elif kind == "sanitary":
        items.append(box(f"{name} vanity", name, x0 + 0.3, at(3.6), 0.55, 1.6, 0.85, "tile_white"))
        for k in (1, 2):
            items.append(box(f"{name} cubicle wall {k}", name, x0 + 0.9 * k + 0.6, at(0.75),
                             0.05, 1.5, 2.0, "cabinet_grey"))
    elif kind == "stairs":
        items.append(box("Stair flight up", name, x0 + 0.75, at(2.2), 1.2, 3.0, 1.5, "concrete"))
        items.append(box("Stair flight down", name, x1 - 0.75, at(2.2), 1.2, 3.0, 0.2, "concrete"))
    elif kind == "archive":
        # Rows along the depth of the room; the middle ones leave the space in front of the door.
        for k, (offset, depth) in enumerate(((0.25, 4.6), (1.2, 4.0), (2.4, 4.0), (3.35, 4.6))):
            items.append(box(f"Archive shelving {k + 1}", name, x0 + offset, at(0.1 + depth / 2),
                             0.4, depth, 2.2, "cabinet_grey"))
    return items


def dump(value, indent=0, width=100):
    """JSON with short arrays and objects on one line, the rest indented by two spaces."""
    flat = json.dumps(value, separators=(", ", ": "))
    if not isinstance(value, (dict, list)) or len(flat) + indent <= width:
        return flat
    pad = " " * (indent + 2)
    if isinstance(value, dict):
        items = [f"{pad}{json.dumps(k)}: {dump(v, indent + 2, width)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + " " * indent + "}"
    items = [pad + dump(v, indent + 2, width) for v in value]
    return "[\n" + ",\n".join(items) + "\n" + " " * indent + "]"
