#!/usr/bin/env python3
"""Writes box.3mf, a 20 x 14 x 10 mm box as a minimal 3MF package (the 3MF core spec's three
parts: content types, relationships, the model). assimp's 3MF exporter does not write a
package its own importer reads back, so the loader test uses this hand-made fixture."""
import zipfile

a, b, c = 10.0, 7.0, 5.0
verts = [(x, y, z) for x in (-a, a) for y in (-b, b) for z in (-c, c)]
# Index = 4*ix + 2*iy + iz; two triangles per face, outward.
quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
tris = [t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]
model = ['<?xml version="1.0" encoding="UTF-8"?>',
         '<model unit="millimeter" xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">',
         '<resources><object id="1" type="model"><mesh><vertices>']
model += ['<vertex x="%g" y="%g" z="%g"/>' % v for v in verts]
model += ['</vertices><triangles>']
model += ['<triangle v1="%d" v2="%d" v3="%d"/>' % t for t in tris]
model += ['</triangles></mesh></object></resources><build><item objectid="1"/></build></model>']
types = ('<?xml version="1.0" encoding="UTF-8"?><Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
         '<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
         '<Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/></Types>')
rels = ('<?xml version="1.0" encoding="UTF-8"?><Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
        '<Relationship Target="/3D/3dmodel.model" Id="rel0" '
        'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>')
with zipfile.ZipFile('box.3mf', 'w', zipfile.ZIP_DEFLATED) as z:
    z.writestr('[Content_Types].xml', types)
    z.writestr('_rels/.rels', rels)
    z.writestr('3D/3dmodel.model', '\n'.join(model))
