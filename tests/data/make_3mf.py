#!/usr/bin/env python3
"""Writes box.3mf, a 20 x 14 x 10 mm box as a minimal 3MF package (the 3MF core spec's three
parts: content types, relationships, the model). assimp's 3MF exporter does not write a
package its own importer reads back, so the loader test uses this hand-made fixture.
make_stacked_3mf.py writes its package of two objects with `box` and `write_3mf` from here."""
import zipfile


def box(lo, hi):
    """Corners and outward triangles of an axis-aligned box: index = 4*ix + 2*iy + iz."""
    verts = [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = [t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]
    return verts, tris


def write_3mf(path, meshes):
    """A 3MF package with one object (and one build item) per (verts, tris), in millimetres."""
    model = ['<?xml version="1.0" encoding="UTF-8"?>',
             '<model unit="millimeter" xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">', '<resources>']
    for oid, (verts, tris) in enumerate(meshes, start=1):
        model += ['<object id="%d" type="model"><mesh><vertices>' % oid]
        model += ['<vertex x="%g" y="%g" z="%g"/>' % v for v in verts]
        model += ['</vertices><triangles>']
        model += ['<triangle v1="%d" v2="%d" v3="%d"/>' % t for t in tris]
        model += ['</triangles></mesh></object>']
    model += ['</resources><build>' + ''.join('<item objectid="%d"/>' % (i + 1) for i in range(len(meshes))) + '</build></model>']
    types = ('<?xml version="1.0" encoding="UTF-8"?><Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
             '<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
             '<Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/></Types>')
    rels = ('<?xml version="1.0" encoding="UTF-8"?><Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
            '<Relationship Target="/3D/3dmodel.model" Id="rel0" '
            'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>')
    with zipfile.ZipFile(path, 'w', zipfile.ZIP_DEFLATED) as z:
        z.writestr('[Content_Types].xml', types)
        z.writestr('_rels/.rels', rels)
        z.writestr('3D/3dmodel.model', '\n'.join(model))


if __name__ == '__main__':
    write_3mf('box.3mf', [box((-10.0, -7.0, -5.0), (10.0, 7.0, 5.0))])
