#!/usr/bin/env python3
"""Segments the decoration of a scanned limb's mesh and writes the mesh coloured by part.

    python3 examples/python/segment_mesh.py limb.ply limb_parts.ply [--method template]

Reads a triangle mesh (.ply, .obj, ... whatever Open3D reads; a .ply without faces is read as a
point cloud), labels its vertices with pcl_decoration.segment (0 background, k the k-th part,
largest first), colours them (background grey, one colour a part) and writes the result in the
format OUTPUT's extension names, faces kept. Open3D gives the vertices as float64; segment()
rounds them to float32, as the segment tool reads a file.
"""

import argparse
import sys

import numpy as np
import open3d as o3d

import pcl_decoration

# Background grey, then one colour per part (cycled when there are more parts).
BACKGROUND = (0.7, 0.7, 0.7)
PALETTE = np.array([(0.89, 0.10, 0.11), (0.22, 0.49, 0.72), (0.30, 0.69, 0.29), (0.60, 0.31, 0.64),
                    (1.00, 0.50, 0.00), (0.65, 0.34, 0.16), (0.97, 0.51, 0.75), (0.10, 0.75, 0.80)])


def colours(labels):
    """An (N, 3) array of RGB in [0, 1]: grey for label 0, PALETTE[(k - 1) % len] for label k."""
    result = np.tile(np.array(BACKGROUND), (labels.size, 1))
    decorated = labels > 0
    result[decorated] = PALETTE[(labels[decorated].astype(np.int64) - 1) % len(PALETTE)]
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("input", help="triangle mesh (or point cloud) of the limb")
    parser.add_argument("output", help="the coloured mesh (or point cloud)")
    parser.add_argument("--method", default=pcl_decoration.default_parameters()["method"],
                        choices=("refined", "template"))
    args = parser.parse_args()

    mesh = o3d.io.read_triangle_mesh(args.input)
    is_mesh = len(mesh.triangles) > 0
    geometry = mesh if is_mesh else o3d.io.read_point_cloud(args.input)
    xyz = np.asarray(geometry.vertices if is_mesh else geometry.points)
    if xyz.shape[0] == 0:
        sys.exit(f"error: no points in '{args.input}'")
    try:
        labels = pcl_decoration.segment(xyz, method=args.method)
    except ValueError as error:
        sys.exit(f"error: {error}")

    rgb = o3d.utility.Vector3dVector(colours(labels))
    if is_mesh:
        geometry.vertex_colors = rgb
        written = o3d.io.write_triangle_mesh(args.output, geometry)
    else:
        geometry.colors = rgb
        written = o3d.io.write_point_cloud(args.output, geometry)
    if not written:
        sys.exit(f"error: cannot write '{args.output}'")
    parts = int(labels.max(initial=0))
    print(f"{'vertices' if is_mesh else 'points'} {labels.size}, decoration {int((labels > 0).sum())} "
          f"in {parts} parts -> {args.output}")


if __name__ == "__main__":
    main()
