"""Wavefront OBJ without bpy: read the vertices, polygons and objects of a file, and write the
same file back with new vertex positions (every other line kept as it was, so the vertex order,
texture coordinates, groups and materials of the input survive)."""

from pathlib import Path

import numpy as np

from ..errors import FapmuscleError


class ObjFile:
    """lines: the file's lines; vertex_lines: index of the line of each vertex;
    vertices (V,3) in the file's axes; objects: name -> list of polygons (global 0-based indices)."""

    def __init__(self, path):
        self.path = Path(path)
        try:
            self.lines = self.path.read_text(errors="replace").splitlines()
        except OSError as exc:
            raise FapmuscleError(f"{path}: cannot be read ({exc.strerror})") from exc
        self.vertex_lines, coords, self.objects = [], [], {}
        current = self.objects.setdefault(self.path.stem, [])
        for no, line in enumerate(self.lines):
            tok = line.split()
            if not tok:
                continue
            if tok[0] == "v":
                try:
                    coords.append([float(t) for t in tok[1:4]])
                except ValueError:
                    raise FapmuscleError(f"{path}:{no + 1}: a vertex needs three numbers") from None
                if len(coords[-1]) != 3:
                    raise FapmuscleError(f"{path}:{no + 1}: a vertex needs three numbers")
                self.vertex_lines.append(no)
            elif tok[0] in ("o", "g") and len(tok) > 1:
                current = self.objects.setdefault(" ".join(tok[1:]), [])
            elif tok[0] == "f":
                current.append(self._face(tok[1:], len(coords), no))
        self.vertices = np.array(coords, dtype=np.float64).reshape(-1, 3)
        self.objects = {k: v for k, v in self.objects.items() if v}
        if not len(self.vertices) or not self.objects:
            raise FapmuscleError(f"{path}: no vertices or no faces: not a mesh")
        n = len(self.vertices)
        for name, polys in self.objects.items():
            for p in polys:
                if min(p) < 0 or max(p) >= n:
                    raise FapmuscleError(f"{path}: object {name!r} has a face with a vertex index "
                                         f"out of range (the file has {n} vertices)")

    def _face(self, refs, count, no):
        try:
            idx = [int(r.split("/")[0]) for r in refs]
        except ValueError:
            raise FapmuscleError(f"{self.path}:{no + 1}: a face needs vertex numbers") from None
        if len(idx) < 3:
            raise FapmuscleError(f"{self.path}:{no + 1}: a face needs at least three vertices")
        return [i - 1 if i > 0 else count + i for i in idx]  # OBJ counts from 1; negatives: back

    def submesh(self, name):
        """(global vertex indices, polygons renumbered locally) of one object."""
        polys = self.objects[name]
        used = np.unique(np.concatenate([np.asarray(p) for p in polys]))
        local = np.full(len(self.vertices), -1, dtype=np.int64)
        local[used] = np.arange(len(used))
        return used, [local[p].tolist() for p in polys]

    def write(self, path, vertices):
        """The input file with vertex positions replaced by `vertices` (V,3, file axes)."""
        if len(vertices) != len(self.vertex_lines):
            raise ValueError("one position per vertex of the file is needed")
        lines = list(self.lines)
        for no, p in zip(self.vertex_lines, vertices):
            extra = lines[no].split()[4:]  # keep a w or vertex colours
            lines[no] = " ".join(["v"] + [f"{c:.7g}" for c in p] + extra)
        Path(path).write_text("\n".join(lines) + "\n")
