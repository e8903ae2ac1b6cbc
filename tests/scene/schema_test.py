"""docs/scene.schema.json against the scenes and the loader.

    /usr/bin/python3 schema_test.py OBA SOURCE_DIR

1. The schema is a valid draft 2020-12 schema, and every bundled scene
   (scenes/*.json, scenes/first/*.json) and the complete example of
   docs/scene-format.md are valid against it.
2. What the schema refuses, the loader refuses: seeded mutations of two rich
   scenes (deleted keys and elements, values of other types, boundary
   numbers, unknown keys, copied values, as tests/scene/scene_fuzz_test.cpp
   makes them) that the schema refuses must each make `oba validate` fail
   with exit code 3. The mutants are JSON documents: the schema sees parsed
   JSON, so byte-level damage tests nothing of it.

Exit codes: 0 pass, 1 fail, 77 skipped (python3-jsonschema missing).
"""
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile

try:
    import jsonschema
except ImportError:
    print("SKIP: python3-jsonschema is not installed (scripts/setup.sh installs it)")
    sys.exit(77)

oba, source = sys.argv[1], sys.argv[2]
with open(os.path.join(source, "docs/scene.schema.json")) as f:
    schema = json.load(f)
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)
failures = []


def schema_errors(doc):
    return sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))


def complete_example():
    with open(os.path.join(source, "docs/scene-format.md")) as f:
        doc = f.read()
    start = doc.index("```json\n", doc.index("## Complete example")) + len("```json\n")
    return json.loads(doc[start:doc.index("\n```", start)])


bundled = []
for folder in ("scenes", "scenes/first"):
    for name in sorted(os.listdir(os.path.join(source, folder))):
        if name.endswith(".json"):
            with open(os.path.join(source, folder, name)) as f:
                bundled.append((f"{folder}/{name}", json.load(f)))
bundled.append(("docs/scene-format.md's complete example", complete_example()))
for name, doc in bundled:
    errors = schema_errors(doc)
    if errors:
        failures.append(f"{name} is refused by the schema: {errors[0].json_path}: {errors[0].message}")
print(f"{len(bundled)} bundled scenes checked against the schema")

# Seeds: the Stack, and a scene with every kind of entry (as the fuzz test's).
with open(os.path.join(source, "scenes/stack.json")) as f:
    stack = json.load(f)
rich = json.loads("""{
  "frames": 10, "gravity": [0, 0, -10], "frame_time": 0.02,
  "solver": {"objective": "mass", "close_distance": 0.02, "rotation_bound": 0.1, "max_position_iterations": 50,
             "qp_backend": "oba", "look_ahead": true, "hybrid": {"c_max": 1, "v_min": 1}},
  "materials": [{"name": "wood", "friction": 0.3, "restitution": 0.3, "density": 800}],
  "shapes": [{"name": "cube", "type": "box", "half_extents": [0.5, 0.5, 0.5]},
             {"name": "slab", "type": "box", "half_extents": [20, 20, 0.5]},
             {"name": "nut", "type": "prism", "sides": 6, "radius": 0.3, "half_height": 0.1},
             {"name": "ball", "type": "sphere", "radius": 0.4},
             {"name": "tet", "type": "hull", "points": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]},
             {"name": "jack", "type": "compound", "parts": [
               {"type": "box", "half_extents": [1, 0.1, 0.1]},
               {"type": "box", "half_extents": [0.1, 1, 0.1], "orientation": {"axis": [0, 0, 1], "degrees": 0}},
               {"type": "box", "half_extents": [0.1, 0.1, 1], "position": [0, 0, 0]}]},
             {"name": "mesh", "type": "obj", "file": "meshes/l_block.obj", "scale": 1}],
  "paths": [{"name": "p", "interpolation": "catmull-rom", "keyframes": [
    {"time": 0, "position": [0, 0, 9]}, {"time": 1, "position": [1, 0, 9], "orientation": [1, 0, 0, 1]}]}],
  "bodies": [{"name": "floor", "kind": "static", "shape": "slab", "material": "wood", "position": [0, 0, -0.5]},
             {"name": "a", "shape": "cube", "material": "wood", "position": [0, 0, 1], "velocity": [0, 0, 0]},
             {"name": "b", "shape": "cube", "material": "wood", "position": [0, 0, 3], "angular_velocity": [0, 0, 1]},
             {"name": "n", "shape": "nut", "material": "wood", "position": [3, 0, 1], "color": [0.5, 0.5, 0.5]},
             {"name": "s", "shape": "ball", "material": "wood", "position": [-3, 0, 1]},
             {"name": "t", "shape": "tet", "material": "wood", "position": [0, 3, 1]},
             {"name": "arm", "kind": "animated", "shape": "jack", "material": "wood", "path": "p"},
             {"name": "m", "shape": "mesh", "material": "wood", "position": [9, 0, 0],
              "array": {"count": [2, 1, 1], "spacing": [5, 0, 0], "jitter": {"position": 0.1, "degrees": 5, "seed": 1}}}],
  "joints": [{"bodies": ["a", "b"], "point": [0, 0, 2]}, {"bodies": ["a"], "point": [0, 0, 1]}],
  "events": [{"type": "blast", "frame": 1, "center": [0, 0, 0], "radius": 2, "impulse": 1}]
}""")

