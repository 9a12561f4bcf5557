#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Generates a multi-storey office building as a luxplan floor plan (*.plan.json).

    python3 tools/make_office_building.py --output PATH [--storeys S]
                                          [--rooms N | --rooms-per-storey R] [--open-plan-areas A,B,...]

    # 3 storeys of 33 rooms each, given directly to `luxplan design` (no project file needed):
    python3 tools/make_office_building.py --storeys 3 --rooms 100 --output /tmp/b/building.plan.json
    build/release/src/cli/luxplan design /tmp/b/building.plan.json --lights auto \\
        --photometry data/photometry/sample_01.ldt --out /tmp/b/layout.json

`--rooms N` is the target for the whole building: every storey gets round(N / S) rooms (half up),
so the building has S * round(N / S) rooms, which can differ from N by up to S / 2.
`--rooms-per-storey R` gives the count per storey instead (default 33). At least 8 rooms a storey.

Every storey has the same footprint and the same layout (only the room names differ, and the
ground floor has a reception with the entrance where the upper storeys have a meeting room), so
stairs, toilets and walls stack. A storey is a bar 12.84 m deep along x: wings and open-plan
offices side by side, WALL (0.12 m) apart.

- A wing is a corridor (1.8 m) between two bands of rooms 5.4 m deep (the section of
  tools/make_office_floor.py): cellular offices (3.0 m, every fourth a 4.2 m double office), a
  meeting room (the first wing: the reception on the ground floor, a 7.2 m meeting room above),
  and in every fourth wing from the first a core: stairs, toilets women and men, a rest room and
  an archive. A wing holds at most 18 band rooms, so no corridor touches more than 20 rooms
  (its bands and the two blocks beside it); a storey has as many wings as that needs, and at
  least one fewer than its open-plan offices.
- Open-plan offices (type `office`) take the full depth of the bar, one per 15 rooms of the
  storey (rounded half up, at least one), 100 to 600 m^2: 300, 500, 150, 600, 250, 400, 100, 550,
  200, 450, 350 m^2 in turn, or the --open-plan-areas given (widths in 0.1 m steps). Desk islands,
  shelves and cabinets stand either side of an aisle on the corridors' line. They sit between
  wings and at the east end (and at the west end when there are more of them than wings), so the
  corridor of a wing opens into them through a doorway.
- Adjacent wings' corridors are separate rooms joined by a doorway; every band room has a door to
  its corridor, every open-plan office a doorway to each corridor beside it.
- Windows in every exterior wall (the long sides and the two ends); the reception has the entrance.
- Storey i (from 1) is "Level i" at elevation (i - 1) * 3.15 m (clear height 2.8 m + 0.35 m slab).
  Room names carry the storey: "Office 2.S05" (the fifth office of the south band of storey 2),
  "Corridor 2.1", "Open-plan office 2.1", "Stairs 2.1", "Toilets women 2.1", "Meeting room 2.3".

The room types are rows of data/requirements/en12464-1.json: office, conference, reception,
corridor, stairs, sanitary, rest_room, archive. Materials, dimensions and the furniture of the
cellular rooms come from tools/office_plan.py, which tools/make_office_floor.py shares. The output
is deterministic: the same arguments give the same bytes. Python 3 standard library only.
The script prints a summary (rooms, storeys, floor area, open-plan sizes) on stdout.

