#!/usr/bin/env python3
"""Writes stacked_boxes.3mf: a 40 x 40 x 10 plate and a 10 x 10 x 10 block standing on it, two
objects of one minimal 3MF package (as make_3mf.py), for `reuleaux joints` on a scene file:
each object is a part, and the block on the plate is a planar joint."""
import zipfile

def box(lo, hi):
    verts = [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = [t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]
    return verts, tris

model = ['<?xml version="1.0" encoding="UTF-8"?>',
         '<model unit="millimeter" xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">', '<resources>']
for oid, (lo, hi) in enumerate([((-20, -20, -10), (20, 20, 0)), ((-5, -5, 0), (5, 5, 10))], start=1):
    verts, tris = box(lo, hi)
    model += ['<object id="%d" type="model"><mesh><vertices>' % oid]
    model += ['<vertex x="%g" y="%g" z="%g"/>' % v for v in verts]
    model += ['</vertices><triangles>']
    model += ['<triangle v1="%d" v2="%d" v3="%d"/>' % t for t in tris]
    model += ['</triangles></mesh></object>']
model += ['</resources><build><item objectid="1"/><item objectid="2"/></build></model>']
types = ('<?xml version="1.0" encoding="UTF-8"?><Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
         '<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
         '<Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/></Types>')
rels = ('<?xml version="1.0" encoding="UTF-8"?><Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
        '<Relationship Target="/3D/3dmodel.model" Id="rel0" '
        'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>')
with zipfile.ZipFile('stacked_boxes.3mf', 'w', zipfile.ZIP_DEFLATED) as z:
    z.writestr('[Content_Types].xml', types)
    z.writestr('_rels/.rels', rels)
    z.writestr('3D/3dmodel.model', '\n'.join(model))
