"""Inverse kinematics of a UR5: the twin of examples/ur5_ik.cpp.   python3 ur5_ik.py URDF"""
import sys

import numpy as np

import reuleaux

ur5 = reuleaux.Chain.from_urdf(sys.argv[1])
q_true = [0.3, -1.2, 1.4, -0.6, 1.1, 0.2]
goal = ur5.fk(q_true)
solution = ur5.ik(goal, seed=np.zeros(6))
error = np.linalg.norm(reuleaux.se3_log(goal @ np.linalg.inv(ur5.fk(solution["q"]))))
print(f'success {solution["success"]}, |log(T_goal T(q)^-1)| = {error:.2g}')
raise SystemExit(0 if solution["success"] and error < 1e-5 else 1)