Note for `design`: its candidate cells are, by default, the longest side of the model's bounding
box / 64 (--resolution 64): 1.6 m for a storey of 25 rooms (a 104 m bar), 1.8 m for 33 rooms, and
22 m for 400 rooms on one storey. Give `--spacing M` to `design` for a density that does not
depend on the length of the bar.
"""

import argparse
import math
import pathlib
import sys

from office_plan import (BAND_DEPTH, CORRIDOR_WIDTH, EXTERIOR, ROOM_HEIGHT, SLAB, WALL, band_door,
                         band_room, band_windows, box, dump, furnish, plan_defaults, plan_materials, r,
                         rect, window)

STOREY_HEIGHT = ROOM_HEIGHT + SLAB                   # floor to floor, m
S0, S1 = 0.0, BAND_DEPTH                             # south band
C0, C1 = S1 + WALL, S1 + WALL + CORRIDOR_WIDTH       # corridor
N0, N1 = C1 + WALL, C1 + WALL + BAND_DEPTH           # north band
DEPTH = N1                                           # depth of the bar: 12.84 m
MID_C = 0.5 * (C0 + C1)

MIN_ROOMS_PER_STOREY = 8
MAX_BAND_ROOMS = 18        # band rooms per wing: its corridor touches these and two neighbours
ROOMS_PER_OPEN_PLAN = 15
CORE_EVERY = 4             # a core (stairs, toilets, rest room, archive) in wings 0, 4, 8, ...
OPEN_PLAN_AREAS = (300, 500, 150, 600, 250, 400, 100, 550, 200, 450, 350)  # m^2, in turn
OFFICE_WIDTH, DOUBLE_OFFICE_WIDTH = 3.0, 4.2
PASSAGE_WIDTH = 1.5        # doorways between corridors and into open-plan offices


def half_up(x):
    """Rounds half up (Python's round() rounds half to even)."""
    return int(math.floor(x + 0.5))


def open_plan_width(k, areas=OPEN_PLAN_AREAS):
    """Clear width (x) of the k-th open-plan office of a storey, 0.1 m steps, area in 100..600 m^2."""
    width = round(areas[k % len(areas)] / DEPTH, 1)
    while width * DEPTH < 100.0:
        width = round(width + 0.1, 1)
    while width * DEPTH > 600.0:
        width = round(width - 0.1, 1)
    return width


def composition(rooms_per_storey):
    """The blocks of one storey from west to east: ("wing", band rooms) and ("open", index)."""
    n = rooms_per_storey
    if n < MIN_ROOMS_PER_STOREY:
        raise SystemExit(f"make_office_building.py: a storey needs at least {MIN_ROOMS_PER_STOREY} rooms "
                         f"(corridor, stairs, two toilets, an open-plan office and a few more); got {n}")
    opens = max(1, half_up(n / ROOMS_PER_OPEN_PLAN))
    wings = max(1, opens - 1)
    while math.ceil((n - opens - wings) / MAX_BAND_ROOMS) > wings:
        wings += 1
    band_rooms = n - opens - wings
    per_wing = [band_rooms // wings + (1 if w < band_rooms % wings else 0) for w in range(wings)]
    # Slots: 0 before the first wing, i between wing i-1 and wing i, `wings` after the last one.
    if opens <= wings:
        slots = {(k + 1) * wings // opens for k in range(opens)}
    else:
        slots = set(range(wings + 1))
    blocks, k = [], 0
    for slot in range(wings + 1):
        if slot in slots:
            blocks.append(("open", k))
            k += 1
        if slot < wings:
            blocks.append(("wing", per_wing[slot]))
    return blocks


def band_length(rooms):
    return sum(width for _, _, width in rooms) + WALL * max(0, len(rooms) - 1)


def wing_bands(storey, wing, band_rooms, counters):
    """The south and north bands of a wing, west to east: [(name, type, width)].

    `counters` carries the storey's running numbers of offices, meeting rooms and cores."""
    ground = storey == 1
    core = wing % CORE_EVERY == 0
    k = wing // CORE_EVERY + 1
    # Rooms other than offices, in order of priority: (band, name, type, width).
    extras = []
    if core:
        extras += [("north", f"Stairs {storey}.{k}", "stairs", 3.3),
                   ("north", f"Toilets women {storey}.{k}", "sanitary", 2.7),
                   ("north", f"Toilets men {storey}.{k}", "sanitary", 2.7)]
    if wing == 0 and ground:
        extras.append(("south", "Reception", "reception", 7.2))
    else:
        counters["meeting"] += 1
        extras.append(("south", f"Meeting room {storey}.{counters['meeting']}", "conference",
                       7.2 if wing == 0 else 6.0))
    if core:
        extras += [("north", f"Rest room {storey}.{k}", "rest_room", 4.2),
                   ("south_end", f"Archive {storey}.{k}", "archive", 3.6)]
    if core and band_rooms < 4:
        raise SystemExit(f"make_office_building.py: wing {wing + 1} of storey {storey} has {band_rooms} band "
                         "rooms, too few for its core")
    extras = extras[:band_rooms]
    south = [(n, t, w) for b, n, t, w in extras if b == "south"]
    south_end = [(n, t, w) for b, n, t, w in extras if b == "south_end"]
    north = [(n, t, w) for b, n, t, w in extras if b == "north"]
    # Offices go to the shorter band; names are given west to east once both bands are known.
    offices = {"south": [], "north": []}
    for _ in range(band_rooms - len(extras)):
        counters["office"] += 1
        width = DOUBLE_OFFICE_WIDTH if counters["office"] % 4 == 0 else OFFICE_WIDTH
        length_s = band_length(south + offices["south"] + south_end)
        length_n = band_length(north + offices["north"])
        band = "south" if length_s <= length_n else "north"
        offices[band].append((None, "office", width))
    named = {}
    for band, letter in (("south", "S"), ("north", "N")):
        named[band] = []
        for _, kind, width in offices[band]:
            counters[letter] += 1
            named[band].append((f"Office {storey}.{letter}{counters[letter]:02d}", kind, width))
    south = south + named["south"] + south_end
    north = north + named["north"]
    # Stretch the shorter band to the length of the longer: its offices share the difference, or,
    # without offices, its last room takes it.
    length = max(band_length(south), band_length(north))
    bands = []
    for band in (south, north):
        if not band:
            raise SystemExit(f"make_office_building.py: wing {wing + 1} of storey {storey} has an empty band")
        widened = [i for i, (_, kind, _) in enumerate(band) if kind == "office"] or [len(band) - 1]
        extra = (length - band_length(band)) / len(widened)
        bands.append([(n, t, w + extra if i in widened else w) for i, (n, t, w) in enumerate(band)])
    return bands[0], bands[1], length


def open_plan_furniture(name, x0, x1):
    """Desk islands (four desks back to back), a shelf and every other island a cabinet, in a row
    either side of the aisle that continues the corridors (y C0..C1)."""
    items = []
    width = x1 - x0
    islands = max(1, int((width - 1.2) // 4.4))
    for i in range(islands):
        cx = x0 + (i + 0.5) * width / islands
        for side, y_desk, y_shelf in (("S", 2.6, C0 - 0.9), ("N", DEPTH - 2.6, C1 + 0.9)):
            items.append(box(f"{name} desks {side}{i + 1}", name, cx, y_desk, 3.2, 1.6, 0.74,
                             "desk_laminate"))
            items.append(box(f"{name} shelf {side}{i + 1}", name, cx - 0.8, y_shelf, 1.6, 0.4, 1.1,
                             "cabinet_grey"))
            if i % 2 == 0:
                items.append(box(f"{name} cabinet {side}{i + 1}", name, cx + 0.8, y_shelf, 1.2, 0.45, 1.2,
                                 "cabinet_grey"))
    return items


def build_storey(storey, blocks, areas=OPEN_PLAN_AREAS):
    """Rooms, openings and furniture of storey `storey` (1-based)."""
    rooms, openings, furniture = [], [], []
    counters = {"office": 0, "meeting": 0, "door": 0, "S": 0, "N": 0}
    placed = []      # (kind, room joined to the neighbours, x0, x1)
    band_rooms = {}  # corridor: [(band room, x0, x1, y0, y1)]
    x = 0.0
    wing = 0
    for kind, value in blocks:
        if kind == "open":
            name = f"Open-plan office {storey}.{value + 1}"
            x1 = x + open_plan_width(value, areas)
            rooms.append({"name": name, "type": "office", "polygon": rect(x, S0, x1, DEPTH)})
            furniture += open_plan_furniture(name, x, x1)
            placed.append(("open", name, x, x1))
        else:
            corridor = f"Corridor {storey}.{wing + 1}"
            south, north, length = wing_bands(storey, wing, value, counters)
            x1 = x + length
            rooms.append({"name": corridor, "type": "corridor", "polygon": rect(x, C0, x1, C1)})
            band_rooms[corridor] = []
            for band, (y0, y1, south_band) in ((south, (S0, S1, True)), (north, (N0, N1, False))):
                wall_y = y1 + WALL / 2 if south_band else y0 - WALL / 2          # wall to the corridor
                out_y = y0 - EXTERIOR / 2 if south_band else y1 + EXTERIOR / 2  # exterior wall
                bx = x
                for i, (name, room_kind, width) in enumerate(band):
                    bx1 = x1 if i == len(band) - 1 else bx + width
                    rooms.append(band_room(name, room_kind, bx, y0, bx1, y1))
                    band_rooms[corridor].append((name, bx, bx1, y0, y1))
                    if room_kind == "office":
                        counters["door"] += 1
                    openings.append(band_door(corridor, name, room_kind, bx, bx1, wall_y, south_band,
                                              counters["door"]))
                    openings += band_windows(name, room_kind, bx, bx1, out_y)
                    if room_kind == "reception":
                        openings.append({"type": "door", "room": name, "at": [r(bx + 3.75), r(-EXTERIOR / 2)],
                                         "width": 1.8, "height": 2.2, "leaf": "closed",
                                         "material": "entrance_glass_frame"})
                    items = furnish(name, room_kind, bx, bx1, y0, y1, south_band)
                    if room_kind == "office" and bx1 - bx >= 4.0:
                        yw, sign = (y0, 1) if south_band else (y1, -1)
                        items.append(box(f"{name} desk 2", name, bx + 1.85, yw + sign * 1.6, 0.8, 1.6, 0.74,
                                         "desk_laminate"))
                    for item in items:
                        if not item["name"].startswith(name):
                            item["name"] = f"{name} {item['name']}"
                    furniture += items
                    bx = bx1 + WALL
            placed.append(("wing", corridor, x, x1))
            wing += 1
        x = x1 + WALL
    x_end = placed[-1][3]

    # Passages between neighbouring blocks: corridor to corridor, corridor to open-plan office.
    for (_, a, _, a1), (_, b, _, _) in zip(placed, placed[1:]):
        openings.append({"type": "doorway", "rooms": [a, b], "at": [r(a1 + WALL / 2), r(MID_C)],
                         "width": PASSAGE_WIDTH})

    # Windows in the end walls of the bar (x = 0 and x = x_end): the block at each end, and in a
    # wing its corridor and the band rooms at that end.
    for (kind, name, x0, x1), xe in ((placed[0], -EXTERIOR / 2), (placed[-1], x_end + EXTERIOR / 2)):
        if kind == "open":
            for j in range(3):
                openings.append(window(name, xe, DEPTH * (j + 0.5) / 3, 1.8))
            continue
        openings.append(window(name, xe, MID_C, 1.2, sill=0.9, height=1.6))
        for room_name, bx0, bx1, y0, y1 in band_rooms[name]:
            if (bx0 == x0) if xe < 0 else (bx1 == x1):
                openings.append(window(room_name, xe, 0.5 * (y0 + y1), 1.8))
    # Windows of the open-plan offices in the long sides, about one every 2.7 m.
    for kind, name, x0, x1 in placed:
        if kind != "open":
            continue
        count = max(1, int((x1 - x0 - 0.6) // 2.7))
        pitch = (x1 - x0) / count
        for out_y in (-EXTERIOR / 2, DEPTH + EXTERIOR / 2):
            for j in range(count):
                openings.append(window(name, x0 + (j + 0.5) * pitch, out_y, min(1.8, pitch - 0.4)))
    return rooms, openings, furniture, x_end


def build(storeys, rooms_per_storey, open_plan_areas=OPEN_PLAN_AREAS):
    """The plan of a building of `storeys` storeys of `rooms_per_storey` rooms each, and a summary.
    `open_plan_areas` (m^2, each 100..600) are the open-plan offices' areas, in turn."""
    if storeys < 1:
        raise SystemExit("make_office_building.py: --storeys must be at least 1")
    blocks = composition(rooms_per_storey)
    plan_storeys = []
    for s in range(1, storeys + 1):
        rooms, openings, furniture, x_end = build_storey(s, blocks, open_plan_areas)
        assert len(rooms) == rooms_per_storey, (len(rooms), rooms_per_storey)
        plan_storeys.append({"name": f"Level {s}", "elevation": r((s - 1) * STOREY_HEIGHT),
                             "height": r(STOREY_HEIGHT), "rooms": rooms, "openings": openings,
                             "furniture": furniture})
    first = plan_storeys[0]["rooms"]

    def area(room):
        xs = [p[0] for p in room["polygon"]]
        ys = [p[1] for p in room["polygon"]]
        return (max(xs) - min(xs)) * (max(ys) - min(ys))

    open_areas = [round(area(room), 1) for room in first if room["name"].startswith("Open-plan")]
    summary = {
        "storeys": storeys,
        "rooms_per_storey": rooms_per_storey,
        "rooms": storeys * rooms_per_storey,
        "wings_per_storey": sum(1 for kind, _ in blocks if kind == "wing"),
        "open_plan_per_storey": len(open_areas),
        "open_plan_m2": open_areas,
        "floor_area_per_storey_m2": round(sum(area(room) for room in first), 1),
        "floor_area_m2": round(storeys * sum(area(room) for room in first), 1),
        "length_m": r(x_end + 2 * EXTERIOR),
        "depth_m": r(DEPTH + 2 * EXTERIOR),
        "furniture": sum(len(s["furniture"]) for s in plan_storeys),
    }
    plan = {
        "format": "luxplan-plan",
        "version": 1,
        "name": f"Office building, {storeys} x {rooms_per_storey} rooms "
                "(generated by tools/make_office_building.py)",
        "description": describe(summary),
        "unit": "m",
        "defaults": plan_defaults(),
        "materials": plan_materials(),
        "storeys": plan_storeys,
    }
    return plan, summary


def describe(summary):
    """One line: rooms, storeys, floor area, corridors and open-plan offices."""
    storeys = f"{summary['storeys']} storey" + ("s" if summary["storeys"] != 1 else "")
    return (f"{summary['rooms']} rooms ({storeys} of {summary['rooms_per_storey']}), "
            f"{summary['floor_area_m2']:g} m2 clear floor area; per storey {summary['wings_per_storey']} "
            f"corridors and open-plan offices of {', '.join(f'{a:g}' for a in summary['open_plan_m2'])} m2; "
            f"bar {summary['length_m']:g} x {summary['depth_m']:g} m")


def parse_areas(text):
    """--open-plan-areas: comma-separated m^2, each 100 to 600."""
    try:
        areas = tuple(float(a) for a in text.split(",") if a.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a comma-separated list of areas in m2")
    if not areas or any(not 100 <= a <= 600 for a in areas):
        raise argparse.ArgumentTypeError(f"{text!r}: give areas from 100 to 600 m2, e.g. 150,300")
    return areas


def rooms_per_storey_of(storeys, rooms=None, rooms_per_storey=None):
    """Rooms per storey from the options: --rooms N spreads N over the storeys (half up)."""
    if rooms is not None:
        if rooms < 1:
            raise SystemExit("make_office_building.py: --rooms must be positive")
        return half_up(rooms / storeys)
    return 33 if rooms_per_storey is None else rooms_per_storey


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     epilog="The head of this file describes the layout.")
    parser.add_argument("--output", type=pathlib.Path, required=True, help="the .plan.json to write")
    parser.add_argument("--storeys", type=int, default=1, help="number of storeys (default 1)")
    count = parser.add_mutually_exclusive_group()
    count.add_argument("--rooms", type=int,
                       help="rooms in the whole building (each storey gets round(N / S), half up)")
    count.add_argument("--rooms-per-storey", type=int, help="rooms per storey (default 33)")
    parser.add_argument("--open-plan-areas", type=parse_areas, default=OPEN_PLAN_AREAS,
                        help="areas of the open-plan offices in m2, used in turn (default "
                             + ",".join(str(a) for a in OPEN_PLAN_AREAS) + ")")
    args = parser.parse_args(argv)
    if args.storeys < 1:
        parser.error("--storeys must be at least 1")
    per_storey = rooms_per_storey_of(args.storeys, args.rooms, args.rooms_per_storey)
    if per_storey < MIN_ROOMS_PER_STOREY:
        given = (f"--rooms {args.rooms} over {args.storeys} storeys gives {per_storey}" if args.rooms is not None
                 else f"--rooms-per-storey {per_storey}")
        parser.error(f"{given} rooms per storey; a storey needs at least {MIN_ROOMS_PER_STOREY} (corridor, "
                     "stairs, two toilets, an open-plan office and a few more)")
    plan, summary = build(args.storeys, per_storey, args.open_plan_areas)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(dump(plan) + "\n", encoding="utf-8")
    print(f"wrote {args.output}: {describe(summary)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