VALUES = [None, True, "", "box", "stl", "compound", "animated", "static", "wood", "cube", [], {}, 0, -1, 1, 0.5, 3,
          -0.5, 2147483648, -2147483649, 1e308, -1e308, 5e-324, 1e6, 1e7, 1000000, 1001, 4.0, [0, 0, 0],
          [0, 0, 0, 0], [1, 2, 3], [1, 2], [1, 2, 3, 4, 5], [1e308, 1e308, 1e308], [2, 2, 2], [-1, 0.5, 0.5],
          {"axis": [0, 0, 1], "degrees": 10}, {"axis": [0, 0, 1], "degrees": 10, "radians": 1}, {"axis": [0, 0, 1]},
          {"count": [2, 1, 1], "spacing": [3, 0, 0]}, {"type": "box", "half_extents": [1, 1, 1]},
          {"type": "sphere", "radius": -1}, {"type": "obj"}, {"type": "stl", "file": "x.stl", "points": []},
          {"type": "compound", "parts": []}, {"c_max": -1}, {"time": 0, "position": [0, 0, 0]}]


def pointers(value, at=()):
    yield at
    if isinstance(value, dict):
        for k, v in value.items():
            yield from pointers(v, at + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from pointers(v, at + (i,))


def get(doc, at):
    for k in at:
        doc = doc[k]
    return doc


def edit(doc, rng):
    at = rng.choice(list(pointers(doc)))
    kind = rng.randrange(5)
    if kind == 0 and at:  # delete from the parent
        parent = get(doc, at[:-1])
        del parent[at[-1]]
    elif kind == 1:  # a value of another type, or a boundary number
        value = json.loads(json.dumps(rng.choice(VALUES)))
        if not at:
            return value
        get(doc, at[:-1])[at[-1]] = value
    elif kind == 2:  # duplicate an element
        target = get(doc, at)
        if isinstance(target, list) and target:
            target.append(json.loads(json.dumps(rng.choice(target))))
    elif kind == 3:  # an unknown or misplaced key
        target = get(doc, at)
        if isinstance(target, dict):
            target[rng.choice(["colour", "radius", "file", "path", "velocity", "parts"])] = rng.choice(VALUES)
    elif at:  # copy another value here
        value = json.loads(json.dumps(get(doc, rng.choice(list(pointers(doc))))))
        get(doc, at[:-1])[at[-1]] = value
    return doc


scratch = tempfile.mkdtemp(prefix="oba-schema-test-")
shutil.copytree(os.path.join(source, "scenes/meshes"), os.path.join(scratch, "meshes"))
MUTANTS = 200
rng = random.Random(20011212)  # fixed: the same mutants on every run
refused_by_schema = refused_by_both = accepted_by_schema = 0
for i in range(MUTANTS):
    doc = json.loads(json.dumps(rich if i % 2 else stack))
    for _ in range(1 + i % 3):
        doc = edit(doc, rng)
    if not schema_errors(doc):
        accepted_by_schema += 1
        continue
    refused_by_schema += 1
    path = os.path.join(scratch, f"mutant{i}.json")
    with open(path, "w") as f:
        json.dump(doc, f, indent=1)
    result = subprocess.run([oba, "validate", path], capture_output=True, text=True, timeout=60)
    if result.returncode == 3:
        refused_by_both += 1
        os.remove(path)
    else:
        error = schema_errors(doc)[0]
        failures.append(f"{path}: the schema refuses it ({error.json_path}: {error.message}) but oba validate "
                        f"exits {result.returncode}: {result.stdout.strip()} {result.stderr.strip()}")
print(f"{MUTANTS} mutants: {refused_by_schema} refused by the schema, of which {refused_by_both} by the loader too; "
      f"{accepted_by_schema} accepted by the schema")
# Enough are refused for the comparison to mean something.
if refused_by_schema < MUTANTS // 3:
    failures.append(f"only {refused_by_schema} of {MUTANTS} mutants refused by the schema: the mutations test little")

for f in failures:
    print("FAIL", f)
if not failures:
    shutil.rmtree(scratch)
sys.exit(1 if failures else 0)
