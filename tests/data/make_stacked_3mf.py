#!/usr/bin/env python3
"""Writes stacked_boxes.3mf: a 40 x 40 x 10 plate and a 10 x 10 x 10 block standing on it, two
objects of one minimal 3MF package (make_3mf.py's writer), for `reuleaux joints` on a scene file:
each object is a part, and the block on the plate is a planar joint."""
from make_3mf import box, write_3mf

write_3mf('stacked_boxes.3mf', [box((-20, -20, -10), (20, 20, 0)), box((-5, -5, 0), (5, 5, 10))])
