#!/usr/bin/python3
"""Open3D's plane RANSAC on the mOSD scenes (issue #39), the peer beside
`reuleaux_evaluate_patches --mosd DIR`: per scene the table (labels 1-9) and each object (labels
10k..10k+9, as the mOSD README merges them), with the points the labels give.

Open3D's way a user would take: PointCloud.segment_plane (RANSAC, distance 1 cm, 3 points,
1000 iterations), the table's plane first; on each object up to three planes in turn, each on the
points the previous left, kept while it holds at least 10 % of the object. Printed: the share of
each object's points on its planes and the first plane's angle to the table's normal.

With FACES_DIR (what `reuleaux_evaluate_patches --mosd DIR --dump FACES_DIR` writes: NAME.faces.txt,
each box point's index in the file, its object and its face by the evaluation's RANSAC on the
positions), a second table: per box face, the share of its points on an Open3D plane whose normal is
within 10 degrees of the face's (the face's normal by a least-squares fit of its points).

Usage: /usr/bin/python3 analysis/peers/mosd_open3d.py DIR [FACES_DIR]  (Debian's python3-open3d)."""
import math
import os
import sys
import time

import numpy as np
import open3d as o3d


def planes(points, most=3, keep=0.1):
    """Up to `most` RANSAC planes in turn; each (normal, inliers) kept while it holds `keep` of the points."""
    return [(n, len(i)) for n, i in plane_sets(points, most, keep)]


def plane_sets(points, most=3, keep=0.1):
    """As planes(), each with the indices of its inliers."""
    out, left = [], np.arange(len(points))
    for _ in range(most):
        if len(left) < 50:
            break
        pc = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points[left]))
        model, inliers = pc.segment_plane(distance_threshold=0.01, ransac_n=3, num_iterations=1000)
        if len(inliers) < keep * len(points):
            break
        n = np.array(model[:3]) / np.linalg.norm(model[:3])
        out.append((n, left[np.asarray(inliers, dtype=int)]))
        left = np.delete(left, inliers)
    return out


def faces(directory, faces_dir):
    print()
    print("| scene | object | face | points | on an Open3D plane of its normal (10 degrees) |")
    print("|---|---|---|---|---|")
    for name in sorted(f for f in os.listdir(directory) if f.endswith(".pcd")):
        path = os.path.join(faces_dir, name[:-4] + ".faces.txt")
        if not os.path.exists(path) or os.path.getsize(path) == 0:
            continue
        p = o3d.t.io.read_point_cloud(os.path.join(directory, name)).point.positions.numpy().astype(float)
        label = o3d.t.io.read_point_cloud(os.path.join(directory, name)).point.label.numpy().reshape(-1).astype(int)
        truth = np.loadtxt(path, dtype=int).reshape(-1, 3)
        good = np.isfinite(p).all(axis=1) & (label > 0)
        obj = np.where(label < 10, 0, label // 10 - 1)
        for o in sorted(set(truth[:, 1])):
            members = np.where(good & (obj == o))[0]
            on = np.zeros(len(p), dtype=bool)
            normal_of = np.zeros((len(p), 3))
            for n, idx in plane_sets(p[members], most=3):
                on[members[idx]] = True
                normal_of[members[idx]] = n
            for f in sorted(set(truth[truth[:, 1] == o, 2])):
                idx = truth[(truth[:, 1] == o) & (truth[:, 2] == f), 0]
                q = p[idx] - p[idx].mean(axis=0)
                face_normal = np.linalg.svd(q, full_matrices=False)[2][2]
                right = on[idx] & (np.abs(normal_of[idx] @ face_normal) >= math.cos(math.radians(10)))
                print(f"| {name} | object {o} | {f} | {len(idx)} | {100 * right.mean():.0f} % |")


def main(directory):
    print("| scene | object | points | planes (share of the object's points) | first plane to the table's normal | ms |")
    print("|---|---|---|---|---|---|")
    for name in sorted(f for f in os.listdir(directory) if f.endswith(".pcd")):
        pc = o3d.t.io.read_point_cloud(os.path.join(directory, name))
        p = pc.point.positions.numpy().astype(float)
        label = pc.point.label.numpy().reshape(-1).astype(int)
        good = np.isfinite(p).all(axis=1) & (label > 0)
        p, label = p[good], label[good]
        obj = np.where(label < 10, 0, label // 10 - 1)
        table_normal = None
        for o in range(obj.max() + 1):
            q = p[obj == o]
            t0 = time.time()
            found = planes(q, most=1 if o == 0 else 3)
            ms = 1000 * (time.time() - t0)
            if o == 0 and found:
                table_normal = found[0][0]
            shares = " + ".join(f"{100 * c / len(q):.0f} %" for _, c in found) or "none"
            angle = ""
            if o > 0 and found and table_normal is not None:
                angle = f"{math.degrees(math.acos(min(1.0, abs(float(found[0][0] @ table_normal))))):.1f}°"
            print(f"| {name} | {'table' if o == 0 else 'object %d' % o} | {len(q)} | {shares} | {angle} | {ms:.0f} |")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(sys.argv[1])
    if len(sys.argv) == 3:
        faces(sys.argv[1], sys.argv[2])
