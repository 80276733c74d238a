"""Analyse a file: the twin of examples/analyse_file.cpp.   python3 analyse_file.py FILE"""
import sys

import reuleaux

result = reuleaux.analyze(sys.argv[1])
if not result["ok"]:
    sys.exit(result["error"])
symmetry = result["symmetry"]
print(f'{sys.argv[1]}: {symmetry["class"]}, {symmetry["dof"]} degrees of freedom')
for motion in result["invisible_motions"]:
    print("  " + motion["description"])
