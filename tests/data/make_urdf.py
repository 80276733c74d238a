#!/usr/bin/env python3
"""Writes ur5.urdf and iiwa14.urdf from their published standard Denavit-Hartenberg tables
(Universal Robots' UR5 parameters; KUKA LBR iiwa 14 R820 as in the literature), so that the
tests can build the same arms in KDL from the DH rows (KDL::Frame::DH) and compare.
Segment i of the DH chain is Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i): in URDF, joint i rotates about
z of its frame, whose origin is the previous segment's fixed part Tz(d) Tx(a) Rx(alpha), i.e.
xyz = (a, 0, d), rpy = (alpha, 0, 0)."""
import math

def urdf(name, rows, limits):
    out = ['<?xml version="1.0"?>', f'<robot name="{name}">', '  <link name="base_link"/>']
    prev = ("0 0 0", "0 0 0")
    for i, ((a, alpha, d), (lo, hi)) in enumerate(zip(rows, limits), start=1):
        parent = "base_link" if i == 1 else f"link{i-1}"
        out += [f'  <link name="link{i}"/>',
                f'  <joint name="joint{i}" type="revolute">',
                f'    <parent link="{parent}"/><child link="link{i}"/>',
                f'    <origin xyz="{prev[0]}" rpy="{prev[1]}"/>',
                '    <axis xyz="0 0 1"/>',
                f'    <limit lower="{lo!r}" upper="{hi!r}" effort="100" velocity="3"/>',
                '  </joint>']
        prev = (f"{a!r} 0 {d!r}", f"{alpha!r} 0 0")
    n = len(rows)
    out += ['  <link name="tool0"/>', '  <joint name="tool_joint" type="fixed">',
            f'    <parent link="link{n}"/><child link="tool0"/>',
            f'    <origin xyz="{prev[0]}" rpy="{prev[1]}"/>', '  </joint>', '</robot>']
    return "\n".join(out) + "\n"

pi = math.pi
# (a, alpha, d) per joint.
ur5 = [(0, pi / 2, 0.089159), (-0.425, 0, 0), (-0.39225, 0, 0), (0, pi / 2, 0.10915), (0, -pi / 2, 0.09465), (0, 0, 0.0823)]
iiwa = [(0, -pi / 2, 0.36), (0, pi / 2, 0), (0, pi / 2, 0.42), (0, -pi / 2, 0), (0, -pi / 2, 0.4), (0, pi / 2, 0), (0, 0, 0.126)]
deg = pi / 180
open("ur5.urdf", "w").write(urdf("ur5", ur5, [(-pi, pi)] * 6))
open("iiwa14.urdf", "w").write(urdf("iiwa14", iiwa, [(-a * deg, a * deg) for a in (170, 120, 170, 120, 170, 120, 175)]))
