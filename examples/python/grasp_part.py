"""Grasp a part: the twin of examples/grasp_part.cpp.   python3 grasp_part.py MESH"""
import sys

import reuleaux

grasp = reuleaux.grasp(sys.argv[1])
if not grasp["found"]:
    sys.exit(f'{sys.argv[1]}: no grasp: {grasp["reason"]}')
print(f'{sys.argv[1]}: form closure with {len(grasp["contacts"])} fingers, epsilon {grasp["epsilon"]:.3f}')
