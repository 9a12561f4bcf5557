#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Generates data/office_floor/office_floor.plan.json, the office floor sample of luxplan.

One storey of an office building: a central corridor with a band of rooms on each side
(cellular offices, two meeting rooms, reception, toilets, stairs, archive, rest room), doors from
every room to the corridor, windows in the exterior walls and furniture boxes. The output is
deterministic: running the script again gives the same bytes. Python 3 standard library only.

    python3 tools/make_office_floor.py [--output PATH] [--south-offices N] [--north-offices N]

The office counts make floors of other sizes (the sample has 10 and 7), e.g. for measuring how
the transport operator grows with the floor.
"""

import argparse
import json
import pathlib

WALL = 0.12           # interior walls, m
EXTERIOR = 0.35       # exterior walls, m
ROOM_HEIGHT = 2.8     # clear height, m
BAND_DEPTH = 5.4      # depth of the room bands, m
CORRIDOR_WIDTH = 1.8  # m

# Rooms of each band from west to east: (name, type, clear width in m). The last room of the
# north band is stretched so that both bands end at the same x.
def bands(south_offices=10, north_offices=7):
    south = ([("Reception", "reception", 7.2)]
             + [(f"Office S{i:02d}", "office", 3.0) for i in range(1, south_offices + 1)]
             + [("Meeting room 1", "conference", 6.0)])
    west = min(3, north_offices)
    north = ([("Meeting room 2", "conference", 5.4)]
             + [(f"Office N{i:02d}", "office", 3.0) for i in range(1, west + 1)]
             + [("Rest room", "rest_room", 4.2),
                ("Toilets women", "sanitary", 2.7),
                ("Toilets men", "sanitary", 2.7),
                ("Stairs", "stairs", 3.3),
                ("Archive", "archive", 3.6)]
             + [(f"Office N{i:02d}", "office", 3.0) for i in range(west + 1, north_offices + 1)])
    return south, north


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


def layout_band(rooms, x_end=None):
    """Returns [(name, type, x0, x1)] placing the rooms side by side, WALL apart."""
    placed, x = [], 0.0
    for i, (name, kind, width) in enumerate(rooms):
        if x_end is not None and i == len(rooms) - 1:
            width = x_end - x
        placed.append((name, kind, x, x + width))
        x += width + WALL
    return placed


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


def build(south_offices=10, north_offices=7):
    south_rooms, north_rooms = bands(south_offices, north_offices)
    south = layout_band(south_rooms)
    x_end = south[-1][3]
    north = layout_band(north_rooms, x_end)
    if north[-1][3] - north[-1][2] < 2.0:
        raise SystemExit("the north band is longer than the south band: give fewer north offices")
    s0, s1 = 0.0, BAND_DEPTH
    c0, c1 = s1 + WALL, s1 + WALL + CORRIDOR_WIDTH
    n0, n1 = c1 + WALL, c1 + WALL + BAND_DEPTH

    rooms = [{"name": "Corridor", "type": "corridor", "polygon": rect(0, c0, x_end, c1)}]
    openings, furniture = [], []
    office_count = 0
    for band, (y0, y1, south_band) in ((south, (s0, s1, True)), (north, (n0, n1, False))):
        wall_y = y1 + WALL / 2 if south_band else y0 - WALL / 2          # wall to the corridor
        out_y = y0 - EXTERIOR / 2 if south_band else y1 + EXTERIOR / 2  # exterior wall
        for name, kind, x0, x1 in band:
            room = {"name": name, "type": kind, "polygon": rect(x0, y0, x1, y1)}
            if kind == "conference":
                room["workplane_height"] = 0.72
            if kind == "reception":
                room["border"] = 0.5
            if kind == "sanitary":
                room["materials"] = {"floor": "tile_grey", "walls": "tile_white"}
            if kind == "stairs":
                room["materials"] = {"floor": "concrete"}
            rooms.append(room)
            width = x1 - x0
            cx = 0.5 * (x0 + x1)
            # Door to the corridor.
            if kind == "reception":
                openings.append({"type": "doorway", "rooms": ["Corridor", name], "at": [r(x1 - 1.4), r(wall_y)],
                                 "width": 1.8, "height": 2.2})
            else:
                door = {"type": "door", "rooms": ["Corridor", name]}
                if kind == "office":
                    door["at"] = [r(x0 + 0.75 if south_band else x1 - 0.75), r(wall_y)]
                    office_count += 1
                    door["leaf"] = "closed" if office_count % 3 == 0 else "open"
                elif kind == "archive":
                    door["at"] = [r(x0 + 1.8), r(wall_y)]
                    door["leaf"] = "closed"
                else:
                    door["at"] = [r(cx), r(wall_y)]
                    door["width"] = 1.0
                    door["leaf"] = "closed" if kind in ("sanitary", "stairs") else "open"
                openings.append(door)
            # Windows in the exterior wall.
            if kind == "office":
                openings.append(window(name, cx, out_y, width - 1.0))
            elif kind in ("conference", "reception"):
                if kind == "reception":
                    centres = (x0 + 1.5, x0 + 6.0)  # the entrance is in between
                else:
                    centres = (x0 + width / 4, x1 - width / 4)
                for c in centres:
                    openings.append(window(name, c, out_y, min(2.2, width / 2 - 0.6)))
            elif kind == "rest_room":
                openings.append(window(name, cx, out_y, 2.4))
            elif kind == "sanitary":
                openings.append(window(name, cx, out_y, 0.9, sill=1.7, height=0.6))
            elif kind == "stairs":
                openings.append(window(name, cx, out_y, 1.2, sill=0.9, height=1.6))
            # Windows in the end walls of the building.
            mid_y = 0.5 * (y0 + y1)
            if x0 == 0.0:
                openings.append(window(name, -EXTERIOR / 2, mid_y, 1.8))
            if abs(x1 - x_end) < 1e-9:
                openings.append(window(name, x_end + EXTERIOR / 2, mid_y, 1.8))
            furniture += furnish(name, kind, x0, x1, y0, y1, south_band)

    # Entrance into the reception and the windows at the ends of the corridor.
    openings.append({"type": "door", "room": "Reception", "at": [3.75, r(-EXTERIOR / 2)], "width": 1.8,
                     "height": 2.2, "leaf": "closed", "material": "entrance_glass_frame"})
    mid_c = 0.5 * (c0 + c1)
    openings.append(window("Corridor", -EXTERIOR / 2, mid_c, 1.2, sill=0.9, height=1.6))
    openings.append(window("Corridor", x_end + EXTERIOR / 2, mid_c, 1.2, sill=0.9, height=1.6))

    return {
        "format": "luxplan-plan",
        "version": 1,
        "name": "Office floor (generated by tools/make_office_floor.py)",
        "unit": "m",
        "defaults": {
            "wall_thickness": WALL,
            "exterior_wall_thickness": EXTERIOR,
            "room_height": ROOM_HEIGHT,
            "slab_thickness": 0.35,
            "door": {"width": 0.9, "height": 2.1, "leaf": "open"},
            "materials": {"floor": "carpet_grey", "walls": "white_paint", "ceiling": "acoustic_ceiling",
                          "door": "door_oak"},
        },
        "materials": {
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
        },
        "storeys": [{
            "name": "Level 1",
            "elevation": 0.0,
            "height": 3.3,
            "rooms": rooms,
            "openings": openings,
            "furniture": furniture,
        }],
    }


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


# Targets (lx) of the requirement rows the room types map to, for sizing the sample layout.
TARGETS = {"office": 500, "conference": 500, "reception": 300, "archive": 200, "corridor": 100,
           "stairs": 100, "rest_room": 100, "sanitary": 200}
LINEAR = {"office", "conference", "reception", "archive"}


def layout(plan):
    """A uniform array per room, as practitioners lay it out, sized by the lumen method
    (flux = E A / (UF MF)) with MF 0.8 and the direct-light utilisation factor UF of each
    luminaire on these rooms' calculation areas. Linear LED luminaires (sample_01.ldt, rescaled)
    in work rooms, round downlights (round_opening_with_height.ies, rescaled) elsewhere."""
    luminaires = []
    storey = plan["storeys"][0]
    ceiling = storey.get("elevation", 0.0) + plan["defaults"]["room_height"] - 0.03
    for room in storey["rooms"]:
        xs = [p[0] for p in room["polygon"]]
        ys = [p[1] for p in room["polygon"]]
        x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
        spacing = 1.8 if room["type"] in LINEAR else 2.0
        nx = max(1, round((x1 - x0) / spacing))
        ny = max(1, round((y1 - y0) / spacing))
        area = (x1 - x0) * (y1 - y0)
        utilisation = 1.0 if room["type"] in LINEAR else 0.8
        flux = TARGETS[room["type"]] * 1.1 * area / (utilisation * 0.8) / (nx * ny)
        for i in range(nx):
            for j in range(ny):
                entry = {"id": f"{room['name']}/{i * ny + j + 1}",
                         "position": [r(x0 + (i + 0.5) * (x1 - x0) / nx),
                                      r(y0 + (j + 0.5) * (y1 - y0) / ny), r(ceiling)]}
                if room["type"] in LINEAR:
                    entry["photometry"] = "../photometry/sample_01.ldt"
                    # C0 of the linear luminaire runs across it; spin it along the room's long side.
                    entry["spin_deg"] = 90 if (y1 - y0) > (x1 - x0) else 0
                else:
                    entry["photometry"] = "../photometry/round_opening_with_height.ies"
                entry["flux_lm"] = float(round(flux))
                luminaires.append(entry)
    return {"format": "luxplan-luminaires", "luminaires": luminaires}


def main():
    root = pathlib.Path(__file__).resolve().parent.parent
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=pathlib.Path,
                        default=root / "data" / "office_floor" / "office_floor.plan.json")
    parser.add_argument("--south-offices", type=int, default=10, help="cellular offices in the south band")
    parser.add_argument("--north-offices", type=int, default=7, help="cellular offices in the north band")
    args = parser.parse_args()
    args.output.parent.mkdir(parents=True, exist_ok=True)
    plan = build(args.south_offices, args.north_offices)
    args.output.write_text(dump(plan) + "\n", encoding="utf-8")
    print(f"wrote {args.output}")
    stem = args.output.name.removesuffix(".plan.json")
    luminaires = args.output.with_name(stem + ".luminaires.json")
    luminaires.write_text(dump(layout(plan)) + "\n", encoding="utf-8")
    print(f"wrote {luminaires}")
    project = args.output.with_name(stem + ".luxplan.json")
    project.write_text(dump({"format": "luxplan-project", "version": 1, "name": "Office floor",
                             "geometry": {"file": args.output.name},
                             "luminaires": luminaires.name,
                             "settings": {"maintenance_factor": 0.8, "grid_rule": "EN12464-1:2021"}})
                       + "\n", encoding="utf-8")
    print(f"wrote {project}")


if __name__ == "__main__":
    main()
