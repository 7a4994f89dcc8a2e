#!/usr/bin/env python3
"""Writes the 2-D channel meshes of `viscol collapse --model mu-i-2d --set mu_i_2d/mesh_file=...`
(Gmsh 2.2 ASCII, quadrilaterals, read with deal.II GridIn; docs/mu_i_2d.md "Meshes"):

  channel_rectangle.msh  the 40 mm column's channel [0, 0.2] x [0, 0.05] m in 1 cm cells (what
                         the generated mesh is at 16 cells per H0 with 2 levels for that column;
                         use with column/length = height = 0.04, channel_length = 0.2)
  channel_step.msh       the same with a 1 cm x 1 cm sill on the bed at x = 0.07-0.08 m

Physical line tags = deal.II boundary ids: 1 wall (x = 0, x = 0.2 m, the sill's sides), 2 bed
(z = 0 and the sill's top), 3 open top (z = 0.05 m). Run from this folder: python3 make_channel_meshes.py
"""

DX = 0.01          # m, cell size
NX, NZ = 20, 5     # cells: 0.2 m x 0.05 m


def write(name, removed):
    cells = [(i, j) for j in range(NZ) for i in range(NX) if (i, j) not in removed]
    kept = set(cells)
    node_id = {}
    for i, j in cells:
        for v in ((i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)):
            node_id.setdefault(v, len(node_id) + 1)
    lines = []  # (tag, node a, node b)
    for i, j in cells:
        sides = {  # neighbour, nodes, tag if on the boundary
            "left": ((i - 1, j), ((i, j), (i, j + 1)), 1),
            "right": ((i + 1, j), ((i + 1, j), (i + 1, j + 1)), 1),
            "bottom": ((i, j - 1), ((i, j), (i + 1, j)), 2),
            "top": ((i, j + 1), ((i, j + 1), (i + 1, j + 1)), 3 if j == NZ - 1 else 2),
        }
        for nb, (a, b), tag in sides.values():
            if nb not in kept:
                lines.append((tag, node_id[a], node_id[b]))
    with open(name, "w") as f:
        f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n" % len(node_id))
        for (i, j), n in sorted(node_id.items(), key=lambda kv: kv[1]):
            f.write("%d %.6f %.6f 0\n" % (n, i * DX, j * DX))
        f.write("$EndNodes\n$Elements\n%d\n" % (len(lines) + len(cells)))
        k = 1
        for tag, a, b in lines:
            f.write("%d 1 2 %d %d %d %d\n" % (k, tag, tag, a, b))
            k += 1
        for i, j in cells:
            quad = [node_id[v] for v in ((i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1))]
            f.write("%d 3 2 0 1 %d %d %d %d\n" % (k, *quad))
            k += 1
        f.write("$EndElements\n")


write("channel_rectangle.msh", set())
write("channel_step.msh", {(7, 0)})
