#!/usr/bin/env python3
"""Reference class counts from osmium, for tests/classified_counts.rs.

    osmium extract -b 11.57,49.96,11.63,50.02 --strategy=smart north-bayreuth.osm.pbf -o region.pbf
    osmium export region.pbf -f geojsonseq --geometry-types=polygon -o region.geojsonseq
    python3 osmium_class_counts.py region.geojsonseq 11.57,49.96,11.63,50.02

Counts the polygons whose bounding box meets the region's, per default
feature class (area and building classes, first matching class wins), the
same rule Landscaper's OSM reader applies before clipping.
"""
import json,sys
classes=[('water',[('natural',['water']),('landuse',['reservoir','basin']),('waterway',['riverbank']),('water',None)],[]),
 ('forest',[('landuse',['forest']),('natural',['wood'])],[]),
 ('grass',[('landuse',['grass','meadow','recreation_ground','village_green']),('natural',['grassland','heath']),('leisure',['park'])],[]),
 ('residential',[('landuse',['residential'])],[]),
 ('buildings',[('building',None)],[('building',['no'])])]
bb=[float(x) for x in sys.argv[2].split(',')]
def m(rules,p): return any(k in p and (vals is None or p[k] in vals) for k,vals in rules)
cnt={c[0]:0 for c in classes}
for l in open(sys.argv[1]):
    l=l.strip().lstrip('\x1e')
    if not l: continue
    f=json.loads(l); p=f['properties']
    xs=[c[0] for poly in f['geometry']['coordinates'] for r in poly for c in r] if f['geometry']['type']=='MultiPolygon' else [c[0] for r in f['geometry']['coordinates'] for c in r]
    ys=[c[1] for poly in f['geometry']['coordinates'] for r in poly for c in r] if f['geometry']['type']=='MultiPolygon' else [c[1] for r in f['geometry']['coordinates'] for c in r]
    if max(xs)<bb[0] or min(xs)>bb[2] or max(ys)<bb[1] or min(ys)>bb[3]: continue
    for name,inc,exc in classes:
        if m(inc,p) and not m(exc,p): cnt[name]+=1; break
print(cnt)
