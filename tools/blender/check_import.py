# Run inside Blender: blender -b --factory-startup --python check_import.py -- FILE.glb ANIMATE.jsonl
# Imports an exported file with Blender's own glTF importer and compares every bone's head, at
# every `mannequin animate` frame, with the program's joint positions. Prints one summary line
# (JSON) and exits 1 when a joint is further than the tolerance.
import json
import sys

import bpy
import numpy

# Debian's Blender 3.4 glTF importer still says numpy.bool, which numpy 1.24 (Debian's) removed.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

TOLERANCE = 1e-3  # Blender keeps poses in single precision through several conversions.
# Our joint names → the part (bone) each one moves.
PART_OF = {
    "base": "base", "waist": "torso", "chest": "chest", "neck": "head",
    "l_shoulder": "l_upper_arm", "l_elbow": "l_lower_arm", "l_wrist": "l_hand",
    "r_shoulder": "r_upper_arm", "r_elbow": "r_lower_arm", "r_wrist": "r_hand",
    "l_hip": "l_upper_leg", "l_knee": "l_lower_leg", "l_ankle": "l_foot", "l_toe": "l_toes",
    "r_hip": "r_upper_leg", "r_knee": "r_lower_leg", "r_ankle": "r_foot", "r_toe": "r_toes",
}

file, frames_file = sys.argv[sys.argv.index("--") + 1:][:2]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=file)
armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
meshes = [o for o in bpy.data.objects if o.type == "MESH"]
assert len(armatures) == 1, f"one armature, got {len(armatures)}"
armature = armatures[0]
action = armature.animation_data.action
scene = bpy.context.scene
fps = scene.render.fps / scene.render.fps_base
start = action.frame_range[0]
expected = [json.loads(line) for line in open(frames_file)]

worst = (0.0, None, None)
for line in expected:
    frame = start + line["time"] * fps
    scene.frame_set(int(frame), subframe=frame - int(frame))
    for joint, part in PART_OF.items():
        head = armature.matrix_world @ armature.pose.bones[part].head
        # Blender is Z-up: its (x, y, z) is glTF's (x, -z, y).
        ours = (head.x, head.z, -head.y)
        want = line["joints"][joint]
        gap = sum((a - b) ** 2 for a, b in zip(ours, want)) ** 0.5
        if gap > worst[0]:
            worst = (gap, line["frame"], joint)

summary = {
    "file": file,
    "blender": bpy.app.version_string,
    "bones": len(armature.data.bones),
    "meshes": len(meshes),
    "vertices": sum(len(m.data.vertices) for m in meshes),
    "vertex_groups": sum(len(m.vertex_groups) for m in meshes),
    "action": action.name,
    "frames": [action.frame_range[0], action.frame_range[1]],
    "fps": fps,
    "compared_frames": len(expected),
    "largest_gap": worst[0],
    "at_frame": worst[1],
    "joint": worst[2],
}
print("BLENDER-CHECK " + json.dumps(summary))
sys.exit(0 if worst[0] <= TOLERANCE else 1)
