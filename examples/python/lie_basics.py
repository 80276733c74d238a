"""Lie basics: the twin of examples/lie_basics.cpp."""
import numpy as np

import reuleaux

w, u = np.array([0.0, 0, 1]), np.array([1.0, 0, 0])
s = np.concatenate([w, np.cross(u, w) + 0.2 / (2 * np.pi) * w])
g = reuleaux.se3_exp(0.5 * s)
print("half a radian of it moves the origin to", g[:3, 3])
print("log(exp(s)) - s =", np.linalg.norm(reuleaux.se3_log(reuleaux.se3_exp(s)) - s))
h = reuleaux.se3_exp([0.3, -0.2, 0.1, 1, 2, 3])
ok = np.allclose(h @ reuleaux.se3_exp(s) @ np.linalg.inv(h), reuleaux.se3_exp(reuleaux.adjoint(h) @ s), atol=1e-12)
print("h e^s h^-1 = e^(Ad_h s):", "yes" if ok else "no")
raise SystemExit(0 if ok else 1)
