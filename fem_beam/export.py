"""Mode shapes and deflected shapes as VTU files (meshio) that ParaView opens."""

from __future__ import annotations

import os
import secrets
from pathlib import Path
from xml.sax.saxutils import escape

import meshio
import numpy as np

__all__ = ["write_shapes_vtu", "read_shapes_vtu", "read_field_data_vtu"]


def write_shapes_vtu(path: str | os.PathLike, node_x_m: np.ndarray, hub_radius_m: float,
                     plane: str, shapes: dict[str, np.ndarray],
                     axial: dict[str, np.ndarray] | None = None,
                     field_data: dict[str, float] | None = None) -> Path:
    """Write the beam as a polyline with one displacement point field per shape.

    Points lie on the x axis at their distance from the spin axis (r0 + x); each field is a
    displacement vector along y (in-plane bending) or z (out of plane), so ParaView's
    "Warp By Vector" shows the shape. The file is written next to its destination and moved
    into place, so a failed write leaves no partial file.

    Parameters
    ----------
    path : path-like
        Destination ``.vtu`` file.
    node_x_m : ndarray
        Node positions from the root (m), shape (N,).
    hub_radius_m : float
        Root's distance from the spin axis (m).
    plane : {"in", "out"}
        Bending plane, which sets the displacement direction.
    shapes : dict of str to ndarray
        Name → nodal transverse displacement (m), each shape (N,).
    axial : dict of str to ndarray, optional
        Name → nodal axial displacement (m), the x component of the same-named field (full
        model).
    field_data : dict of str to float, optional
        Name → one number stored with the grid (VTK ``FieldData``, which ParaView shows in
        its information panel): the shapes' error estimates. Finite numbers only.

    Returns
    -------
    Path
        The written file.
    """
    path = Path(path)
    n = node_x_m.size
    points = np.zeros((n, 3))
    points[:, 0] = hub_radius_m + node_x_m
    cells = [("line", np.column_stack([np.arange(n - 1), np.arange(1, n)]))]
    axis = 1 if plane == "in" else 2
    point_data = {}
    for name, values in shapes.items():
        vector = np.zeros((n, 3))
        vector[:, axis] = values
        if axial is not None and name in axial:
            vector[:, 0] = axial[name]
        point_data[name] = vector
    field_data = dict(field_data or {})
    for name, value in field_data.items():
        if not np.isfinite(value):
            raise ValueError(f"field data {name!r} must be a finite number, got {value!r}")
    mesh = meshio.Mesh(points, cells, point_data=point_data)
    directory = path.parent if str(path.parent) else Path(".")
    if not directory.is_dir():
        raise ValueError(f"output folder {str(directory)!r} does not exist")
    # a temporary sibling made like a plain open() would (0o666 less the umask), renamed in
    tmp = directory / f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.vtu"
    os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    try:
        meshio.write(tmp, mesh, file_format="vtu")
        if field_data:
            _add_field_data(tmp, field_data)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return path


def read_shapes_vtu(path: str | os.PathLike) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Read back point positions (N, 3) and the displacement fields written above."""
    mesh = meshio.read(path)
    return mesh.points, dict(mesh.point_data)


def _add_field_data(path: Path, values: dict[str, float]) -> None:
    """Insert a ``FieldData`` block into a VTU file meshio wrote.

    meshio 5 reads a grid's ``FieldData`` but does not write it; the block is plain XML
    (ASCII doubles, written with 17 digits so they read back exactly) placed first inside
    ``UnstructuredGrid``, where VTK and meshio's reader look for it.
    """
    text = path.read_text()
    arrays = "".join(
        f'<DataArray type="Float64" Name="{escape(name, {chr(34): "&quot;"})}" '
        f'NumberOfTuples="1" format="ascii">{float(value):.17g}</DataArray>\n'
        for name, value in values.items())
    marker = "<UnstructuredGrid>"
    head, found, tail = text.partition(marker)
    if not found:
        raise RuntimeError(f"{path} has no {marker} element to hold the field data")
    path.write_text(f"{head}{marker}\n<FieldData>\n{arrays}</FieldData>{tail}")


def read_field_data_vtu(path: str | os.PathLike) -> dict[str, float]:
    """The numbers :func:`write_shapes_vtu` stored as field data, by name."""
    mesh = meshio.read(path)
    return {name: float(np.asarray(value).ravel()[0]) for name, value in mesh.field_data.items()}
