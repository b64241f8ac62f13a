"""Parses the PVD collections and VTU files of a run folder with an XML parser and checks
that each holds the point arrays named in docs/user-guide.md with one value per point.
Usage: /usr/bin/python3 check_vtk.py RUN_DIR. Exit 0 if all is well, 1 with a message."""

import os
import sys
import xml.etree.ElementTree as ET

ARRAYS = ("h", "p", "p_contact", "p_total", "cavitated")


def check_vtu(path):
    root = ET.parse(path).getroot()
    assert root.get("type") == "UnstructuredGrid", f"{path}: not an UnstructuredGrid"
    piece = root.find("UnstructuredGrid/Piece")
    n_points = int(piece.get("NumberOfPoints"))
    n_cells = int(piece.get("NumberOfCells"))
    assert n_points > 0 and n_cells > 0, f"{path}: empty"
    arrays = {a.get("Name"): a for a in piece.find("PointData").findall("DataArray")}
    for name in ARRAYS:
        assert name in arrays, f"{path}: no point array '{name}'"
        values = arrays[name].text.split()
        assert len(values) == n_points, f"{path}: '{name}' has {len(values)} values, {n_points} points"
        [float(v) for v in values]
    coords = piece.find("Points/DataArray").text.split()
    assert len(coords) == 3 * n_points, f"{path}: {len(coords)} coordinates for {n_points} points"
    conn = piece.find("Cells/DataArray[@Name='connectivity']").text.split()
    assert max(int(c) for c in conn) < n_points, f"{path}: connectivity beyond the points"
    return n_points


def main(run_dir):
    snap = os.path.join(run_dir, "snapshots")
    for pvd in ("film_unwrapped.pvd", "film_wrapped.pvd"):
        root = ET.parse(os.path.join(snap, pvd)).getroot()
        assert root.get("type") == "Collection", f"{pvd}: not a Collection"
        sets = root.findall("Collection/DataSet")
        assert len(sets) >= 5, f"{pvd}: {len(sets)} data sets, expected the 5 snapshot angles"
        steps = [float(d.get("timestep")) for d in sets]
        assert steps == sorted(steps), f"{pvd}: time steps not increasing"
        for d in sets:
            check_vtu(os.path.join(snap, d.get("file")))
    check_vtu(os.path.join(snap, "film_min_moft_unwrapped.vtu"))
    check_vtu(os.path.join(snap, "film_min_moft_wrapped.vtu"))


if __name__ == "__main__":
    try:
        main(sys.argv[1])
    except (AssertionError, ET.ParseError, OSError, ValueError, AttributeError) as e:
        print(f"check_vtk: {e}", file=sys.stderr)
        sys.exit(1)
